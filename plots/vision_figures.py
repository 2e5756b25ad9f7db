#!/usr/bin/python3
"""Vision-guided grasping figures ([VisionGrasp]) from a run folder of kind
pipeline or arm, or a sweep folder of pipeline runs (`handsim run` / `sweep`).

  vision_figures.py DIR [--out DIR]

camera_view.png   pipeline run: the camera's image with the measured features
                  (features.csv), their true projection, and the object's model
                  outline (the convex hull of its projected feature points) at the
                  true and at the estimated pose (pose_estimate.json).
arm_camera_view.png  arm run (DIR, or DIR/arm/rank_N of a pipeline run): the
                  model outline at the start of the servo, at each goal switch and
                  at the end (the object's pose in trajectory.csv), and each goal's
                  outline (monitor.json), in the camera of monitor.json.
servo_error.png   arm run: the RMS image feature error (px, log scale) and the
                  object's position error to its current goal (mm) vs time, with the
                  phases shaded, and the monitor's slip (mm) below.
pose_error.png    sweep of pipeline runs (summary.csv): pose error (mm, deg) vs
                  pixel noise (px), each run a point, and the arm's success (held).

Deterministic output: Agg backend, fixed size and dpi, no dates in the metadata.
Exit code 2 with a message naming the file for missing or malformed input.
"""

import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import handsim_plots as hp  # noqa: E402  (the Agg backend, save_figure's fixed dpi and metadata)
import matplotlib.pyplot as plt  # noqa: E402
PHASES = ["move", "approach", "close", "lift", "servo"]


def rot_rpy(r, p, y):
    """R = Rz(y) Ry(p) Rx(r) (URDF roll-pitch-yaw), as rows."""
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def pose(j):
    p = [v * 1e-3 for v in j["position_mm"]]
    r = [math.radians(v) for v in j["rpy_deg"]]
    return rot_rpy(*r), p


def apply(R, p, v):
    return [sum(R[i][k] * v[k] for k in range(3)) + p[i] for i in range(3)]


def project(cam, p_W):
    """Pinhole projection: p_C = R_WCᵀ (p_W - p_WC), (u, v) = (fx X/Z + cx, fy Y/Z + cy); None behind."""
    R, c = pose(cam["X_WC"])
    d = [p_W[i] - c[i] for i in range(3)]
    X, Y, Z = (sum(R[k][i] * d[k] for k in range(3)) for i in range(3))
    if Z <= 0:
        return None
    return cam["fx_px"] * X / Z + cam["cx_px"], cam["fy_px"] * Y / Z + cam["cy_px"]


def hull(pts):
    """2-D convex hull (monotone chain), closed."""
    pts = sorted(set(pts))
    if len(pts) < 3:
        return pts

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lo, up = [], []
    for p in pts:
        while len(lo) >= 2 and cross(lo[-2], lo[-1], p) <= 0:
            lo.pop()
        lo.append(p)
    for p in reversed(pts):
        while len(up) >= 2 and cross(up[-2], up[-1], p) <= 0:
            up.pop()
        up.append(p)
    h = lo[:-1] + up[:-1]
    return h + h[:1]


def outline(ax, cam, R, p, features, **kw):
    uv = [project(cam, apply(R, p, f)) for f in features]
    h = hull([q for q in uv if q is not None])
    if h:
        ax.plot([q[0] for q in h], [q[1] for q in h], **kw)


def image_axes(cam, title):
    fig, ax = plt.subplots(figsize=(6.4, 5.2))
    w, h = cam["width_px"], cam["height_px"]
    ax.add_patch(plt.Rectangle((0, 0), w, h, fill=False, lw=1, color="k"))
    ax.set_xlim(-0.05 * w, 1.05 * w)
    ax.set_ylim(1.05 * h, -0.05 * h)  # image v grows downward
    ax.set_aspect("equal")
    ax.set_xlabel("u (px)")
    ax.set_ylabel("v (px)")
    ax.set_title(title, fontsize=10)
    return fig, ax


