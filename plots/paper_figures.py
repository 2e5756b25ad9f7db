#!/usr/bin/python3
"""The Barrett paper's figures from `handsim run` output folders.

  paper_figures.py [--joint RUN_DIR] [--cartesian RUN_DIR] [--contact RUN_DIR]
                   [--run RUN_DIR] [--out DIR] [--pdf]

--joint      fig3_joint2.png, fig4_joint3.png: joint 2 (proximal) and joint 3 (distal)
             of each finger vs its reference, degrees, with the tracking error.
--cartesian  fig5_cartesian.png: fingertip x, y, z (mm) vs time with the desired
             position, and the path in the plane of motion.
--contact    fig6_contact_force.png: contact normal force vs time and the fingertip
             position vs the wall; fig7_contact_zoom.png: zoom on the force peak.
--run        any run: the figures its columns support (for `handsim run --plot`).
--out        output folder (default: the first input folder). --pdf: PDFs as well.

Any subset of inputs may be given. A failed run (trajectory.partial.csv) is plotted
with a "partial run" note in the title. Exit code 2 with a message naming the path
for missing or malformed input.
"""

import argparse
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import handsim_plots as hp  # noqa: E402

AXES = "xyz"


# ---------------------------------------------------------------- joint figures

def joint_groups(run):
    """{'2': [(label, joint)], '3': [...]} from the header.

    BarrettHand names <finger>_j2 / <finger>_j3 map directly (label = finger, e.g. F1).
    Otherwise (planar finger j1, j2, or any serial chain) the first non-spread joint
    is the proximal one (the paper's joint 2) and the rest are distal (joint 3): the
    paper analyses its planar finger as F3's joints 2 and 3.
    """
    groups = {"2": [], "3": []}
    for j in run.joints():
        m = re.fullmatch(r"(.+?)_j([23])", j)
        if m:
            groups[m.group(2)].append((m.group(1).upper(), j))
    if groups["2"] or groups["3"]:
        return groups, "barrett"
    chain = [j for j in run.joints() if "spread" not in j]
    if chain:
        groups["2"] = [(chain[0], chain[0])]
        groups["3"] = [(j, j) for j in chain[1:]]
    return groups, "chain"


def last_finite(a):
    v = hp.finite(a)
    return v[-1] if v.size else float("nan")


def plot_joint_figure(run, members, which, kind, out_dir, pdf):
    have_ref = any(run.has(j + "_qdes_rad") for _, j in members)
    fig = hp.new_figure(hp.FIGSIZE_SINGLE)
    if have_ref:
        ax, ax_e = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 1.3]})
    else:
        ax, ax_e = fig.subplots(1, 1), None
    t = run.t
    followers = []
    for i, (label, j) in enumerate(members):
        c = hp.finger_color(i)
        q = hp.deg(run.cols[j + "_q_rad"])
        ax.plot(t, q, color=c, label=f"{label}: q (final {last_finite(q):.2f}\u00b0)")
        ref = j + "_qdes_rad"
        if run.has(ref):
            qd = hp.deg(run.cols[ref])
            ax.plot(t, qd, color=c, linestyle="--", linewidth=1.1,
                    label=f"{label}: reference (final {last_finite(qd):.2f}\u00b0)")
            ax_e.plot(t, qd - q, color=c, label=label)
        else:
            followers.append(label)
    if followers:
        ax.plot([], [], " ", label=f"{', '.join(followers)}: no reference (coupled follower)")
    name = "joint 2 (proximal)" if which == "2" else "joint 3 (distal)"
    if kind == "chain":
        name += " \u2014 " + ", ".join(j for _, j in members)
    fig_no = 3 if which == "2" else 4
    ax.set_title(hp.title_with_status(f"Fig. {fig_no}: {name} position vs reference \u2014 {run.name}", run))
    ax.set_ylabel("joint angle (deg)")
    ax.legend(loc="best", ncol=1 if len(members) < 3 else 2)
    if ax_e is not None:
        ax_e.set_ylabel("error q_des \u2212 q (deg)")
        ax_e.set_xlabel("time (s)")
        ax_e.axhline(0.0, color="k", linewidth=0.6)
    else:
        ax.set_xlabel("time (s)")
    stem = "fig3_joint2" if which == "2" else "fig4_joint3"
    return hp.save_figure(fig, out_dir, stem, pdf)


