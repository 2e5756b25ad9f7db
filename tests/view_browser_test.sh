#!/usr/bin/env bash
# handsim view in a real browser: a short run of the paper's finger against a wall
# (`handsim run --view`), then view.html opened by headless Chromium (Debian
# chromium, SwiftShader WebGL). Checks: the page reports status ok (no error, no
# console.error); at the peak-force sample it shows 2 links, 1 object and 1 contact
# arrow whose length (measured in the scene graph) equals the trajectory.csv force
# times the scale; before contact no arrow; a screenshot has hand-coloured pixels
# where the CSV's fingertip position projects with the page's camera. The mug grasp
# (kind grasp) at its end: one arrow per contacts.csv row, lengths fn x scale, tails at
# the rows' object-frame points moved to World. Missing and malformed run folders fail
# naming the file.
# Usage: view_browser_test.sh REPO_ROOT HANDSIM   (exit 77: no chromium, skipped;
# VIEW_TEST_KEEP=DIR keeps the run, the page and the screenshot)
set -u
root=$(cd "$1" && pwd)
handsim=$2
py=/usr/bin/python3
[ -x "$py" ] || py=python3
chromium=${HANDSIM_CHROMIUM:-chromium}
command -v "$chromium" > /dev/null || { echo "SKIP: no $chromium (scripts/setup.sh installs it)"; exit 77; }
tmp=$(mktemp -d)
trap '[ -n "${VIEW_TEST_KEEP:-}" ] && cp -r "$tmp/." "$VIEW_TEST_KEEP"; rm -rf "$tmp"' EXIT
fail=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fail=1; }
browse() {  # fragment, then chromium's own options
  local frag=$1; shift
  "$chromium" --headless --no-sandbox --use-gl=swiftshader --enable-unsafe-swiftshader --hide-scrollbars \
    --window-size=800,600 --virtual-time-budget=3000 "$@" "file://$tmp/run/view.html#$frag&w=800&h=600" 2> /dev/null
}

# ---- a short run: the finger hits the wall at about 0.06 s --------------------------------
cat > "$tmp/finger.yaml" <<EOF
hand: {urdf: $root/model/hands/planar_finger.urdf}
initial: {q_deg: {j1: 45, j2: 60}}
controller: {kind: joint_ct, omega_n_rad_per_s: 40, zeta: 1.0, reference: exponential, time_constant_s: 0.05,
             targets_deg: {j1: 15, j2: 30}}
objects: [{name: wall, shape: half_space, position_mm: [62, 0, 0], normal: [-1, 0, 0], stiffness_N_per_m: 1.0e5}]
contacts: [{name: tip, link: tip}]
contact_model: {law: linear_clamped, friction: false}
integrator: {name: cvode, accuracy: 1.0e-6}
duration_s: 0.15
sample_interval_s: 1.0e-3
EOF
"$handsim" run "$tmp/finger.yaml" --out "$tmp/run" --view > "$tmp/run.log" 2>&1 && [ -s "$tmp/run/view.html" ] \
  && ok "handsim run --view wrote view.html" || { bad "handsim run --view"; cat "$tmp/run.log"; exit 1; }
"$handsim" view "$tmp/run" --force-scale-mm-per-N 2 > "$tmp/view.log" 2>&1 && ok "handsim view (2 mm/N)" \
  || { bad "handsim view"; cat "$tmp/view.log"; exit 1; }
grep -qE '<script[^>]+src=|<link[^>]+href=' "$tmp/run/view.html" && bad "view.html loads a file" \
  || ok "view.html is self-contained (no script src, no link href)"

