#!/usr/bin/env bash
# plots/: the paper and sweep figure scripts on synthetic run/sweep folders written in
# the formats `handsim run` / `handsim sweep` produce (trajectory.csv, meta.json,
# summary.csv, sweep.json; trajectory and grasp sweeps). Checks: each expected PNG (and PDF) exists and is a valid
# non-empty file, a second run gives byte-identical files, and bad input (a missing
# folder, an unknown metric) exits non-zero with a message naming the path.
# Usage: plots_test.sh [REPO_ROOT]   (PLOTS_TEST_KEEP=DIR keeps the figures)
set -u
root=$(cd "${1:-$(dirname "$0")/..}" && pwd)
py=/usr/bin/python3
[ -x "$py" ] || py=python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fail=1; }

# ---- synthetic inputs ------------------------------------------------------------
"$py" - "$tmp" <<'EOF' || { echo "FAIL synthetic data generation"; exit 1; }
import json, math, os, sys
root = sys.argv[1]
dt, n = 1e-3, 400
T = 0.05                      # exponential reference time constant ([Barrett2013] eq. 17)
def ref(q0, qf, t): return q0 + (qf - q0) * (1 - math.exp(-t / T))
def lag(q0, qf, t):           # critically damped follower of the reference
    w = 60.0
    return q0 + (qf - q0) * (1 - (1 + w * t) * math.exp(-w * t)) * (1 - math.exp(-t / T)) ** 0.3
def write(d, name, header, rows, meta):
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join("nan" if isinstance(v, float) and math.isnan(v) else repr(v) for v in r) + "\n")
    with open(os.path.join(d, "meta.json"), "w") as f:
        json.dump(meta, f, indent=1)
rad = math.radians

# Planar finger: joint-space tracking, tip in the World x-z plane, a wall at x = 0.07 m.
l1 = l2 = 0.05; xe = 0.07; Ke = 2e4
q0, qf = [rad(60), rad(60)], [rad(20), rad(30)]
hdr = ["time_s"]
for j in ("j1", "j2"):
    hdr += [f"{j}_q_rad", f"{j}_qdes_rad", f"{j}_qdot_rad_per_s", f"{j}_tau_Nm"]
hdr += [f"finger_tip_{a}_m" for a in "xyz"] + [f"finger_tipdes_{a}_m" for a in "xyz"]
hdr += ["tip_wall_depth_m", "tip_wall_fn_N"]
rows = []
for k in range(n):
    t = k * dt
    qs = [lag(q0[i], qf[i], t) for i in range(2)]
    qd = [ref(q0[i], qf[i], t) for i in range(2)]
    r = [t]
    for i in range(2):
        r += [qs[i], qd[i], (qd[i] - qs[i]) / T, 0.1 * (qd[i] - qs[i])]
    x = l1 * math.cos(qs[0]) + l2 * math.cos(qs[0] + qs[1])
    z = l1 * math.sin(qs[0]) + l2 * math.sin(qs[0] + qs[1])
    xd = l1 * math.cos(qd[0]) + l2 * math.cos(qd[0] + qd[1])
    zd = l1 * math.sin(qd[0]) + l2 * math.sin(qd[0] + qd[1])
    depth = max(0.0, x - xe)
    r += [x, 0.0, z, xd, 0.0, zd, depth, Ke * depth]
    rows.append(r)
cfg = {"objects": [{"name": "wall", "shape": "half_space", "position_m": [xe, 0, 0],
                    "normal": [-1, 0, 0], "stiffness_N_per_m": Ke}]}
write(os.path.join(root, "planar"), "trajectory.csv", hdr, rows,
      {"status": "ok", "t_end_s": (n - 1) * dt, "reason": "", "config": cfg, "metrics": {}})

