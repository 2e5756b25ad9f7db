# kind arm ([VisionGrasp] steps 3-4 and its monitor): the Puma 560 of [Puma1986]
# carrying the BarrettHand picks the mug off the table and the camera servos it
# through two goal poses. The grasp (arm.grasp, the hand frame H in the mug's
# frame O) is the side grasp of barrett_grasp_cylinder.yaml: the mug's axis along
# x_H, its centre 30 mm along y_H and 57 mm in front of the palm.
# Phases: move (IK pre-grasp, joint computed torque), approach along z_H, close
# (auto-grasp, then grip-force regulation), lift, servo (IBVS at 30 frames/s); the table is a 6-DoF
# spring-damper released after the close. monitor.json and the metrics report
# slip, drop, lost track, epsilon and the goal errors.
# Run: handsim run experiments/configs/arm_grasp_mug.yaml
kind: arm
hand:
  urdf: ../../model/hands/puma560_barrett.urdf
  base_xyz_mm: [0, 0, 0]          # the arm's base frame (DH frame 0, at the shoulder) = World
  base_rpy_deg: [0, 0, 0]
  gravity_m_per_s2: [0, 0, -9.80665]
initial:                          # the arm's home posture and the hand's pre-grasp (open, no spread)
  q_deg: {puma_j1: 20, puma_j2: -40, puma_j3: 10, puma_j4: -50, puma_j5: -40, puma_j6: -130,
          f1_spread: 0, f1_j2: 0, f2_j2: 0, f3_j2: 0}
objects:
  - name: mug
    shape: cylinder               # axis z_O, upright on the table
    position_mm: [650, 100, -250] # 250 mm below the shoulder
    rpy_deg: [0, 0, 0]
    radius_mm: 45
    length_mm: 120
    mass_kg: 0.3
    material: glass
    mu: 1.0                       # rubber-glass ([GraspIt] table)
    stiffness_N_per_m: 20000
    damping_N_s_per_m: 20
    fixed: false
contact_points:                   # the inner (+z) faces of the finger links and the palm
  links: [f1_link2, f1_link3, f2_link2, f2_link3, f3_link2, f3_link3]
  spacing_mm: 12
  sphere_radius_mm: 1
  faces: ["+z"]
contact_model:                    # regularised Coulomb friction: below v_tr it is viscous, so a held
  transition_velocity_m_per_s: 1.0e-4   # object creeps at about v_tr F_t / (mu Fn); 1 mm/s would creep 0.6 mm/s
integrator:
  name: cvode
  accuracy: 1.0e-5
duration_s: 11.5
sample_interval_s: 0.01
arm:
  grasp:                          # X_OH: z_H = x_O (toward the axis), x_H = z_O (along it)
    position_mm: [-57, 30, 0]
    rpy_deg: [180, -90, 0]
  approach_mm: 60                 # the pre-grasp is backed off along -z_H
  lift_mm: 100
  move_s: 1.5
  approach_s: 0.5
  close_s: 1.0
  lift_s: 1.0
  wn_rad_per_s: 20                # joint computed torque, critically damped
  zeta: 1
  auto_grasp:
    velocity_deg_per_s: {f1_spread: 0, f1_j2: 90, f2_j2: 90, f3_j2: 90}
    kp_Nm_per_rad: 3
    kd_Nms_per_rad: 0.05
    torque_limit_Nm: 1.5
    grip_torque_Nm: 1.0            # holding torque after contact: the mug's weight must be carried
  grip_force:                     # after contact, each finger's normal force to its setpoint (integral loop)
    motors: [f1_j2, f2_j2, f3_j2]
    setpoint_N: 3
    setpoints_N: {f3_j2: 6}       # F3 opposes F1 and F2 together
    integral_gain_Nm_per_Ns: 0.5
    torque_limit_Nm: 1.0
  table:
    stiffness_N_per_m: 20000
    damping_N_s_per_m: 100
    release_s: 0.2
  camera:                         # a CCD with a 25 mm lens, 10 um pixels, about 2 m away
    fx_px: 2500
    fy_px: 2500
    cx_px: 320
    cy_px: 240
    width_px: 640
    height_px: 480
    position_mm: [2400, 700, 300]
    target_mm: [620, 170, -150]
    up: [0, 0, 1]
  servo:
    goals_from: lift              # the goals displace the mug's (planned) pose after the lift: in World axes
    goals:                        # 150 mm to the left; then 70 mm back, 50 mm up and turned 15 deg about z_W
      - {position_mm: [0, 150, 0], rpy_deg: [0, 0, 0]}
      - {position_mm: [-70, 150, 50], rpy_deg: [0, 0, 15]}
    gain_per_s: 1.5               # lambda
    frame_rate_hz: 30
    pixel_noise_px: 0.2
    seed: 1
    goal_tolerance_px: 1.0
  monitor:
    slip_mm: 5
    slip_deg: 5
    drop_mm: 30