# ---- the page at the peak and before contact (DOM), and a screenshot at the peak ----------
read -r t_peak fn_peak < <("$py" - "$tmp/run/trajectory.csv" <<'EOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
r = max(rows, key=lambda r: abs(float(r["tip_fn_N"])))
print(r["time_s"], r["tip_fn_N"])
EOF
)
browse "t=$t_peak" --dump-dom > "$tmp/peak.html"
browse "t=0" --dump-dom > "$tmp/start.html"
browse "t=$t_peak" --screenshot="$tmp/peak.png" > /dev/null
"$py" - "$tmp" "$t_peak" "$fn_peak" <<'EOF' || fail=1
import csv, html, json, re, sys
import matplotlib.image as mpimg
tmp, t_peak, fn_peak = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
res = 0
def check(cond, what):
    global res
    print(("ok   " if cond else "FAIL ") + what)
    res |= 0 if cond else 1
def page(name):
    dom = open(f"{tmp}/{name}").read()
    status = re.search(r'<div id="status"[^>]*>(.*?)</div>', dom, re.S)
    info = re.search(r'<pre id="info">(.*?)</pre>', dom, re.S)
    return (html.unescape(status.group(1)) if status else "no status element"), (json.loads(html.unescape(info.group(1))) if info and info.group(1) else {})
status, peak = page("peak.html")
check(status == "ok", f"page status at the peak: {status!r}")
check(peak.get("links") == 2 and peak.get("objects") == 1 and peak.get("arrows") == 1,
      f"peak t = {peak.get('t')} s: {peak.get('links')} links (2), {peak.get('objects')} objects (1), {peak.get('arrows')} arrows (1)")
check(abs(peak.get("t", -1) - t_peak) < 1e-12, f"the page shows the CSV's peak sample t = {t_peak} s")
L = peak.get("arrow_length_m", [float("nan")])[0]
want = fn_peak * 2e-3
check(abs(L - want) <= 1e-6 * want, f"arrow length {L:.9g} m = fn {fn_peak:.9g} N x 2 mm/N = {want:.9g} m (|diff| {abs(L - want):.3g} m)")
status0, start = page("start.html")
check(status0 == "ok" and start.get("arrows") == 0, f"t = 0: status {status0!r}, {start.get('arrows')} arrows (0)")
# the CSV's fingertip at the peak, projected with the page's camera, onto the screenshot
row = next(r for r in csv.DictReader(open(f"{tmp}/run/trajectory.csv")) if float(r["time_s"]) == t_peak)
p = [float(row[f"finger_tip_{a}_m"]) for a in "xyz"] + [1.0]
m = peak["proj_view"]  # column-major 4x4
clip = [sum(m[c * 4 + r] * p[c] for c in range(4)) for r in range(4)]
x = (clip[0] / clip[3] + 1) / 2 * peak["width"]
y = (1 - clip[1] / clip[3]) / 2 * peak["height"]
img = mpimg.imread(f"{tmp}/peak.png")
check(img.shape[1] == peak["width"] and img.shape[0] == peak["height"], f"screenshot {img.shape[1]}x{img.shape[0]} px")
def hand(px):  # the links' blue (lit): blue well above red
    return px[2] - px[0] > 0.25 and px[2] > px[1]
xi, yi = int(round(x)), int(round(y))
near = [(u, v) for v in range(yi - 3, yi + 4) for u in range(xi - 3, xi + 4)
        if 0 <= u < img.shape[1] and 0 <= v < img.shape[0] and hand(img[v, u])]
check(len(near) > 0, f"fingertip projects to pixel ({x:.1f}, {y:.1f}): {len(near)} of 49 pixels around it are hand-coloured")
corners = [img[2, 2], img[2, -3]]
check(not any(hand(c) for c in corners), "the top corners are background, not hand")
total = sum(1 for v in range(img.shape[0]) for u in range(0, img.shape[1], 4) if hand(img[v, u]))
check(total > 100, f"{total} hand-coloured pixels (every 4th column)")
sys.exit(res)
EOF

# ---- the mug grasp (kind grasp): contacts.csv, in the object frame, at the end -----------------
"$handsim" run "$root/experiments/configs/barrett_grasp_cylinder.yaml" --out "$tmp/mug" > "$tmp/mug.log" 2>&1 \
  && "$handsim" view "$tmp/mug" --force-scale-mm-per-N 1 >> "$tmp/mug.log" 2>&1 || { bad "mug grasp run/view"; cat "$tmp/mug.log"; }
