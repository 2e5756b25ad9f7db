#!/usr/bin/python3
"""Human vs BarrettHand fingertip figures from a kind-teleop run folder (`handsim run`).

  teleop_figures.py TELEOP_DIR [--out DIR]

teleop_paths.png   per finger (F1 <- index, F2 <- ring, F3 <- thumb), in the finger's
                   plane of the hand frame H (along the open finger, and z_H):
                   the scaled human fingertip path, the mapped targets on the Barrett
                   fingertip path, and the reached (simulated) fingertip path (mm).
teleop_joints.png  commanded vs reached proximal joint angles and the spread (deg) vs
                   time, with flagged frames marked; below, the mapped feedback force (N).

Reads trajectory.csv (or trajectory.partial.csv for a failed run) of a kind-teleop run and meta.json.
Deterministic output: Agg backend, fixed size and dpi, no dates in the metadata.
Exit code 2 with a message naming the file for missing or malformed input.
"""

import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DPI = 150
FINGERS = (("f1", "F1 <- index"), ("f2", "F2 <- ring"), ("f3", "F3 <- thumb"))


def die(msg):
    print("teleop_figures.py: " + msg, file=sys.stderr)
    sys.exit(2)


def read_csv(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        die("cannot read %s: %s" % (path, e))
    if len(rows) < 2:
        die("%s: no data rows" % path)
    header = rows[0]
    try:
        data = {h: [float(r[i]) for r in rows[1:]] for i, h in enumerate(header)}
    except (ValueError, IndexError):
        die("%s: malformed row" % path)
    return data


def need(data, path, *cols):
    for c in cols:
        if c not in data:
            die("%s: missing column %s" % (path, c))


def radial(data, f, kind):
    """In-plane coordinate along the finger's open direction (mm) and z (mm): the (x, y)
    offset from the finger's spread axis (x = +25, -25, 0 mm for F1, F2, F3) projected on
    the direction of the farthest mapped target (the open finger), so the path stays signed
    when the tip passes over the spread axis."""
    x0 = {"f1": 0.025, "f2": -0.025, "f3": 0.0}[f]
    tx = [x - x0 for x in data["%s_target_x_H_m" % f]]
    ty = data["%s_target_y_H_m" % f]
    k = max(range(len(tx)), key=lambda i: math.hypot(tx[i], ty[i]))
    n = math.hypot(tx[k], ty[k]) or 1.0
    ux, uy = tx[k] / n, ty[k] / n
    xs = data["%s_%s_x_H_m" % (f, kind)]
    ys = data["%s_%s_y_H_m" % (f, kind)]
    zs = data["%s_%s_z_H_m" % (f, kind)]
    return [1e3 * ((x - x0) * ux + y * uy) for x, y in zip(xs, ys)], [1e3 * z for z in zs]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = a.out or a.dir
    path = os.path.join(a.dir, "trajectory.csv")
    partial = False
    if not os.path.exists(path):
        path = os.path.join(a.dir, "trajectory.partial.csv")
        partial = True
    if not os.path.exists(path):
        die("no trajectory.csv or trajectory.partial.csv in %s" % a.dir)
    d = read_csv(path)
    need(d, path, "time_s", "spread_cmd_rad", "spread_rad")
    for f, _ in FINGERS:
        for k in ("human", "target", "tip"):
            need(d, path, *["%s_%s_%s_H_m" % (f, k, x) for x in "xyz"])
        need(d, path, f + "_proximal_cmd_rad", f + "_proximal_rad", f + "_feedback_force_N", f + "_flagged")
    os.makedirs(out, exist_ok=True)
    note = " (partial run)" if partial else ""
    plt.rcParams["svg.hashsalt"] = "handsim"

    fig, axes = plt.subplots(1, 3, figsize=(13, 4.5))
    for ax, (f, title) in zip(axes, FINGERS):
        for kind, style, label in (("human", "C0:", "scaled human tip"), ("target", "C1o", "mapped target"),
                                   ("tip", "C2-", "reached Barrett tip")):
            r, z = radial(d, f, kind)
            if kind == "target":
                ax.plot(r, z, style, ms=2, label=label)
            else:
                ax.plot(r, z, style, lw=1.2, label=label)
        ax.set_title(title + note)
        ax.set_xlabel("along the open finger, from its spread axis (mm)")
        ax.set_ylabel("z_H (mm)")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, lw=0.3)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "teleop_paths.png"), dpi=DPI, metadata={"Software": None})
    plt.close(fig)

    t = d["time_s"]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    deg = 180 / math.pi
    for i, (f, title) in enumerate(FINGERS):
        ax1.plot(t, [deg * q for q in d[f + "_proximal_cmd_rad"]], "C%d--" % i, lw=1, label=title + " commanded")
        ax1.plot(t, [deg * q for q in d[f + "_proximal_rad"]], "C%d-" % i, lw=1, label=title + " reached")
        flagged = [tt for tt, fl in zip(t, d[f + "_flagged"]) if fl > 0.5]
        if flagged:
            ax1.plot(flagged, [0] * len(flagged), "C%dx" % i, ms=4)
        ax2.plot(t, d[f + "_feedback_force_N"], "C%d-" % i, lw=1, label=title)
    ax1.plot(t, [deg * q for q in d["spread_cmd_rad"]], "k--", lw=1, label="spread commanded")
    ax1.plot(t, [deg * q for q in d["spread_rad"]], "k-", lw=0.8, label="spread reached")
    ax1.set_ylabel("joint angle (deg); x = flagged frame")
    ax1.legend(fontsize=7, ncol=2)
    ax1.grid(True, lw=0.3)
    ax1.set_title("proximal joints and spread" + note)
    ax2.set_ylabel("feedback force F = s tau3 / l (N)")
    ax2.set_xlabel("time (s)")
    ax2.grid(True, lw=0.3)
    ax2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "teleop_joints.png"), dpi=DPI, metadata={"Software": None})
    plt.close(fig)
    print("teleop_figures.py: wrote teleop_paths.png, teleop_joints.png in " + out)


if __name__ == "__main__":
    main()
