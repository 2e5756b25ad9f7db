# Force tracking with an adaptive stiffness estimate ([Seraji1997]) on the planar finger of
# barrett_paper_force.yaml, against a soft wall (xe = 62 mm, Ke = 1e4 N/m, Be = 50 N s/m) whose
# stiffness the controller does not know: it starts from the estimate Ke / 4 = 2500 N/m.
# The force axis x is a position axis (K_x = 2000 N/m) with the reference
#   x_r = x_e + F_d / K̂e,   dK̂e/dt = γ δ (F - K̂e δ) / (δ² + δ0²)  (δ = x - x_e > 0)
# so on a settled contact (F = Ke δ) K̂e - Ke decays as e^(-γ t), γ = 20 1/s: to 1 % of the
# initial error in ln(100) / γ = 0.23 s. At the onset the damper's Be δ̇ makes F / δ exceed Ke
# (the estimate overshoots), then the law converges as on a spring. z (K_z = 300 N/m) holds the
# height. Results (meta.json, trajectory.csv finger_Ke_estimate_N_per_m): first contact at
# 0.012 s, K̂e 6630 N/m one sample later, within 1 % of Ke from 0.126 s on, 1e4 N/m at the end
# (stiffness_estimate_final_N_per_m); the force within 1 % of 5 N from 0.035 s (peak 5.031 N),
# 5.000 N at the end. tests/force_control_test.cpp runs this file and the same with
# force_tracking: known_stiffness and the true Ke.
hand:
  urdf: ../../model/hands/planar_finger.urdf
initial:
  q_deg: {j1: 27, j2: 45}        # tip 2 mm from the wall
controller:
  kind: impedance
  stiffness_N_per_m: [2000, 300] # K_d per task axis [x, z]: both position axes
  damping_N_s_per_m: [60, 8]     # B_d
  tip_force_W_N: [5, 0, 0]       # Fd: 5 N into the wall (+x)
  force_tracking: adaptive
  environment_position_mm: 62    # x_e on the force axis x (known)
  environment_stiffness_N_per_m: 2500   # the initial estimate K̂e(0) (the wall has 1e4)
  adaptation_rate_per_s: 20      # γ
  reference: exponential
  time_constant_s: 0.05
  target_mm: {link: tip, xyz: [62, 0, 69.7]}   # x replaced by x_r on the force axis
objects:
  - name: wall
    shape: half_space
    position_mm: [62, 0, 0]      # xe = 62 mm
    normal: [-1, 0, 0]
    stiffness_N_per_m: 1.0e4     # Ke (unknown to the controller)
    damping_N_s_per_m: 50        # Be
contacts:
  - name: tip
    link: tip
contact_model:
  law: linear_clamped
  friction: false
integrator:
  name: cvode
  accuracy: 1.0e-6
duration_s: 1.5
sample_interval_s: 1.0e-3