"$chromium" --headless --no-sandbox --use-gl=swiftshader --enable-unsafe-swiftshader --window-size=800,600 \
  --virtual-time-budget=3000 --dump-dom "file://$tmp/mug/view.html#t=1.5&w=800&h=600" > "$tmp/mug.html" 2> /dev/null
"$py" - "$tmp" <<'EOF' || fail=1
import csv, html, json, math, re, sys
tmp = sys.argv[1]
dom = open(f"{tmp}/mug.html").read()
status = html.unescape(re.search(r'<div id="status"[^>]*>(.*?)</div>', dom, re.S).group(1))
info = json.loads(html.unescape(re.search(r'<pre id="info">(.*?)</pre>', dom, re.S).group(1)))
rows = [r for r in csv.DictReader(open(f"{tmp}/mug/contacts.csv")) if float(r["time_s"]) == 1.5]
res = 0
def check(cond, what):
    global res
    print(("ok   " if cond else "FAIL ") + what)
    res |= 0 if cond else 1
check(status == "ok" and info["t"] == 1.5, f"mug page at t = {info['t']} s: status {status!r}")
check(info["links"] == 10 and info["objects"] == 1 and info["arrows"] == len(rows),
      f"mug: {info['links']} links (10), {info['objects']} objects (1), {info['arrows']} arrows ({len(rows)} rows of contacts.csv)")
want = sorted(float(r["fn_N"]) * 1e-3 for r in rows)
err = max(abs(a - b) for a, b in zip(sorted(info["arrow_length_m"]), want))
check(err <= 1e-9, f"mug arrow lengths = fn x 1 mm/N (max |diff| {err:.3g} m)")
# the mug: position (0, 30, 57) mm, rpy (0, 90, 0) deg: p_W = Ry(90) p_O + t, Ry(90) (x, y, z) = (z, y, -x)
p_W = [(float(r["pz_O_m"]), float(r["py_O_m"]) + 0.030, -float(r["px_O_m"]) + 0.057) for r in rows]
off = max(min(math.dist(p, q) for q in info["arrow_tail_m"]) for p in p_W)
check(off < 2e-6, f"mug arrow tails at the contacts.csv points moved from the object frame to World (max {off:.2g} m off)")
sys.exit(res)
EOF

# ---- missing and malformed run folders name the file ----------------------------------------
out=$("$handsim" view "$tmp/nowhere" 2>&1) && bad "a missing folder succeeded" \
  || { echo "$out" | grep -q "$tmp/nowhere" && ok "missing folder: $out" || bad "missing folder: $out"; }
mkdir -p "$tmp/empty"
out=$("$handsim" view "$tmp/empty" 2>&1) && bad "a folder without config.yaml succeeded" \
  || { echo "$out" | grep -q "config.yaml" && ok "no config.yaml: named" || bad "no config.yaml: $out"; }
cp -r "$tmp/run" "$tmp/bad"
sed -i '5s/^[^,]*,/oops,/' "$tmp/bad/trajectory.csv"
out=$("$handsim" view "$tmp/bad" 2>&1) && bad "a malformed trajectory.csv succeeded" \
  || { echo "$out" | grep -q "trajectory.csv:5: column time_s" && ok "malformed row: $out" || bad "malformed row: $out"; }
cp -r "$tmp/mug" "$tmp/nocontacts" && rm "$tmp/nocontacts/contacts.csv"
out=$("$handsim" view "$tmp/nocontacts" 2>&1) && bad "a grasp run without contacts.csv succeeded" \
  || { echo "$out" | grep -q "nocontacts/contacts.csv: cannot read" && ok "no contacts.csv: named" || bad "no contacts.csv: $out"; }
exit $fail
