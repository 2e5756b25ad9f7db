# kind grasp, swept: epsilon and force closure of the mug grasp
# (barrett_grasp_cylinder.yaml) over the mug's offset toward F1/F2
# (objects.0.position_mm.1) and the friction coefficient (objects.0.mu, used by
# every contact: grasp.friction: object). 5 x 3 = 15 runs, about 25 s on 2 cores:
#   handsim sweep experiments/configs/grasp_sweep.yaml --out out/grasp_sweep --plot
# summary.csv has one row per run with force_closure, epsilon, volume,
# num_contacts, links_in_contact, breakaways, first_breakaway_s.
kind: grasp
hand:
  urdf: ../../model/hands/barrett_bh8.urdf
  base_xyz_mm: [0, 0, 0]          # palm frame = World; z = palm normal
  base_rpy_deg: [0, 0, 0]
  gravity_m_per_s2: [0, 0, -9.80665]
initial:                          # the pregrasp posture
  q_deg: {f1_spread: 0, f1_j2: 0, f2_j2: 0, f3_j2: 0}
objects:
  - name: mug
    shape: cylinder               # axis z_O; rpy turns it along the palm's x axis
    position_mm: [0, 30, 57]      # 12 mm above the palm: clear of the knuckles (they reach z = 10 mm)
    rpy_deg: [0, 90, 0]
    radius_mm: 45
    length_mm: 120
    material: glass
    mu: 1.0                       # swept
    stiffness_N_per_m: 20000
    damping_N_s_per_m: 20
    fixed: true                   # GraspIt!: the object stays fixed
contact_points:                   # small spheres on the inner (+z) face of each link box
  links: [f1_link2, f1_link3, f2_link2, f2_link3, f3_link2, f3_link3]
  spacing_mm: 12
  sphere_radius_mm: 1
  faces: ["+z"]
integrator:
  name: cvode                     # grasp needs root finding (contact onset, breakaway)
  accuracy: 1.0e-5
duration_s: 1.5
sample_interval_s: 0.01
grasp:
  friction: object                # every contact takes objects.0.mu (swept below), not the material table
  auto_grasp:
    velocity_deg_per_s: {f1_spread: 0, f1_j2: 90, f2_j2: 90, f3_j2: 90}
    kp_Nm_per_rad: 3              # velocity servo on a ramping reference, per motor
    kd_Nms_per_rad: 0.05
    torque_limit_Nm: 1.0
    grip_torque_Nm: 0.3           # holding torque of a motor stopped by a contact
    breakaway: [f1_j3, f2_j3, f3_j3]
    breakaway_torque_Nm: 0.4      # clutch slips above this motor torque
  cone_edges: 8
sweep:
  mode: product
  parameters:
    - path: objects.0.position_mm.1   # mug offset toward F1/F2 (mm); 0 = centred between the fingers
      values: [0, 10, 20, 30, 40]
    - path: objects.0.mu
      values: [0.3, 0.6, 1.0]
