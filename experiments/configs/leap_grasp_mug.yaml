# kind grasp: the LEAP hand (model/hands/leap_hand/, a vendor URDF from
# dexsuite/dex-urdf, MIT) wraps a mug given as a dataset ships one: a convex
# decomposition in one OBJ file (experiments/data/mug_decomposed.obj, written
# by scripts/make_decomposed_mug.py: 30 convex parts, 1600 vertices, metres),
# read as a union of one convex hull per `o` group. The mug stays fixed
# (GraspIt!).
# Hand frame (the URDF root `base` = World): the fingers point along +z, spread
# along y (index +y, middle 0, ring -y), and close toward +x (the palm normal);
# the thumb starts turned into opposition (joint 12 at 90 deg: pointing +x
# under the fingers) and flexes toward +z. The mug lies across the palm: its
# axis along +y (bottom at y = -60 mm), the axis 72 mm along +x from the root
# and 105 mm up, handle pointing away from the palm (+x); at the start the mug
# is 3.5 mm clear of the proximal links and 4.7 mm of the palm. Motors: MCP
# (1, 5, 9) 60 deg/s, PIP (2, 6, 10) and DIP (3, 7, 11) 90 deg/s, thumb
# flexion 14 at 60 and 15 at 90 deg/s; the abduction joints (0, 4, 8) and the
# thumb's 12 and 13 hold. A link touching the mug stops the motors before
# it. What happens (sampled every 10 ms): the proximal (mcp_joint*) links
# touch the mug's palm side at 0.18 s and stop the MCP motors at 10.8 deg;
# the thumb tip touches the mug's underside at 0.43 s
# (14 at 24.5, 15 at 40.1 deg); the PIP and DIP motors carry the fingertips
# over the top of the mug, which they touch at 0.53 s (PIP 47.5, DIP 48.4 deg).
# Force closure from 0.5 s on; at 1 s 40 contacts on 7 links (the 3
# mcp_joint, the 3 fingertip links, thumb_fingertip), epsilon 0.1627, volume 1.118.
# Contact points: spheres on EVERY face of every link's collision geometry
# (the URDF's boxes, and the convex hull of each fingertip's white_tip mesh,
# 6264 vertices), 6 mm apart: 8530 spheres against the 30 hulls.
# Cost, brute force (handsim 2e02099, before the broad phase; one core):
# 175 s wall, 174.6 s CPU for the 1 s (3997 CVODE steps, 9686 right-hand
# sides, 116 Jacobians, 46 root events). perf over the first 0.2 s (29 s):
# 60 % of the time in meshPlaneDistance and 23 % in surfaceQuery (the
# sphere-against-hull distances), reached from the contact forces (71 %:
# the Jacobian's finite differences 38 %, Newton residuals 29 %) and the
# contact-onset root functions (25 %).
# With the broad phase (contact/broad_phase.h, the default): 19.7 s wall, every
# output file byte for byte the brute force's (contact_model.broad_phase: false);
# bench/real_assets.sh measures both and the MuJoCo twin.
# Hand-hand contact (contact_model.hand_hand, 116,580 sphere-link pairs) adds
# ~7 s; the fingers do not meet here, and the grasp is the same to every digit.
# Run: handsim run experiments/configs/leap_grasp_mug.yaml --plot
# Degrees and millimetres here, SI inside.
kind: grasp
hand:
  urdf: ../../model/hands/leap_hand/leap_hand_right.urdf
  base_xyz_mm: [0, 0, 0]          # hand root `base` = World
  base_rpy_deg: [0, 0, 0]
  gravity_m_per_s2: [0, 0, -9.80665]
initial:                          # the pregrasp: fingers straight, thumb turned into opposition
  q_deg: {"12": 90}
objects:
  - name: mug
    shape: mesh                   # 30 o groups: a union of 30 convex hulls
    mesh_file: ../data/mug_decomposed.obj
    mesh_scale_to_m: 1            # the file is in metres
    position_mm: [72, -60, 105]   # the mug's bottom centre; its axis along +y
    rpy_deg: [-90, 0, 0]          # z_O (axis) -> +y, x_O (handle) -> +x (away from the palm)
    material: glass               # a glazed mug: plastic-glass mu 0.2, rubber-glass 1.0
    stiffness_N_per_m: 20000      # per contact sphere (as barrett_grasp_cylinder.yaml)
    damping_N_s_per_m: 20
    fixed: true                   # GraspIt!: the object stays fixed
contact_model:
  hand_hand: {}                   # links two or more joints apart push each other apart
                                  # (contact/hand_hand_contact.h; defaults: 1e5 N/m, mu 0.5)
contact_points:                   # spheres on every face of every link's collision shapes
  links: []                       # empty: every link with collision geometry (17 links)
  spacing_mm: 6
  sphere_radius_mm: 1
  faces: [all]
integrator:
  name: cvode                     # grasp needs root finding (contact onset)
  accuracy: 1.0e-5
duration_s: 1.0
sample_interval_s: 0.01
grasp:
  materials:
    links_default: plastic        # 3D-printed links and the Dynamixel cases
    links: {fingertip: rubber, fingertip_2: rubber, fingertip_3: rubber, thumb_fingertip: rubber}
  friction: table
  auto_grasp:
    velocity_deg_per_s: {"1": 60, "5": 60, "9": 60,       # MCP flexion
                         "2": 90, "6": 90, "10": 90,      # PIP
                         "3": 90, "7": 90, "11": 90,      # DIP
                         "0": 0, "4": 0, "8": 0,          # abduction: hold
                         "12": 0, "13": 0, "14": 60, "15": 90}   # thumb: hold the opposition, flex
    kp_Nm_per_rad: 3              # velocity servo on a ramping reference, per motor
    kd_Nms_per_rad: 0.05
    torque_limit_Nm: 0.95         # the URDF's effort limit (0.95 N m)
    grip_torque_Nm: 0.3           # holding torque of a motor stopped by a contact
  cone_edges: 8
