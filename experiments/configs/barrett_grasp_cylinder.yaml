# kind grasp: the GraspIt! mug example ([GraspIt] §4.2):
# a BarrettHand with rubber links wraps a glass cylinder lying across the palm.
# The three finger motors close at the same velocity, the spread motor is 0.
# Geometry (this URDF: proximal joints 50 mm either side of the palm centre,
# 5° proximal and 40° distal offsets, [GraspItModels] BH8-262): a cylinder centred
# between the opposing fingers is always touched by the fingertips first (the
# distal link leads for every radius that clears the knuckles), so nothing
# breaks away and the grasp is a fingertip grasp. The mug here sits 30 mm
# toward F1/F2 (as the paper's hand was translated onto the mug): their proximal
# links touch it first (closed form: q2 = 44.04°), their clutches break away
# and the distal links close around it; F3 reaches over and touches with its
# distal link (no breakaway). The result is a force-closure wrap grasp with
# proximal and distal contacts (tests/grasp_kind_test.cpp).
# The palm: in [GraspIt]'s example the mug rests against it. Here the spread
# knuckles' boxes stand 10 mm proud of the palm and lie under the mug's whole
# length, so the mug clears them only 12 mm above the palm: listing `palm` in
# contact_points.links (its +z face is the palm surface) would carry nothing in
# this example. Palm contact carries load wherever an object reaches it
# (test GraspKind.PalmContactsCarryAFreeObjectsWeight: sum Fn = m g).
# Run: handsim run experiments/configs/barrett_grasp_cylinder.yaml --plot
# Degrees and millimetres here, SI inside.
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
    material: glass               # rubber-glass: mu = 1.0 (grasp.friction: table)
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
  materials:                      # friction from contact/materials.yaml (GraspIt! table)
    links_default: rubber         # [GraspIt]: every link rubber (tactile pads)
  friction: table                 # table: mu per link-object material pair | object: objects.0.mu everywhere
  auto_grasp:
    velocity_deg_per_s: {f1_spread: 0, f1_j2: 90, f2_j2: 90, f3_j2: 90}
    kp_Nm_per_rad: 3              # velocity servo on a ramping reference, per motor
    kd_Nms_per_rad: 0.05
    torque_limit_Nm: 1.0
    grip_torque_Nm: 0.3           # holding torque of a motor stopped by a contact
    breakaway: [f1_j3, f2_j3, f3_j3]
    breakaway_torque_Nm: 0.4      # clutch slips above this motor torque
  # grip_force:                   # optional: regulate each finger's normal force after contact (control/grip_force.h)
  #   motors: [f1_j2, f2_j2, f3_j2] # one closing motor per finger (its links' contacts are the finger's)
  #   setpoint_N: 3                 # Σ Fn per finger
  #   integral_gain_Nm_per_Ns: 2    # k_i: dτ/dt = k_i (F_set - F) once the finger has touched
  #   torque_limit_Nm: 1            # |τ| of the added torque (anti-windup)
  #                                 # (with breakaway clutches the torque reaches only the leader's links)
  cone_edges: 8
  sample_volume: false            # grasp.csv volume: nan (quality.json has it); true: the full hull every sample
  quality_tolerance: 0             # > 0: reuse the last sample's quality while no edge wrench moves more (|Δε| <= it)
