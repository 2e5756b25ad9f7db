# The paper's finger into a wall at four wall stiffnesses: the tip's normal force against time.
# PYTHONPATH=build/python python3 examples/python/stiffness_sweep.py  ->  stiffness_sweep.png
import os, matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import handsim

cfg = os.path.join(os.path.dirname(__file__), "..", "..", "experiments", "configs", "barrett_paper_contact.yaml")
for ke in (1e5, 1e6, 1e7, 1e8):
    r = handsim.run(cfg, duration_s=0.12, overrides={"objects.0.stiffness_N_per_m": ke})
    t = r.trajectory
    plt.plot(t["time_s"] * 1e3, t["tip_fn_N"], label=f"Ke = {ke:.0e} N/m, peak {r.metrics['peak_fn_N']:.1f} N")
plt.xlabel("time (ms)"); plt.ylabel("normal force (N)"); plt.legend(); plt.title("finger into a wall")
plt.savefig("stiffness_sweep.png", dpi=120)
print("stiffness_sweep.png")
