#!/usr/bin/python3
"""Grasp-planning figures from a kind-plan run folder (`handsim run`).

  plan_figures.py PLAN_DIR [--out DIR]

plan_energy.png  the annealing trace of every restart (plan.csv): the accepted
                 state's energy and the lowest energy so far vs step, with the
                 temperature T(k) = T0 exp(-c k^(1/d)) on a second (log) axis.
plan_grasps.png  the ranked grasps (grasps.csv): planned epsilon and, for the grasps
                 executed in the dynamics, the executed epsilon (held grasps filled,
                 the others hatched, "not run" where the dynamics refused the
                 pre-grasp); the GWS volume below.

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


def energy_figure(rows, path_csv, out):
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax_t = ax.twinx()
    restarts = sorted({int(r["restart"]) for r in rows})
    for k in restarts:
        mine = [r for r in rows if int(r["restart"]) == k]
        steps = [hp.cell(r, "step", path_csv) for r in mine]
        # +inf (illegal) energies are not drawn
        energy = [hp.cell(r, "energy", path_csv) for r in mine]
        shown = [e if math.isfinite(e) else float("nan") for e in energy]
        best, lowest = [], float("inf")
        for e in energy:
            lowest = min(lowest, e)
            best.append(lowest if math.isfinite(lowest) else float("nan"))
        line, = ax.plot(steps, shown, lw=0.6, alpha=0.6, label=f"restart {k}: energy")
        ax.plot(steps, best, lw=1.6, color=line.get_color(), label=f"restart {k}: lowest so far")
        if k == restarts[0]:
            ax_t.semilogy(steps, [hp.cell(r, "temperature", path_csv) for r in mine], "k:", lw=1, label="temperature")
    ax.set_xlabel("annealing step")
    ax.set_ylabel("energy (potential quality: -epsilon)")
    ax_t.set_ylabel("temperature T(k)")
    ax.grid(alpha=0.3)
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax_t.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=7, ncol=2, loc="upper right")
    ax.set_title("simulated annealing: energy and temperature per step")
    fig.tight_layout()
    hp.save_figure(fig, out, "plan_energy")


def grasps_figure(rows, path_csv, out):
    fig, (ax, ax_v) = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    ranks = [int(r["rank"]) for r in rows]
    planned = [hp.cell(r, "epsilon", path_csv) for r in rows]
    ax.bar([k - 0.2 for k in ranks], planned, 0.4, color="tab:blue", label="planned (kinematic closing)")
    for k, r in zip(ranks, rows):
        if r["executed_status"] == "not_executed":
            continue
        if r["executed_status"] not in ("ok", "failed"):  # the dynamics refused the pre-grasp
            ax.text(k + 0.2, 0, "not run", rotation=90, ha="center", va="bottom", fontsize=7)
            continue
        e = hp.cell(r, "executed_epsilon", path_csv)
        e = e if math.isfinite(e) else 0.0
        held = r["held"] == "1"
        ax.bar(k + 0.2, e, 0.4, color="tab:green" if held else "white", edgecolor="tab:green",
               hatch=None if held else "//", label="executed, held" if held else "executed, not held")
    h, lab = ax.get_legend_handles_labels()
    uniq = dict(zip(lab, h))
    ax.legend(uniq.values(), uniq.keys(), fontsize=8)
    ax.set_ylabel("epsilon")
    ax.grid(alpha=0.3, axis="y")
    ax.set_title("ranked planned grasps: quality planned and in the dynamics")
    ax_v.bar(ranks, [hp.cell(r, "volume", path_csv) for r in rows], 0.6, color="tab:orange")
    ax_v.set_ylabel("GWS volume")
    ax_v.set_xlabel("rank")
    ax_v.set_xticks(ranks)
    ax_v.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    hp.save_figure(fig, out, "plan_grasps")


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("plan_dir")
    ap.add_argument("--out", default=None, help="output folder (default: PLAN_DIR)")
    a = ap.parse_args(argv)
    if not os.path.isdir(a.plan_dir):
        raise hp.InputError(f"{a.plan_dir}: not a folder")
    out = a.out or a.plan_dir
    os.makedirs(out, exist_ok=True)
    trace_csv = os.path.join(a.plan_dir, "plan.csv")
    grasps_csv = os.path.join(a.plan_dir, "grasps.csv")
    trace = hp.read_csv_rows(trace_csv, ["restart", "step", "temperature", "energy"])
    grasps = hp.read_csv_rows(grasps_csv, ["rank", "epsilon", "volume", "executed_status", "executed_epsilon", "held"])
    if not trace:
        raise hp.InputError(f"{trace_csv}: no steps")
    energy_figure(trace, trace_csv, out)
    grasps_figure(grasps, grasps_csv, out)


if __name__ == "__main__":
    hp.run_main(main)