def joint_figures(run, out_dir, pdf):
    groups, kind = joint_groups(run)
    if not groups["2"] and not groups["3"]:
        raise hp.InputError(f"{run.csv_path}: no <joint>_q_rad columns (needed for figs. 3-4)")
    paths = []
    for which in ("2", "3"):
        if groups[which]:
            paths += plot_joint_figure(run, groups[which], which, kind, out_dir, pdf)
        else:
            print(f"note: {run.csv_path}: no joint-{which} column, fig. {3 if which == '2' else 4} skipped")
    return paths


# ------------------------------------------------------------ Cartesian figure

def tip_xyz(run, finger, desired=False):
    key = "_tipdes_" if desired else "_tip_"
    cols = [f"{finger}{key}{a}_m" for a in AXES]
    if not all(run.has(c) for c in cols):
        return None
    return np.column_stack([hp.mm(run.cols[c]) for c in cols])


def motion_plane(arrays):
    """Indices of the two coordinates with the largest range over all points."""
    pts = np.vstack([a for a in arrays if a is not None])
    span = np.nanmax(pts, axis=0) - np.nanmin(pts, axis=0)
    span = np.where(np.isfinite(span), span, -1.0)
    i, j = sorted(np.argsort(-span, kind="stable")[:2])
    return int(i), int(j)


def cartesian_figure(run, out_dir, pdf):
    tips = [f for f in run.fingertips() if tip_xyz(run, f) is not None]
    if not tips:
        raise hp.InputError(f"{run.csv_path}: no <finger>_tip_x_m/_y_m/_z_m columns (needed for fig. 5)")
    with_des = [f for f in tips if tip_xyz(run, f, desired=True) is not None]
    shown = with_des or tips
    fig = hp.new_figure(hp.FIGSIZE_WIDE)
    gs = fig.add_gridspec(3, 2, width_ratios=[1.25, 1])
    ax_t = [fig.add_subplot(gs[0, 0])]
    ax_t += [fig.add_subplot(gs[k, 0], sharex=ax_t[0]) for k in (1, 2)]
    ax_p = fig.add_subplot(gs[:, 1])
    actual = {f: tip_xyz(run, f) for f in shown}
    desired = {f: tip_xyz(run, f, desired=True) for f in shown}
    i_ax, j_ax = motion_plane(list(actual.values()) + list(desired.values()))
    for n, f in enumerate(shown):
        c = hp.finger_color(n)
        p, pd = actual[f], desired[f]
        for k in range(3):
            ax_t[k].plot(run.t, p[:, k], color=c, label=f"{f}: actual")
            if pd is not None:
                ax_t[k].plot(run.t, pd[:, k], color=c, linestyle="--", linewidth=1.1, label=f"{f}: desired")
        ax_p.plot(p[:, i_ax], p[:, j_ax], color=c, label=f"{f}: actual path")
        ax_p.plot(p[:1, i_ax], p[:1, j_ax], "o", color=c, markersize=5)
        if pd is not None:
            ax_p.plot(pd[:, i_ax], pd[:, j_ax], color=c, linestyle="--", linewidth=1.1, label=f"{f}: desired path")
            ax_p.plot(pd[-1:, i_ax], pd[-1:, j_ax], "*", color=c, markersize=10,
                      label=f"{f}: final desired ({pd[-1, i_ax]:.1f}, {pd[-1, j_ax]:.1f}) mm")
    for k in range(3):
        ax_t[k].set_ylabel(f"tip {AXES[k]} (mm)")
    ax_t[2].set_xlabel("time (s)")
    ax_t[0].legend(loc="best")
    ax_t[0].set_title("fingertip position in World")
    ax_p.set_xlabel(f"{AXES[i_ax]} (mm)")
    ax_p.set_ylabel(f"{AXES[j_ax]} (mm)")
    ax_p.set_aspect("equal", adjustable="datalim")
    ax_p.set_title(f"path in the {AXES[i_ax]}\u2013{AXES[j_ax]} plane (o: start)")
    ax_p.legend(loc="best")
    fig.suptitle(hp.title_with_status(f"Fig. 5: fingertip Cartesian position \u2014 {run.name}", run))
    return hp.save_figure(fig, out_dir, "fig5_cartesian", pdf)


# -------------------------------------------------------------- contact figures