# Contact run with a sharp impact peak (~175 N) and no wall info in meta (depth fallback).
hdr = ["time_s", "j1_q_rad", "j1_qdes_rad", "j2_q_rad", "j2_qdes_rad", "tip_wall_depth_m", "tip_wall_fn_N"]
rows = []
for k in range(n):
    t = k * dt
    d = 0.0 if t < 0.1 else 1e-4 * (1 - math.exp(-(t - 0.1) / 0.01))
    f = 0.0 if t < 0.1 else 175.0 * math.exp(-((t - 0.104) / 0.002) ** 2) + 40.0 * (1 - math.exp(-(t - 0.1) / 0.01))
    rows.append([t, 0.3, 0.35, 0.5, 0.52, d, f])
write(os.path.join(root, "contact"), "trajectory.csv", hdr, rows,
      {"status": "ok", "t_end_s": (n - 1) * dt, "reason": "", "config": {"objects": []}, "metrics": {}})

# BarrettHand, uncoupled (the paper's Table II), all joints with references.
targets = {"f1": (25, 35), "f2": (10, 25), "f3": (15, 30)}
joints = ["f1_spread", "f1_j2", "f1_j3", "f2_spread", "f2_j2", "f2_j3", "f3_j2", "f3_j3"]
def final(j):
    return 0.0 if "spread" in j else rad(targets[j[:2]][0 if j.endswith("j2") else 1])
def barrett(coupled, partial):
    hdr = ["time_s"]
    for j in joints:
        hdr.append(f"{j}_q_rad")
        if not (coupled and j.endswith("j3")) and not (coupled and j == "f2_spread"):
            hdr += [f"{j}_qdes_rad", f"{j}_qdot_rad_per_s", f"{j}_tau_Nm"]
    hdr += [f"{f}_tip_{a}_m" for f in ("f1", "f2", "f3") for a in "xyz"]
    hdr += ["f3_tipdes_x_m", "f3_tipdes_y_m", "f3_tipdes_z_m"]
    m = n // 2 if partial else n
    rows = []
    for k in range(m):
        t = k * dt
        r = [t]
        for j in joints:
            q, qd = lag(0.0, final(j), t), ref(0.0, final(j), t)
            r.append(q)
            if not (coupled and j.endswith("j3")) and not (coupled and j == "f2_spread"):
                r += [qd, 0.0, 0.01]
        for f, (a2, a3) in targets.items():
            th2, th3 = lag(0, rad(a2), t), lag(0, rad(a3), t)
            y = 0.05 + 0.07 * math.cos(th2) + 0.055 * math.cos(th2 + th3)
            z = 0.07 * math.sin(th2) + 0.055 * math.sin(th2 + th3)
            r += [0.025 if f != "f3" else 0.0, y, z]
        th2, th3 = ref(0, rad(15), t), ref(0, rad(30), t)
        r += [0.0, 0.05 + 0.07 * math.cos(th2) + 0.055 * math.cos(th2 + th3),
              0.07 * math.sin(th2) + 0.055 * math.sin(th2 + th3)]
        rows.append(r)
    if partial:
        rows[-1][1] = float("nan")
    return hdr, rows
h, r = barrett(False, False)
write(os.path.join(root, "barrett"), "trajectory.csv", h, r,
      {"status": "ok", "t_end_s": (n - 1) * dt, "reason": "", "config": {}, "metrics": {}})
