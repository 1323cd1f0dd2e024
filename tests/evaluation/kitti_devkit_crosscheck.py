#!/usr/bin/env python3
"""Cross-check of `ssf evaluate` against an independent re-implementation of the KITTI
odometry devkit (evaluate_odometry.cpp: trajectoryDistances, lastFrameFromSegmentLength,
rotationError, translationError, calcSequenceErrors), written from the devkit's
definition in plain Python (no numpy), on a real KITTI ground truth and a perturbed
estimate made here. Also re-derives the paper's per-frame MAE. Exit 77 = skipped.

usage: kitti_devkit_crosscheck.py SSF_BINARY KITTI_POSES_TXT WORK_DIR
"""
import json
import math
import os
import struct
import subprocess
import sys


def f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


def read_kitti(path):
    poses = []
    with open(path) as f:
        for line in f:
            v = [float(x) for x in line.split()]
            if len(v) == 12:
                poses.append([v[0:4], v[4:8], v[8:12], [0.0, 0.0, 0.0, 1.0]])
    return poses


def mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def inv(T):
    """The general inverse (the devkit's Matrix::inv), not the transpose: KITTI's
    printed rotations are orthonormal only to ~1e-7."""
    a = [row[:3] for row in T[:3]]
    det = (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))
    R = [[(a[(j + 1) % 3][(i + 1) % 3] * a[(j + 2) % 3][(i + 2) % 3] -
           a[(j + 1) % 3][(i + 2) % 3] * a[(j + 2) % 3][(i + 1) % 3]) / det for j in range(3)] for i in range(3)]
    t = [-sum(R[i][k] * T[k][3] for k in range(3)) for i in range(3)]
    return [R[0] + [t[0]], R[1] + [t[1]], R[2] + [t[2]], [0.0, 0.0, 0.0, 1.0]]


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, -s, 0.0, 0.0], [s, c, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]


def perturb(gt):
    """Integrates the ground truth's relative motions with 2 % scale and a yaw bias of
    2e-4 rad per frame about the camera's y axis (KITTI's camera frame: y down)."""
    est = [gt[0]]
    for k in range(1, len(gt)):
        d = mul(inv(gt[k - 1]), gt[k])
        d = [row[:] for row in d]
        for i in range(3):
            d[i][3] *= 1.02
        c, s = math.cos(2e-4), math.sin(2e-4)
        bias = [[c, 0.0, s, 0.0], [0.0, 1.0, 0.0, 0.0], [-s, 0.0, c, 0.0], [0.0, 0.0, 0.0, 1.0]]
        est.append(mul(est[-1], mul(d, bias)))
    return est


def devkit(gt, est, lengths=(100, 200, 300, 400, 500, 600, 700, 800), step=10):
    dist = [0.0]
    for i in range(1, len(gt)):
        # float arithmetic, one rounding per operation, as the devkit's float variables do
        dx = f32(gt[i - 1][0][3] - gt[i][0][3])
        dy = f32(gt[i - 1][1][3] - gt[i][1][3])
        dz = f32(gt[i - 1][2][3] - gt[i][2][3])
        sq = f32(f32(f32(dx * dx) + f32(dy * dy)) + f32(dz * dz))
        dist.append(f32(dist[i - 1] + f32(math.sqrt(sq))))
    t_sum = r_sum = 0.0
    n = 0
    for first in range(0, len(gt), step):
        for length in lengths:
            last = -1
            for i in range(first, len(dist)):
                if dist[i] > f32(dist[first] + length):
                    last = i
                    break
            if last == -1:
                continue
            dg = mul(inv(gt[first]), gt[last])
            de = mul(inv(est[first]), est[last])
            e = mul(inv(de), dg)
            d = 0.5 * (e[0][0] + e[1][1] + e[2][2] - 1.0)
            r_sum += math.acos(max(min(d, 1.0), -1.0)) / length
            t_sum += math.sqrt(e[0][3] ** 2 + e[1][3] ** 2 + e[2][3] ** 2) / length
            n += 1
    return t_sum / n, r_sum / n, n


def write_kitti(path, poses):
    with open(path, "w") as f:
        for T in poses:
            f.write(" ".join("%.9e" % T[i][j] for i in range(3) for j in range(4)) + "\n")


def main():
    ssf, gt_path, work = sys.argv[1], sys.argv[2], sys.argv[3]
    if not os.path.exists(gt_path):
        print("skipped: KITTI ground truth not found: " + gt_path)
        return 77
    os.makedirs(work, exist_ok=True)
    gt = read_kitti(gt_path)
    est = perturb(gt)
    est_path = os.path.join(work, "est.txt")
    write_kitti(est_path, est)
    est = read_kitti(est_path)  # what ssf reads (9 significant digits)
    out = os.path.join(work, "result.json")
    subprocess.run([ssf, "evaluate", "--gt", gt_path, "--est", est_path, "--format", "kitti", "--align", "none",
                    "--json", out], check=True, stdout=subprocess.DEVNULL)
    with open(out) as f:
        result = json.load(f)
    t_err, r_err, n = devkit(gt, est)
    # The devkit prints stats.txt as "%f %f" of t_err [m/m] and r_err [rad/m].
    ours_t = result["kitti"]["t_rel_percent"] / 100.0
    ours_r = result["kitti"]["r_rel_deg_per_100m"] / 100.0 * math.pi / 180.0
    print("devkit (python):  %f %f  (%d segments)" % (t_err, r_err, n))
    print("ssf evaluate:     %f %f  (%d segments)" % (ours_t, ours_r, result["kitti"]["segments"]))
    print("relative difference: t %.2e, r %.2e" % (abs(ours_t - t_err) / t_err, abs(ours_r - r_err) / r_err))
    ok = ("%f %f" % (t_err, r_err)) == ("%f %f" % (ours_t, ours_r)) and n == result["kitti"]["segments"]
    # The paper's per-frame MAE: mean |t(dGT^-1 dEST)| and mean angle over consecutive frames.
    t_abs = r_abs = 0.0
    for k in range(1, len(gt)):
        e = mul(inv(mul(inv(gt[k - 1]), gt[k])), mul(inv(est[k - 1]), est[k]))
        t_abs += math.sqrt(e[0][3] ** 2 + e[1][3] ** 2 + e[2][3] ** 2)
        d = 0.5 * (e[0][0] + e[1][1] + e[2][2] - 1.0)
        r_abs += math.degrees(math.acos(max(min(d, 1.0), -1.0)))
    t_mae, r_mae = t_abs / (len(gt) - 1), r_abs / (len(gt) - 1)
    print("paper MAE (python): %.6f m %.6f deg; ssf: %.6f m %.6f deg" %
          (t_mae, r_mae, result["paper"]["translation_mae_m"], result["paper"]["rotation_mae_deg"]))
    ok = ok and abs(t_mae - result["paper"]["translation_mae_m"]) < 1e-7
    ok = ok and abs(r_mae - result["paper"]["rotation_mae_deg"]) < 1e-4  # acos near 0 loses digits
    print("AGREE" if ok else "DISAGREE")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
