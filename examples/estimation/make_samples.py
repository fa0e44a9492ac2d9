#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes samples.csv and truth.csv for the EKF example: a car on a circle of 15 m
radius (centre at the origin, counter-clockwise) whose speed swings between 6 and 10 m/s,
sampled for 20 s. IMU acceleration and yaw rate and the ground-speed sensor (0.6 m behind
the origin) at 50 Hz; GNSS position, heading and velocity at 10 Hz for the first 15 s
only (then an outage). Gaussian noise with the standard deviations the EKF's sample
structs assume by default; seed 38."""
import math
import random

R_M = 15.0
GSS_X_M = -0.6
DURATION_S = 20.0
GNSS_UNTIL_S = 15.0
rng = random.Random(38)


def state(t):
    """Speed v = 8 + 2 sin(0.5 t); arc length s is its integral."""
    v = 8.0 + 2.0 * math.sin(0.5 * t)
    s = 8.0 * t + 4.0 * (1.0 - math.cos(0.5 * t))
    a_t = math.cos(0.5 * t)  # dv/dt
    theta = s / R_M
    x, y = R_M * math.cos(theta), R_M * math.sin(theta)
    yaw = theta + math.pi / 2
    return x, y, yaw, v, a_t, v / R_M


def noisy(value, sigma):
    return value + rng.gauss(0.0, sigma)


def main():
    rows, truth = ["t_s,sensor,value0,value1"], ["t_s,x_m,y_m,yaw_rad,vx_mps"]
    for k in range(int(DURATION_S * 50) + 1):
        t = k / 50.0
        x, y, yaw, v, a_t, r = state(t)
        # Vehicle frame: no side slip on this path (vy = 0), centripetal ay = v r.
        rows.append(f"{t:.3f},imu_accel,{noisy(a_t, 0.1):.5f},{noisy(v * r, 0.1):.5f}")
        rows.append(f"{t:.3f},imu_yaw_rate,{noisy(r, 0.005):.6f},0")
        # Ground speed at the sensor: v + r x p (p = (GSS_X_M, 0)).
        rows.append(f"{t:.3f},gss,{noisy(v, 0.02):.5f},{noisy(r * GSS_X_M, 0.02):.5f}")
        if k % 5 == 0:
            truth.append(f"{t:.3f},{x:.6f},{y:.6f},{math.atan2(math.sin(yaw), math.cos(yaw)):.6f},{v:.6f}")
            if t <= GNSS_UNTIL_S:
                rows.append(f"{t:.3f},gnss_position,{noisy(x, 0.02):.5f},{noisy(y, 0.02):.5f}")
                heading = math.atan2(math.sin(yaw), math.cos(yaw))
                rows.append(f"{t:.3f},gnss_heading,{noisy(heading, 0.005):.6f},0")
                rows.append(f"{t:.3f},gnss_velocity,{noisy(v, 0.03):.5f},{noisy(0.0, 0.03):.5f}")
    with open("samples.csv", "w") as f:
        f.write("\n".join(rows) + "\n")
    with open("truth.csv", "w") as f:
        f.write("\n".join(truth) + "\n")
    print(f"samples.csv: {len(rows) - 1} samples; truth.csv: {len(truth) - 1} poses")


if __name__ == "__main__":
    main()