def wall_reference(run):
    """(axis index or None, direction, wall coordinate, label) for the first half-space
    object in meta.json, or None. Axis-aligned normals give plain World coordinates."""
    objects = (run.meta.get("config") or {}).get("objects") or []
    for o in objects:
        if o.get("shape", "half_space") != "half_space":
            continue
        try:
            n = np.asarray(o["normal"], dtype=float)
            p = np.asarray(o["position_m"], dtype=float)
        except (KeyError, TypeError, ValueError):
            continue
        if n.shape != (3,) or p.shape != (3,) or not np.linalg.norm(n) > 0:
            continue
        n = n / np.linalg.norm(n)
        k = int(np.argmax(np.abs(n)))
        name = o.get("name") or "wall"
        if abs(n[k]) > 0.999:
            e = np.zeros(3)
            e[k] = 1.0
            return e, float(p[k]), f"tip {AXES[k]} (mm)", f"{name} surface ({AXES[k]}e = {p[k] * 1e3:.2f} mm)"
        d = -n  # into the object
        return d, float(d @ p), "tip position along \u2212n (mm)", f"{name} surface"
    return None


def contact_peak(run, contacts):
    best = (-np.inf, None, None)
    for c in contacts:
        f = run.cols[c + "_fn_N"]
        if np.any(np.isfinite(f)):
            i = int(np.nanargmax(f))
            if f[i] > best[0]:
                best = (float(f[i]), i, c)
    return best


def zoom_window(t, f, i_peak):
    """[t_lo, t_hi] around the peak: where f stays above half the peak, widened by twice
    that width on each side (at least 20 samples wide)."""
    level = 0.5 * f[i_peak]
    lo = hi = i_peak
    while lo > 0 and np.isfinite(f[lo - 1]) and f[lo - 1] > level:
        lo -= 1
    while hi < len(f) - 1 and np.isfinite(f[hi + 1]) and f[hi + 1] > level:
        hi += 1
    dt = float(np.nanmedian(np.diff(t))) if len(t) > 1 else 1.0
    w = max(t[hi] - t[lo], 4 * dt)
    return max(t[0], t[lo] - 2 * w), min(t[-1], t[hi] + 2 * w)


def contact_figures(run, out_dir, pdf):
    contacts = run.contacts()
    if not contacts:
        raise hp.InputError(f"{run.csv_path}: no <contact>_fn_N columns (needed for figs. 6-7)")
    t = run.t
    peak, i_peak, c_peak = contact_peak(run, contacts)
    has_peak = i_peak is not None and peak > 0

    # Fig. 6: force vs time, and the finger position vs the wall.
    fig = hp.new_figure(hp.FIGSIZE_SINGLE)
    ax_f, ax_x = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    for n, c in enumerate(contacts):
        ax_f.plot(t, run.cols[c + "_fn_N"], color=hp.finger_color(n), label=f"{c}: normal force")
    if has_peak:
        ax_f.plot([t[i_peak]], [peak], "v", color="k", label=f"peak {peak:.1f} N at t = {t[i_peak]:.4f} s")
    else:
        ax_f.plot([], [], " ", label="no contact force in this run")
    ax_f.set_ylabel("contact normal force (N)")
    ax_f.legend(loc="best")
    ax_f.set_title(hp.title_with_status(f"Fig. 6: contact force \u2014 {run.name}", run))
    wall = wall_reference(run)
    tips = [f for f in run.fingertips() if tip_xyz(run, f) is not None]
    if wall is not None and tips:
        direction, wall_coord, ylabel, wall_label = wall
        for n, f in enumerate(tips):
            s = tip_xyz(run, f) @ direction
            ax_x.plot(t, s, color=hp.finger_color(n), label=f"{f} tip")
        ax_x.axhline(wall_coord * 1e3, color="k", linestyle="--", linewidth=1.0, label=wall_label)
        ax_x.set_ylabel(ylabel)
        ax_x.set_title("fingertip position vs the wall")
    else:
        for n, c in enumerate(contacts):
            if run.has(c + "_depth_m"):
                ax_x.plot(t, hp.mm(run.cols[c + "_depth_m"]), color=hp.finger_color(n), label=f"{c}: depth")
        ax_x.axhline(0.0, color="k", linestyle="--", linewidth=1.0, label="wall surface (depth 0)")
        ax_x.set_ylabel("penetration depth (mm)")
        ax_x.set_title("penetration into the wall (> 0: in contact)")
    ax_x.set_xlabel("time (s)")
    ax_x.legend(loc="best")
    paths = hp.save_figure(fig, out_dir, "fig6_contact_force", pdf)

    # Fig. 7: zoom on the peak, samples marked.
    fig = hp.new_figure(hp.FIGSIZE_SINGLE)
    ax = fig.subplots(1, 1)
    for n, c in enumerate(contacts):
        ax.plot(t, run.cols[c + "_fn_N"], color=hp.finger_color(n), marker=".", markersize=3, label=f"{c}")
    if has_peak:
        lo, hi = zoom_window(t, run.cols[c_peak + "_fn_N"], i_peak)
        ax.set_xlim(lo, hi)
        inside = (t >= lo) & (t <= hi)
        vals = np.concatenate([hp.finite(run.cols[c + "_fn_N"][inside]) for c in contacts] + [np.zeros(1)])
        ax.set_ylim(min(0.0, vals.min()) - 0.05 * peak, 1.12 * peak)
        ax.plot([t[i_peak]], [peak], "v", color="k")
        ax.annotate(f"peak {peak:.2f} N\nt = {t[i_peak]:.5f} s ({c_peak})", (t[i_peak], peak),
                    xytext=(12, -6), textcoords="offset points", va="top", fontsize=9)
        title = f"Fig. 7: contact force, zoom on the peak \u2014 {run.name}"
    else:
        title = f"Fig. 7: contact force (no contact in this run) \u2014 {run.name}"
    ax.set_title(hp.title_with_status(title, run))
    ax.set_xlabel("time (s)")
    ax.set_ylabel("contact normal force (N)")
    ax.legend(loc="lower right")
    paths += hp.save_figure(fig, out_dir, "fig7_contact_zoom", pdf)
    return paths