def pipeline_view(run, out):
    feats_path = os.path.join(run, "features.csv")
    rows = hp.read_csv_rows(feats_path, ["px_O_m", "py_O_m", "pz_O_m", "u_true_px", "v_true_px", "u_measured_px",
                                         "v_measured_px"], allow_empty=False)
    pe = hp.read_json(os.path.join(run, "pose_estimate.json"), keys=["camera", "true_X_WO", "estimated_X_WO"])
    cam = pe["camera"]
    features = [[hp.cell(r, k, feats_path) for k in ("px_O_m", "py_O_m", "pz_O_m")] for r in rows]
    err = pe.get("error_X_OtrueOest", {}).get("position_mm", [0, 0, 0])
    fig, ax = image_axes(cam, f"camera view: pose error {math.sqrt(sum(e * e for e in err)):.2f} mm")
    outline(ax, cam, *pose(pe["true_X_WO"]), features, color="0.5", lw=2, label="model at the true pose")
    outline(ax, cam, *pose(pe["estimated_X_WO"]), features, color="C3", lw=1, ls="--", label="model at the estimated pose")
    ax.plot([hp.cell(r, "u_true_px", feats_path) for r in rows], [hp.cell(r, "v_true_px", feats_path) for r in rows], "o",
            mfc="none", color="0.3", label="true projection")
    ax.plot([hp.cell(r, "u_measured_px", feats_path) for r in rows], [hp.cell(r, "v_measured_px", feats_path) for r in rows], "x",
            color="C0", label="measured (with noise)")
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    hp.save_figure(fig, out, "camera_view")


def arm_figures(run, out):
    tpath = os.path.join(run, "trajectory.csv")
    rows = hp.read_csv_rows(tpath, ["time_s", "phase", "goal", "image_error_px", "goal_error_m", "slip_m", "object_x_m",
                                    "object_roll_rad", "visible_features"], allow_empty=False)
    mon = hp.read_json(os.path.join(run, "monitor.json"), keys=["camera", "features_O_m", "goals_X_WO", "times_s"])
    cam, features = mon["camera"], mon["features_O_m"]
    t = [hp.cell(r, "time_s", tpath) for r in rows]
    # camera view: the object at the servo's start, at each goal switch, at the end; the goals
    fig, ax = image_axes(cam, "arm: the held object in the camera (solid) and its goals (dashed)")
    for k, g in enumerate(mon["goals_X_WO"]):
        outline(ax, cam, *pose(g), features, color=f"C{k + 1}", ls="--", lw=1.2, label=f"goal {k + 1}")
    marks = [i for i, r in enumerate(rows) if r["phase"] == "4"][:1]
    marks += [i for i in range(1, len(rows)) if rows[i]["goal"] != rows[i - 1]["goal"]] + [len(rows) - 1]
    for n, i in enumerate(marks):
        r = rows[i]
        R = rot_rpy(*(hp.cell(r, f"object_{a}_rad", tpath) for a in ("roll", "pitch", "yaw")))
        p = [hp.cell(r, f"object_{a}_m", tpath) for a in "xyz"]
        outline(ax, cam, R, p, features, color="k", lw=2.2 - 0.4 * min(n, 3), alpha=0.4 + 0.6 * n / max(1, len(marks) - 1),
                label=f"t = {t[i]:.2f} s")
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    hp.save_figure(fig, out, "arm_camera_view")
    # servo error and slip vs time, phases shaded
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 5.6), sharex=True)
    a1b = a1.twinx()
    img = [hp.cell(r, "image_error_px", tpath) for r in rows]
    a1.semilogy(t, [e if math.isfinite(e) and e > 0 else float("nan") for e in img], color="C0", label="image error (px)")
    a1b.plot(t, [1e3 * hp.cell(r, "goal_error_m", tpath) for r in rows], color="C3", lw=1, label="object to goal (mm)")
    a2.plot(t, [1e3 * hp.cell(r, "slip_m", tpath) for r in rows], color="C2", label="slip in the hand (mm)")
    starts = sorted({t[i] for i in range(len(rows)) if i == 0 or rows[i]["phase"] != rows[i - 1]["phase"]})
    for k, s0 in enumerate(starts):
        s1 = starts[k + 1] if k + 1 < len(starts) else t[-1]
        ph = int(float(rows[t.index(s0)]["phase"]))
        for a in (a1, a2):
            a.axvspan(s0, s1, color=f"C{ph}", alpha=0.06, lw=0)
        a1.text((s0 + s1) / 2, 1.02, PHASES[ph], transform=a1.get_xaxis_transform(), ha="center", fontsize=7, rotation=20)
    a1.set_ylabel("RMS image feature error (px)")
    a1b.set_ylabel("object position to goal (mm)")
    a2.set_ylabel("slip (mm)")
    a2.set_xlabel("time (s)")
    h1, l1 = a1.get_legend_handles_labels()
    h2, l2 = a1b.get_legend_handles_labels()
    a1.legend(h1 + h2, l1 + l2, fontsize=8, loc="upper right")
    a2.legend(fontsize=8)
    for a in (a1, a2):
        a.grid(alpha=0.3)
    fig.tight_layout()
    hp.save_figure(fig, out, "servo_error")