h, r = barrett(True, True)
write(os.path.join(root, "barrett_failed"), "trajectory.partial.csv", h, r,
      {"status": "failed", "t_end_s": (n // 2 - 1) * dt, "reason": "integrator: step size too small (diverged)",
       "config": {}, "metrics": {}})

# A 3 x 2 sweep (stiffness x Kp), one failed run.
sw = os.path.join(root, "sweep")
os.makedirs(os.path.join(sw, "runs"), exist_ok=True)
params = ["objects.0.stiffness_N_per_m", "controller.kp"]
metrics = ["status", "t_end_s", "peak_fn_N", "t_peak_s", "steady_fn_N", "rms_joint_error_rad",
           "final_joint_error_rad", "rms_tip_error_m", "final_tip_error_m", "overshoot_rad",
           "settling_time_s", "saturated_samples"]
with open(os.path.join(sw, "summary.csv"), "w") as f:
    f.write(",".join(["run_index", "run_id"] + params + metrics) + "\n")
    i = 0
    for ke in (1e3, 1e5, 1e7):
        for kp in (100, 400):
            rid = f"{0x1234abcd00000000 + i:016x}"
            if ke == 1e7 and kp == 400:
                vals = ["failed", "0.0123"] + ["nan"] * 9 + ["0"]
                os.makedirs(os.path.join(sw, "runs", rid), exist_ok=True)
                with open(os.path.join(sw, "runs", rid, "meta.json"), "w") as m:
                    json.dump({"status": "failed", "t_end_s": 0.0123, "reason": "state became nan"}, m)
            else:
                peak = 3.0 * math.sqrt(ke) * math.sqrt(kp / 100)
                vals = ["ok", "0.4", repr(peak), "0.104", repr(0.3 * peak), "0.01", "0.001", "nan", "nan",
                        "0.02", "0.2", "0"]
            f.write(",".join([str(i), rid, repr(ke), str(kp)] + vals) + "\n")
            i += 1
with open(os.path.join(sw, "sweep.json"), "w") as f:
    json.dump({"parameters": params, "mode": "product"}, f)

# A kind-grasp sweep, 4 mug offsets x 3 friction coefficients (summary.csv as `handsim sweep`
# writes it: ..., status, t_end_s, <grasp metrics>, reason): no force closure at the two
# smallest offsets, one failed run; and a one-parameter grasp sweep (epsilon vs mu).
def grasp_sweep(d, params, points, fail_at):
    os.makedirs(os.path.join(d, "runs"), exist_ok=True)
    gm = ["force_closure", "epsilon", "volume", "min_facet_margin", "num_contacts", "links_in_contact",
          "breakaways", "first_breakaway_s"]
    runs = []
    with open(os.path.join(d, "summary.csv"), "w") as f:
        f.write(",".join(["run_index", "run_id"] + params + ["status", "t_end_s"] + gm + ["reason"]) + "\n")
        for i, (values, y, mu) in enumerate(points):
            rid = f"{0x9a5e000000000000 + i:016x}"
            runs.append({"index": i, "id": rid, "values": values})
            meta = {"run_id": rid, "kind": "grasp", "status": "ok", "t_end_s": 1.5, "reason": "",
                    "config": {"kind": "grasp", "objects": [{"name": "mug", "shape": "cylinder", "mu": mu}]}}
            if i == fail_at:
                meta.update(status="failed", t_end_s=0.4321, reason="cvode: too many convergence failures")
                row = ["failed", "0.4321"] + ["nan"] * len(gm) + ['"cvode: too many convergence failures"']
            else:
                fc = y >= 20
                eps = 0.012 * (y - 10) * mu if fc else 0.0
                vol = 0.1 * mu ** 2 * (1 + y / 10)
                nc = 14 if y == 20 else (10 if fc else 6)
                row = ["ok", "1.5", str(int(fc)), repr(eps), repr(vol), repr(eps if fc else -0.3 / mu), str(nc),
                       "5" if fc else "3", "2" if fc else "0", repr(0.7 - y / 100) if fc else "nan", ""]
            meta["metrics"] = {}
            os.makedirs(os.path.join(d, "runs", rid), exist_ok=True)
            with open(os.path.join(d, "runs", rid, "meta.json"), "w") as m:
                json.dump(meta, m, indent=1)
            f.write(",".join([str(i), rid] + values + row) + "\n")
    with open(os.path.join(d, "sweep.json"), "w") as f:
        json.dump({"mode": "product", "parameters": params, "total_runs": len(runs), "runs": runs}, f, indent=1)
grasp_sweep(os.path.join(root, "grasp_sweep"), ["objects.0.position_mm.1", "objects.0.mu"],
            [([str(y), m], y, float(m)) for y in (0, 10, 20, 40) for m in ("0.3", "0.6", "1.0")], fail_at=10)
grasp_sweep(os.path.join(root, "grasp_sweep_mu"), ["objects.0.mu"],
            [([m], 20 if m != "0.2" else 0, float(m)) for m in ("0.2", "0.5", "0.8", "1.1")], fail_at=2)
EOF
# Vision: a pipeline run (features.csv, pose_estimate.json) and an arm run (trajectory.csv,
# monitor.json) of a cube seen by a camera 2 m away, in the formats kinds pipeline and arm write.
"$py" - "$tmp" <<'EOF' || { echo "FAIL synthetic vision data generation"; exit 1; }
import json, math, os, sys
root = sys.argv[1]
cam = {"fx_px": 2500, "fy_px": 2500, "cx_px": 320, "cy_px": 240, "width_px": 640, "height_px": 480,
       "X_WC": {"position_mm": [2000, 0, 0], "rpy_deg": [-90, 0, 90]}}  # looking along -x_W
cube = [[sx * 0.04, sy * 0.04, sz * 0.04] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
def uv(p):  # this camera: x_C = -y_W, y_C = -z_W, z_C = 2 - x_W
    Z = 2.0 - p[0]
    return 2500 * -p[1] / Z + 320, 2500 * -p[2] / Z + 240
d = os.path.join(root, "vision_pipeline"); os.makedirs(d)
with open(os.path.join(d, "features.csv"), "w") as f:
    f.write("feature,px_O_m,py_O_m,pz_O_m,visible,u_true_px,v_true_px,u_measured_px,v_measured_px\n")
    for i, p in enumerate(cube):
        u, v = uv(p)
        f.write(f"{i},{p[0]!r},{p[1]!r},{p[2]!r},1,{u!r},{v!r},{u + 0.3!r},{v - 0.2!r}\n")
pose0 = {"position_mm": [0, 0, 0], "rpy_deg": [0, 0, 0]}
est = {"position_mm": [1.0, -0.5, 0.2], "rpy_deg": [0.1, 0, 0.2]}
json.dump({"camera": cam, "true_X_WO": pose0, "estimated_X_WO": est, "error_X_OtrueOest": est},
          open(os.path.join(d, "pose_estimate.json"), "w"))
d = os.path.join(root, "vision_arm"); os.makedirs(d)
goals = [{"position_mm": [0, 100, 50], "rpy_deg": [0, 0, 0]}, {"position_mm": [0, 150, 100], "rpy_deg": [0, 0, 15]}]
json.dump({"camera": cam, "features_O_m": cube, "goals_X_WO": goals, "times_s": {"grasp": 0.5, "closed": 1.0, "lifted": 1.5}},
          open(os.path.join(d, "monitor.json"), "w"))
with open(os.path.join(d, "trajectory.csv"), "w") as f:
    f.write("time_s,phase,goal,image_error_px,visible_features,goal_error_m,slip_m,contacts,"
            "object_x_m,object_y_m,object_z_m,object_roll_rad,object_pitch_rad,object_yaw_rad\n")
    for k in range(401):
        t = k * 0.01
        ph = 0 if t < 0.3 else 1 if t < 0.5 else 2 if t < 1.0 else 3 if t < 1.5 else 4
        g = 0 if t < 2.8 else 1
        e = float("nan") if ph < 4 else 150 * math.exp(-1.5 * (t - (1.5 if g == 0 else 2.8)))
        y = 0.1 * (1 - math.exp(-1.5 * max(0, t - 1.5)))
        f.write(f"{t!r},{ph},{g},{e!r},8,{e * 1e-4!r},{1e-4 * t!r},6,0.0,{y!r},0.05,0.0,0.0,0.0\n")
EOF
ok "synthetic inputs in $tmp"

paper() { "$py" "$root/plots/paper_figures.py" "$@"; }
sweepfig() { "$py" "$root/plots/sweep_figures.py" "$@"; }

generate() {  # output folder
  local o=$1 rc=0
  paper --joint "$tmp/barrett" --cartesian "$tmp/barrett" --contact "$tmp/planar" --out "$o/barrett" --pdf \
    >"$o.log" 2>&1 || rc=1
  paper --joint "$tmp/planar" --cartesian "$tmp/planar" --out "$o/planar" >>"$o.log" 2>&1 || rc=1
  paper --contact "$tmp/contact" --out "$o/contact" >>"$o.log" 2>&1 || rc=1
  paper --run "$tmp/barrett_failed" --out "$o/failed" >>"$o.log" 2>&1 || rc=1
  sweepfig "$tmp/sweep" --out "$o/sweep" --pdf >>"$o.log" 2>&1 || rc=1
  sweepfig "$tmp/sweep" --out "$o/sweep_metric" --x controller.kp --line objects.0.stiffness_N_per_m \
    --metric steady_fn_N >>"$o.log" 2>&1 || rc=1
  sweepfig "$tmp/grasp_sweep" --out "$o/grasp" --pdf >>"$o.log" 2>&1 || rc=1
  sweepfig "$tmp/grasp_sweep" --out "$o/grasp_volume" --metric volume >>"$o.log" 2>&1 || rc=1
  sweepfig "$tmp/grasp_sweep_mu" --out "$o/grasp_mu" >>"$o.log" 2>&1 || rc=1
  "$py" "$root/plots/force_figures.py" --position "$tmp/contact" --force "$tmp/planar" --out "$o/force" \
    >>"$o.log" 2>&1 || rc=1
  "$py" "$root/plots/vision_figures.py" "$tmp/vision_pipeline" --out "$o/vision" >>"$o.log" 2>&1 || rc=1
  "$py" "$root/plots/vision_figures.py" "$tmp/vision_arm" --out "$o/vision_arm" >>"$o.log" 2>&1 || rc=1
  return $rc
}

for o in out1 out2; do
  if generate "$tmp/$o"; then ok "scripts ran ($o)"; else bad "a script failed ($o):"; cat "$tmp/$o.log"; fi
done

expected="barrett/fig3_joint2.png barrett/fig4_joint3.png barrett/fig5_cartesian.png
barrett/fig6_contact_force.png barrett/fig7_contact_zoom.png
barrett/fig3_joint2.pdf barrett/fig4_joint3.pdf barrett/fig5_cartesian.pdf
barrett/fig6_contact_force.pdf barrett/fig7_contact_zoom.pdf
planar/fig3_joint2.png planar/fig4_joint3.png planar/fig5_cartesian.png
contact/fig6_contact_force.png contact/fig7_contact_zoom.png
failed/fig3_joint2.png failed/fig4_joint3.png failed/fig5_cartesian.png
sweep/sweep_peak_force.png sweep/sweep_heatmap_peak_fn_N.png
sweep/sweep_peak_force.pdf sweep/sweep_heatmap_peak_fn_N.pdf
sweep_metric/sweep_peak_force.png sweep_metric/sweep_heatmap_steady_fn_N.png
grasp/grasp_sweep_epsilon.png grasp/grasp_sweep_epsilon.pdf grasp/sweep_heatmap_epsilon.png
grasp_volume/grasp_sweep_epsilon.png grasp_volume/sweep_heatmap_volume.png
grasp_mu/grasp_sweep_epsilon.png
force/force_control_comparison.png
vision/camera_view.png vision_arm/arm_camera_view.png vision_arm/servo_error.png"
png_sig=$(printf '\211PNG\r\n\032\n' | od -An -tx1 | tr -d ' \n')
for f in $expected; do
  p="$tmp/out1/$f"
  if [ ! -s "$p" ]; then bad "missing or empty: $f"; continue; fi
  case "$f" in
    *.png) sig=$(head -c 8 "$p" | od -An -tx1 | tr -d ' \n'); want=$png_sig ;;
    *.pdf) sig=$(head -c 5 "$p"); want="%PDF-" ;;
  esac
  [ "$sig" = "$want" ] && ok "valid $f ($(stat -c %s "$p") bytes)" || bad "bad signature: $f"
  cmp -s "$p" "$tmp/out2/$f" && ok "byte-identical on rerun: $f" || bad "differs between runs: $f"