def auto_figures(run, out_dir, pdf):
    paths = []
    if run.actuated_joints():
        paths += joint_figures(run, out_dir, pdf)
    if any(tip_xyz(run, f, desired=True) is not None for f in run.fingertips()):
        paths += cartesian_figure(run, out_dir, pdf)
    if run.contacts():
        paths += contact_figures(run, out_dir, pdf)
    if not paths:
        raise hp.InputError(f"{run.csv_path}: no columns any paper figure can use")
    return paths


def check_columns(run, figure):
    """Raises InputError (naming the file) when the run lacks the columns `figure` needs."""
    if figure is joint_figures and not run.joints():
        raise hp.InputError(f"{run.csv_path}: no <joint>_q_rad columns (needed for figs. 3-4)")
    if figure is cartesian_figure and not any(tip_xyz(run, f) is not None for f in run.fingertips()):
        raise hp.InputError(f"{run.csv_path}: no <finger>_tip_x_m/_y_m/_z_m columns (needed for fig. 5)")
    if figure is contact_figures and not run.contacts():
        raise hp.InputError(f"{run.csv_path}: no <contact>_fn_N columns (needed for figs. 6-7)")


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("--joint", metavar="RUN_DIR", help="joint-space run: figs. 3-4")
    ap.add_argument("--cartesian", metavar="RUN_DIR", help="Cartesian run: fig. 5")
    ap.add_argument("--contact", metavar="RUN_DIR", help="contact run: figs. 6-7")
    ap.add_argument("--run", metavar="RUN_DIR", help="any run: every figure its columns support")
    ap.add_argument("--out", metavar="DIR", help="output folder (default: the first input folder)")
    ap.add_argument("--pdf", action="store_true", help="also write PDFs")
    a = ap.parse_args(argv)
    jobs = [(d, f) for d, f in ((a.joint, joint_figures), (a.cartesian, cartesian_figure),
                                (a.contact, contact_figures), (a.run, auto_figures)) if d]
    if not jobs:
        ap.error("give at least one of --joint, --cartesian, --contact, --run")
    runs = [(hp.Run(d), f) for d, f in jobs]  # check every input before writing anything
    for run, f in runs:
        check_columns(run, f)
    out = a.out or jobs[0][0]
    hp.apply_style()
    for run, f in runs:
        f(run, out, a.pdf)
    return 0


if __name__ == "__main__":
    hp.run_main(main)