def sweep_figure(sweep, out):
    path = os.path.join(sweep, "summary.csv")
    rows = hp.read_csv_rows(path, ["pose_error_mm", "pose_error_deg"], allow_empty=False)
    key = next((k for k in rows[0] if k.endswith("pixel_noise_px")), None)
    if key is None:
        raise hp.InputError(f"{path}: no pixel_noise_px parameter column")
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.8))
    x = [hp.cell(r, key, path) for r in rows]
    held = ["arm_dropped" in r and r["arm_dropped"] not in ("", "nan", "null") and float(r["arm_dropped"]) == 0 for r in rows]
    for a, m, unit in ((a1, "pose_error_mm", "mm"), (a2, "pose_error_deg", "deg")):
        y = [hp.cell(r, m, path) for r in rows]
        a.plot([xi for xi, h in zip(x, held) if h], [yi for yi, h in zip(y, held) if h], "o", color="C2", label="arm held it")
        a.plot([xi for xi, h in zip(x, held) if not h], [yi for yi, h in zip(y, held) if not h], "x", color="C3",
               label="not held (dropped, refused or no arm)")
        a.set_xlabel("pixel noise (px)")
        a.set_ylabel(f"pose error ({unit})")
        a.grid(alpha=0.3)
    a1.legend(fontsize=8)
    rate = sum(held) / len(held)
    fig.suptitle(f"pose estimation error vs pixel noise; arm success {100 * rate:.0f} % of {len(held)} runs", fontsize=10)
    fig.tight_layout()
    hp.save_figure(fig, out, "pose_error")


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--out", default=None)
    a = ap.parse_args(argv)
    if not os.path.isdir(a.dir):
        raise hp.InputError(f"{a.dir}: not a folder")
    out = a.out or a.dir
    kinds = [k for k, f in (("sweep", "summary.csv"), ("pipeline", "pose_estimate.json"), ("arm", "monitor.json"))
             if os.path.exists(os.path.join(a.dir, f))]
    if not kinds:
        raise hp.InputError(f"{a.dir}: neither a pipeline or arm run (pose_estimate.json, monitor.json) nor a sweep (summary.csv)")
    os.makedirs(out, exist_ok=True)
    if "sweep" in kinds:
        sweep_figure(a.dir, out)
    if "pipeline" in kinds:
        pipeline_view(a.dir, out)
        # the arm's last run (the one that held the object, if any), when the pipeline ran the arm
        pe = hp.read_json(os.path.join(a.dir, "pose_estimate.json"))
        ran = [x["folder"] for x in pe.get("arm", []) if x.get("folder")]
        if ran:
            arm_figures(os.path.join(a.dir, ran[-1]), out)
    if "arm" in kinds:
        arm_figures(a.dir, out)


if __name__ == "__main__":
    hp.run_main(main)