done
n1=$(cd "$tmp/out1" && find . -type f | sort); n2=$(cd "$tmp/out2" && find . -type f | sort)
[ "$n1" = "$n2" ] && ok "same file set on rerun" || bad "file sets differ between runs"
grep -q "failed run: 1234abcd00000005" "$tmp/out1.log" && ok "failed sweep run listed" \
  || bad "failed sweep run not listed on stdout"
grep -q "failed run: 9a5e00000000000a .*convergence failures" "$tmp/out1.log" \
  && ok "failed grasp sweep run listed with its reason" || bad "failed grasp sweep run not listed on stdout"
[ ! -e "$tmp/out1/grasp/sweep_peak_force.png" ] && [ ! -e "$tmp/out1/grasp_mu/sweep_peak_force.png" ] \
  && ok "no peak-force figure for a grasp sweep (no peak_fn_N)" || bad "peak-force figure made without peak_fn_N"
[ ! -e "$tmp/out1/sweep/grasp_sweep_epsilon.png" ] && ok "no grasp figure for a trajectory sweep" \
  || bad "grasp figure made for a trajectory sweep"
cmp -s "$tmp/out1/grasp/grasp_sweep_epsilon.png" "$tmp/out1/grasp_volume/grasp_sweep_epsilon.png" \
  && ok "grasp figure independent of --metric" || bad "grasp figure depends on --metric"

