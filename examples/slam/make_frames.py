#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes frames.csv for the FastSLAM example: one lap at 8 m/s along a closed lane 3 m
wide around r(theta) = 32 m (1 + 0.3 cos 2theta + 0.1 sin 3theta), cones every 4.5 m on
each side. Per frame (5 Hz): odometry as an EKF gives it (vx, vy noise 0.02 m/s, yaw rate
0.003 rad/s), an RTK GNSS pose (0.02 m, 0.0035 rad) and the cones within 15 m and
125 deg of the heading, in the vehicle frame, with a position noise of 0.05 m + 1 % of
the range; plus the true pose and, at the top, the true cones. Seed 38."""
import math
import random

rng = random.Random(38)
SPEED_MPS, RATE_HZ, RANGE_M, FOV_RAD = 8.0, 5.0, 15.0, math.radians(125.0)


def centre(theta):
    r = 32.0 * (1.0 + 0.3 * math.cos(2 * theta) + 0.1 * math.sin(3 * theta))
    return r * math.cos(theta), r * math.sin(theta)


def polyline(n=20000):
    pts = [centre(2 * math.pi * k / n) for k in range(n)]
    s = [0.0]
    for k in range(1, n + 1):
        s.append(s[-1] + math.dist(pts[k - 1], pts[k % n]))
    return pts, s


def at(pts, s, d):
    """Position and heading at arc length d (closed)."""
    d %= s[-1]
    lo, hi = 0, len(pts)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (mid, hi) if s[mid] <= d else (lo, mid)
    a, b = pts[lo], pts[(lo + 1) % len(pts)]
    f = (d - s[lo]) / max(s[lo + 1] - s[lo], 1e-12)
    return (a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])), math.atan2(b[1] - a[1], b[0] - a[0])


def main():
    pts, s = polyline()
    length = s[-1]
    cones = []
    for colour, side in (("blue", 1.5), ("yellow", -1.5)):
        n = math.ceil(length / 4.5)
        for k in range(n):
            (x, y), h = at(pts, s, k * length / n)
            cones.append((x - side * math.sin(h), y + side * math.cos(h), colour))
    rows = ["# frames.csv: see make_frames.py"]
    rows += [f"truth_cone,{x:.4f},{y:.4f},{c}" for x, y, c in cones]
    dt = 1.0 / RATE_HZ
    frames = int(length / SPEED_MPS * RATE_HZ)
    for k in range(frames + 1):
        t = k * dt
        (x, y), h = at(pts, s, SPEED_MPS * t)
        _, h_next = at(pts, s, SPEED_MPS * (t + dt))
        yaw_rate = math.atan2(math.sin(h_next - h), math.cos(h_next - h)) / dt
        rows.append(f"frame,{t:.3f},{SPEED_MPS + rng.gauss(0, 0.02):.4f},{rng.gauss(0, 0.02):.4f},"
                    f"{yaw_rate + rng.gauss(0, 0.003):.5f}")
        rows.append(f"truth_pose,{x:.4f},{y:.4f},{h:.6f}")
        rows.append(f"gnss,{x + rng.gauss(0, 0.02):.4f},{y + rng.gauss(0, 0.02):.4f},{h + rng.gauss(0, 0.0035):.6f}")
        for cx, cy, colour in cones:
            dx, dy = cx - x, cy - y
            fx, fy = math.cos(h) * dx + math.sin(h) * dy, -math.sin(h) * dx + math.cos(h) * dy
            d = math.hypot(fx, fy)
            if d > RANGE_M or abs(math.atan2(fy, fx)) > FOV_RAD / 2:
                continue
            sigma = 0.05 + 0.01 * d
            rows.append(f"cone,{fx + rng.gauss(0, sigma):.4f},{fy + rng.gauss(0, sigma):.4f},{colour},{sigma:.4f}")
    with open("frames.csv", "w") as f:
        f.write("\n".join(rows) + "\n")
    print(f"frames.csv: {frames + 1} frames, {len(cones)} cones, lap {length:.1f} m")


if __name__ == "__main__":
    main()
