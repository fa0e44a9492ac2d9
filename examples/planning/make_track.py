#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes track.csv (fsd_csv): a closed lane 3 m wide around the curve
r(theta) = 32 m * (1 + 0.3 cos 2theta + 0.1 sin 3theta), driven counter-clockwise, with
cones every <= 4.5 m on each boundary (blue left, yellow right), two big orange cones
each side of the start line, and the exact centerline every 0.5 m."""
import math

HALF_WIDTH_M = 1.5
SPACING_M = 4.5


def centre(theta):
    r = 32.0 * (1.0 + 0.3 * math.cos(2 * theta) + 0.1 * math.sin(3 * theta))
    return r * math.cos(theta), r * math.sin(theta)


def dense(n=20000):
    return [centre(2 * math.pi * k / n) for k in range(n)]


def offset(points, d):
    """The curve moved d metres to the left of the driving direction."""
    out = []
    n = len(points)
    for k in range(n):
        (xa, ya), (xb, yb) = points[k - 1], points[(k + 1) % n]
        tx, ty = xb - xa, yb - ya
        norm = math.hypot(tx, ty)
        out.append((points[k][0] - d * ty / norm, points[k][1] + d * tx / norm))
    return out


def resample(points, spacing, skip_near=None, skip_radius=0.0):
    """Points every <= spacing metres along a closed polyline."""
    lengths = [math.dist(points[k], points[(k + 1) % len(points)]) for k in range(len(points))]
    total = sum(lengths)
    count = math.ceil(total / spacing)
    step = total / count
    out, s, k, acc = [], 0.0, 0, 0.0
    for i in range(count):
        target = i * step
        while acc + lengths[k] < target:
            acc += lengths[k]
            k += 1
        p = points[k]
        if skip_near is None or math.dist(p, skip_near) > skip_radius:
            out.append(p)
    return out, total


def main():
    line = dense()
    start = line[0]
    tx, ty = line[1][0] - line[-1][0], line[1][1] - line[-1][1]
    yaw = math.atan2(ty, tx)
    rows = ["fsd_track,1", "name,example_lane", "closed,1", f"start,{start[0]:.6f},{start[1]:.6f},{yaw:.9f}"]
    for colour, d in (("blue", HALF_WIDTH_M), ("yellow", -HALF_WIDTH_M)):
        side = offset(line, d)
        cones, _ = resample(side, SPACING_M, skip_near=side[0], skip_radius=1.0)
        rows += [f"cone,{colour},{x:.4f},{y:.4f},0,0,0" for x, y in cones]
        for along in (-0.5, 0.5):
            x = side[0][0] + along * math.cos(yaw)
            y = side[0][1] + along * math.sin(yaw)
            rows.append(f"cone,orange_big,{x:.4f},{y:.4f},0,0,0")
    truth, length = resample(line, 0.5)
    rows += [f"centerline,{x:.4f},{y:.4f},{HALF_WIDTH_M},{HALF_WIDTH_M}" for x, y in truth]
    with open("track.csv", "w") as f:
        f.write("\n".join(rows) + "\n")
    print(f"track.csv: centerline {length:.2f} m, {len(rows)} records")


if __name__ == "__main__":
    main()