# ---- bad input -------------------------------------------------------------------
expect_error() {  # description, expected text in stderr, command...
  local what=$1 text=$2; shift 2
  local err rc
  err=$("$@" 2>&1 >/dev/null); rc=$?
  if [ $rc -ne 0 ] && grep -qF -- "$text" <<<"$err"; then ok "$what: exit $rc, '$err'"
  else bad "$what: exit $rc, stderr '$err' (expected non-zero and '$text')"; fi
}
missing="$tmp/no_such_run"
expect_error "missing run dir" "$missing" paper --joint "$missing" --out "$tmp/x"
expect_error "missing sweep dir" "$tmp/no_such_sweep" sweepfig "$tmp/no_such_sweep"
expect_error "force figure: missing force run" "$missing" "$py" "$root/plots/force_figures.py" \
  --position "$tmp/contact" --force "$missing" --out "$tmp/x"
mkdir -p "$tmp/empty_run"
expect_error "run dir without trajectory" "trajectory.csv" paper --contact "$tmp/empty_run" --out "$tmp/x"
expect_error "unknown metric" "no_such_metric" sweepfig "$tmp/sweep" --metric no_such_metric --out "$tmp/x"
expect_error "trajectory metric on a grasp sweep" "no metric column 'peak_fn_N'" \
  sweepfig "$tmp/grasp_sweep" --metric peak_fn_N --out "$tmp/x"
