# Force tracking with an unknown wall stiffness: barrett_paper_force.yaml (guarded approach at
# 0.060 m/s, then the force error integrated on the x force axis, target 5 N) with Ke over
# 1e3 ... 1e7 N/m (log, 9 values). The controller's gains are the same for every Ke: it knows
# neither Ke nor xe. summary.csv: peak_fn_N (the located impact peak), fn_overshoot_pct,
# fn_final_N, fn_final_error_pct, fn_settling_1pct_s (time from the start, the approach
# included: contact is at about 0.66 s).
hand:
  urdf: ../../model/hands/planar_finger.urdf
initial:
  q_deg: {j1: 45, j2: 60}        # fingertip at x = 22.4 mm, z = 83.7 mm
controller:
  kind: impedance
  stiffness_N_per_m: [0, 300]    # K_d per task axis [x, z]: x is a force axis
  damping_N_s_per_m: [1666, 8]   # B_d
  force_gain: [19, 0]            # kf
  tip_force_W_N: [5, 0, 0]       # Fd: 5 N into the wall (+x)
  reference: exponential
  time_constant_s: 0.05
  target_mm: {link: tip, xyz: [62, 0, 69.7]}
objects:
  - name: wall
    shape: half_space
    position_mm: [62, 0, 0]      # xe = 62 mm
    normal: [-1, 0, 0]
    stiffness_N_per_m: 1.0e7     # Ke (swept)
    damping_N_s_per_m: 50        # Be
contacts:
  - name: tip
    link: tip
contact_model:
  law: linear
  friction: false
integrator:
  name: cvode
  accuracy: 1.0e-6
duration_s: 1.5
sample_interval_s: 1.0e-3
sweep:
  mode: product
  parameters:
    - path: objects.0.stiffness_N_per_m
      log_range: {from: 1.0e3, to: 1.0e7, num: 9}
