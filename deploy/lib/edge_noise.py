#!/usr/bin/env python3
"""How the odometry's edges err against the truth, beside what each sweep's match claimed.

Usage: edge_noise.py RUN_DIR PASS_DIR   (RUN_DIR holds odom.tum and odometry.tum.csv of rivermap-odometry)

For each pair of consecutive sweeps: the relative pose in the odom frame against the true one, per section
and per-frame mode, as RMS errors along x and y of the sensor and in yaw, the median of the match's marginal
sigmas (the log's sigma_* columns) and the whitened RMS (error over sigma). A whitened RMS near 1 means the
sigmas are honest; the least squares multiplies them by kMatchSigmaScale (match_edge_covariance.hpp).
"""
import csv
import math
import sys


def qmul(a, b):
    x1, y1, z1, w1 = a
    x2, y2, z2, w2 = b
    return (w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2)


def qinv(q):
    return (-q[0], -q[1], -q[2], q[3])


def qrot(q, v):
    return qmul(qmul(q, (v[0], v[1], v[2], 0.0)), qinv(q))[:3]


def yaw(q):
    x, y, z, w = q
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def load_tum(path):
    poses = {}
    for line in open(path):
        if line.startswith('#') or not line.strip():
            continue
        v = [float(x) for x in line.split()[:8]]
        poses[round(v[0], 3)] = (v[1:4], tuple(v[4:8]))
    return poses


def relative(a, b):
    qi = qinv(a[1])
    return qrot(qi, [b[0][k] - a[0][k] for k in range(3)]), qmul(qi, b[1])


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    run, survey = sys.argv[1], sys.argv[2]
    odom = load_tum(run + '/odom.tum')
    truth = load_tum(survey + '/ground_truth/T_map_vlp32c.tum')
    labels = {round(float(r['stamp_s']), 3): r['cover'] for r in csv.DictReader(open(survey + '/labels.csv'))}
    log = {round(float(r['stamp_s']), 3): r for r in csv.DictReader(open(run + '/odometry.tum.csv'))}
    if 'sigma_x_m' not in next(iter(log.values()), {}):
        sys.exit(run + '/odometry.tum.csv: no sigma columns (a log from before 2026-12-21)')
    groups = {}
    stamps = sorted(odom)
    for a, b in zip(stamps, stamps[1:]):
        if a not in truth or b not in truth or b not in log:
            continue
        row = log[b]
        t_est, q_est = relative(odom[a], odom[b])
        t_true, q_true = relative(truth[a], truth[b])
        error = (t_est[0] - t_true[0], t_est[1] - t_true[1], yaw(qmul(qinv(q_true), q_est)))
        sigma = (float(row['sigma_x_m']), float(row['sigma_y_m']), float(row['sigma_yaw_rad']))
        groups.setdefault((labels.get(b, '?'), row['mode']), []).append((error, sigma))
    print(f"{'section':12} {'mode':12} {'edges':>6} | RMS error x, y [mm], yaw [mrad] | median sigma x, y, yaw | whitened RMS x, y, yaw")
    for (section, mode), edges in sorted(groups.items()):
        n = len(edges)
        if n < 20:
            continue
        rms = [math.sqrt(sum(e[0][k] ** 2 for e in edges) / n) * 1e3 for k in range(3)]
        med = [sorted(e[1][k] for e in edges)[n // 2] * 1e3 for k in range(3)]
        white = [math.sqrt(sum((e[0][k] / e[1][k]) ** 2 for e in edges) / n) for k in range(3)]
        print(f"{section:12} {mode:12} {n:6d} | {rms[0]:7.2f} {rms[1]:7.2f} {rms[2]:7.3f} | {med[0]:6.2f} {med[1]:6.2f} {med[2]:6.3f} |"
              f" {white[0]:6.2f} {white[1]:6.2f} {white[2]:6.2f}")


if __name__ == '__main__':
    main()