expect_error "metric list in the message" "epsilon, volume" sweepfig "$tmp/grasp_sweep" --metric peak_fn_N --out "$tmp/x"
expect_error "missing grasp summary names the path" "$tmp/empty_run" sweepfig "$tmp/empty_run" --out "$tmp/x"
expect_error "unknown --x" "controller.nope" sweepfig "$tmp/sweep" --x controller.nope --out "$tmp/x"
expect_error "contact figure on a run without contacts" "_fn_N" paper --joint "$tmp/barrett" --contact "$tmp/barrett" --out "$tmp/x"
expect_error "vision figure: neither a pipeline nor an arm run" "$tmp/empty_run" "$py" "$root/plots/vision_figures.py" \
  "$tmp/empty_run" --out "$tmp/x"
[ ! -e "$tmp/x" ] && ok "no output written on bad input" || bad "output written despite bad input"

if [ -n "${PLOTS_TEST_KEEP:-}" ]; then  # keep the figures for a look
  mkdir -p "$PLOTS_TEST_KEEP" && cp -r "$tmp/out1/." "$PLOTS_TEST_KEEP/" && echo "figures kept in $PLOTS_TEST_KEEP"
fi
[ $fail -eq 0 ] && echo "plots test: all passed" || echo "plots test: FAILED"
exit $fail
