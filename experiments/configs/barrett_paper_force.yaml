# Force control of the Barrett paper's contact run ([Barrett2013] Figs. 6-7, barrett_paper_contact.yaml):
# the same planar finger, start and wall (xe = 62 mm, Ke = 1e7 N/m, Be = 50 N s/m), now under
# Cartesian impedance control with force tracking ([Seraji1997]) instead of joint computed torque.
# The target is a 5 N push on the wall (tip_force_W_N, World) at the height of the paper's
# impact point (z = 69.7 mm).
# Task axes of the planar finger: [x, z] (World). x is a force axis (stiffness 0): the controller
# knows neither Ke nor xe; in free space the tip moves toward the wall at the guard speed
#   v_g = (1 + kf) Fd / B_x = 20 * 5 / 1666 = 0.060 m/s
# (the position-controlled run hits at 0.52 m/s), and in contact the force error is integrated
# (B_x xdot = (1 + kf)(Fd - F) at low frequency), so F -> Fd for any Ke. z is a position axis
# (K_z = 300 N/m, B_z = 8 N s/m) holding the tip's height. The tip force is read from the contact
# model (an ideal sensor) for the force gain kf = 19; no inertia shaping.
# Results (meta.json): first sample in contact at 0.6596 s (t_first_contact_s); within 1 % of
# 5 N from the next sample on (fn_settling_1pct_s 0.6596 s: the last sample outside the band);
# located peak 5.38 N, between samples (peak_fn_N; position control: 177.9 N); final force
# 5.000 N (fn_final_error_pct 3e-9 %). The Ke sweep is force_stiffness_sweep.yaml.
hand:
  urdf: ../../model/hands/planar_finger.urdf
initial:
  q_deg: {j1: 45, j2: 60}        # fingertip at x = 22.4 mm, z = 83.7 mm
controller:
  kind: impedance
  stiffness_N_per_m: [0, 300]    # K_d per task axis [x, z]: x is a force axis
  damping_N_s_per_m: [1666, 8]   # B_d
  force_gain: [19, 0]            # kf: the force-error gain (needs the tip force)
  tip_force_W_N: [5, 0, 0]       # Fd: 5 N into the wall (+x)
  reference: exponential
  time_constant_s: 0.05          # the paper run's reference time constant
  target_mm: {link: tip, xyz: [62, 0, 69.7]}   # x unused on the force axis; z = the paper's impact height
objects:
  - name: wall
    shape: half_space
    position_mm: [62, 0, 0]      # xe = 62 mm
    normal: [-1, 0, 0]
    stiffness_N_per_m: 1.0e7     # Ke
    damping_N_s_per_m: 50        # Be
contacts:
  - name: tip
    link: tip
contact_model:
  law: linear                    # the paper's law, as in barrett_paper_contact.yaml
  friction: false
integrator:
  name: cvode
  accuracy: 1.0e-6
duration_s: 1.5
sample_interval_s: 1.0e-4
