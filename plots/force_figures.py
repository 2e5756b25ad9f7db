#!/usr/bin/python3
"""Contact force under position control and under force control, from `handsim run` folders.

  force_figures.py --position RUN_DIR --force RUN_DIR [--sweep SWEEP_DIR] [--out DIR] [--pdf]

--position  a position-controlled run into the wall (barrett_paper_contact.yaml)
--force     the force-controlled run (barrett_paper_force.yaml)
--sweep     optional: a force-tracking sweep over Ke (force_stiffness_sweep.yaml):
            force_sweep_ke.png, located peak and final force error vs Ke (summary.csv)
--out       output folder (default: the --force folder). --pdf: PDFs as well.

force_control_comparison.png: top, the summed contact normal force vs time of both runs
with each run's located peak (meta.json peak_fn_N) in the legend; bottom, the force run
alone around its target (meta.json fn_target_N) with the 1 % band, from just before contact
to 0.1 s after. Exit code 2 naming the path on bad input.
"""

import argparse
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import handsim_plots as hp  # noqa: E402


def total_force(run):
    names = run.contacts()
    if not names:
        raise hp.InputError(f"{run.csv_path}: no <contact>_fn_N column")
    return sum(run.cols[n + "_fn_N"] for n in names)


def metric(run, name):
    v = (run.meta.get("metrics") or {}).get(name)
    return float(v) if v is not None else float("nan")


def comparison_figure(pos, frc, out_dir, pdf):
    fig = hp.new_figure(hp.FIGSIZE_WIDE)
    top, bottom = fig.subplots(2, 1)
    for run, label, color in ((pos, "position control (joint computed torque)", "#d62728"),
                              (frc, "force control (impedance, force tracking)", "#1f77b4")):
        f = total_force(run)
        peak = metric(run, "peak_fn_N")
        top.plot(run.t, f, color=color, label=f"{label}: peak {peak:.1f} N")
        if np.isfinite(peak):
            top.axhline(peak, color=color, linestyle=":", linewidth=0.8)
    top.set_xlabel("time (s)")
    top.set_ylabel("contact normal force (N)")
    top.set_title(hp.title_with_status("Contact force: position vs force control", frc))
    top.legend(loc="upper right")
    f = total_force(frc)
    fd = metric(frc, "fn_target_N")
    bottom.plot(frc.t, f, color="#1f77b4", marker=".", markersize=2, label="force control")
    touching = np.nonzero(f > 0)[0]
    if touching.size:  # from just before contact to 0.1 s after
        t0 = frc.t[touching[0]]
        bottom.set_xlim(t0 - 0.01, min(t0 + 0.1, frc.t[-1]))
    if np.isfinite(fd):
        bottom.axhline(fd, color="k", linewidth=0.8, label=f"target {fd:g} N")
        bottom.axhspan(0.99 * fd, 1.01 * fd, color="k", alpha=0.1, label="1 % band")
        bottom.set_ylim(0, 1.6 * max(fd, np.nanmax(f)))
    bottom.set_xlabel("time (s)")
    bottom.set_ylabel("contact normal force (N)")
    bottom.legend(loc="lower right")
    return hp.save_figure(fig, out_dir, "force_control_comparison", pdf)


def sweep_figure(sweep_dir, out_dir, pdf):
    path = os.path.join(sweep_dir, "summary.csv")
    if not os.path.isfile(path):
        raise hp.InputError(f"{path}: not found")
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    key = "objects.0.stiffness_N_per_m"
    if not rows or key not in rows[0] or "peak_fn_N" not in rows[0]:
        raise hp.InputError(f"{path}: needs columns {key} and peak_fn_N")
    num = lambda r, k: float(r[k]) if r.get(k) not in (None, "", "null") else float("nan")  # noqa: E731
    rows.sort(key=lambda r: num(r, key))
    ke = np.array([num(r, key) for r in rows])
    fig = hp.new_figure()
    a, b = fig.subplots(2, 1, sharex=True)
    a.semilogx(ke, [num(r, "peak_fn_N") for r in rows], "o-", label="located peak")
    a.semilogx(ke, [num(r, "fn_final_N") for r in rows], "s-", label="final force")
    a.set_ylabel("force (N)")
    a.set_title("Force tracking with an unknown wall stiffness")
    a.legend()
    b.semilogx(ke, [num(r, "fn_final_error_pct") for r in rows], "o-", label="final error")
    b.semilogx(ke, [num(r, "fn_overshoot_pct") for r in rows], "s-", label="overshoot")
    b.set_xlabel("wall stiffness Ke (N/m)")
    b.set_ylabel("% of the target")
    b.legend()
    return hp.save_figure(fig, out_dir, "force_sweep_ke", pdf)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("--position", metavar="RUN_DIR", required=True)
    ap.add_argument("--force", metavar="RUN_DIR", required=True)
    ap.add_argument("--sweep", metavar="SWEEP_DIR")
    ap.add_argument("--out", metavar="DIR")
    ap.add_argument("--pdf", action="store_true")
    args = ap.parse_args(argv)
    hp.apply_style()
    out = args.out or args.force
    comparison_figure(hp.Run(args.position), hp.Run(args.force), out, args.pdf)
    if args.sweep:
        sweep_figure(args.sweep, out, args.pdf)
    return 0


if __name__ == "__main__":
    hp.run_main(main)
