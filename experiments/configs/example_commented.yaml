# handsim experiment config: every shared key, with its default. Degrees and millimetres
# here; SI inside. Unknown keys are errors (with the nearest valid key suggested); a
# section the kind does not use is an error naming the kind; relative paths are resolved
# against this file's folder. A run writes DIR/config.yaml: this file with every default
# filled in and absolute paths (`handsim run DIR/config.yaml` reproduces the run).
# The kinds' own sections: barrett_grasp_cylinder.yaml (grasp:), teleop_example.yaml
# (teleop:), jamia_envelope_grasp.yaml (tendon:).
kind: trajectory               # trajectory | grasp | teleop | tendon
                               # trajectory uses hand, initial, controller, objects, contacts
                               # grasp: hand, initial (pregrasp), objects (one), contact_points, grasp
                               # teleop: hand, controller (joint_ct), objects (<= 1), contact_points, teleop
                               # tendon: hand, tendon; all: contact_model, integrator, duration_s,
                               # sample_interval_s, output
hand:
  urdf: ../../model/hands/planar_finger.urdf   # required
  coupled: true                # enforce <mimic> couplings (false: every joint its own DOF)
  inertia: repair              # unphysical URDF inertias: repair (nearest physical tensor, warned) | strict (refuse)
  base_xyz_mm: [0, 0, 0]       # root link (palm) position in World
  base_rpy_deg: [0, 0, 0]      # and orientation (URDF roll-pitch-yaw)
  gravity_m_per_s2: [0, 0, -9.80665]
  joint_limits: true           # one-sided stops at the URDF limits
  limit_stiffness_Nm_per_rad: 1000
initial:                       # actuated joints by name; others start at 0
  q_deg: {j1: 45, j2: 60}
  qdot_deg_per_s: {}
controller:
  kind: joint_ct               # joint_ct | ik_cartesian | task_space | jacobian_transpose | impedance | none
  omega_n_rad_per_s: 20        # Kp = wn², Kd = 2 zeta wn on every DOF ...
  zeta: 1.0
  # kp: 400                    # ... or kp / kd (1/s², 1/s): one number, or {joint: value}
  # kd: 40
  # task_kp_per_s2: [400, 900] # task_space: per task axis (one number: all axes), with task_kd_per_s,
  # task_kd_per_s: [40, 60]    #   or omega_n_rad_per_s + zeta on every axis
  # null_space_damping_Nms: 0  # task_space: damping of the motions the task leaves free
  # stiffness_N_per_m: [300, 300]   # jacobian_transpose: K_x per task axis (N/m) ...
  # damping_N_s_per_m: 5       # ... and B_x (N s/m); joint_damping_Nms: c (N m s/rad)
  #                            # impedance: stiffness_N_per_m / damping_N_s_per_m per task axis
  #                            #   (stiffness 0: a force axis), null_space_damping_Nms, and
  # inertia_kg: [0.05, 0.05]   #   M_d per task axis (inertia shaping; absent: the finger's own)
  # force_gain: [19, 0]        #   kf per task axis: gain on the force error (tip force from the contact model)
  # tip_force_W_N: [5, 0, 0]   #   desired force of the tip on the objects (World, N); barrett_paper_force.yaml
  # force_sensor:              #   impedance: how the controller senses the tip force
  #   source: contact          #     contact (the contact model's force) | joint_torque (F = J⁻ᵀ τ_ext)
  #   noise_N: 0               #     Gaussian noise std per World component (N), a new draw every period_s
  #   period_s: 0.001
  #   lag_s: 0                 #     first-order lag time constant (s); 0: none
  #   seed: 1
  # force_tracking: none       #   none (the target on every axis; a force axis integrates the force error)
  #                            #   | integral (the same, checked: a stiffness-0 axis along tip_force_W_N)
  #                            #   | known_stiffness (x_r = x_e + F_d / Ke on the force axis)
  #                            #   | adaptive (x_r = x_e + F_d / K̂e, K̂e estimated; barrett_paper_force_adaptive.yaml)
  # environment_position_mm: 62           #   known_stiffness, adaptive: x_e on the force axis (World)
  # environment_stiffness_N_per_m: 1.0e4  #   known_stiffness: Ke; adaptive: the initial estimate
  # adaptation_rate_per_s: 20  #   adaptive: γ (K̂e within 1 % of its initial error after ln(100)/γ in contact)
  # adaptation_deadband_mm: 0.001  #   adaptive: δ0 of the normalised gradient law
  reference: exponential       # exponential ([Barrett2013] eq. 17) | step | quintic
  time_constant_s: 0.1         # exponential T
  move_time_s: 1.0             # quintic duration
  targets_deg: {j1: 15, j2: 30}   # joint targets (joint_ct); unnamed joints hold their initial value
  # target_mm: {link: tip, xyz: [70, 0, 50]}   # Cartesian target in World (Cartesian kinds)
  effort_limit: none           # none | urdf (the joints' <limit effort>) | values
  # effort_limit_Nm: 0.5       # with effort_limit: values (one number or {joint: value})
  mismatch:                    # the controller's model differs from the plant
    mass_scale: 1.0
    length_scale: 1.0
objects:                       # rigid objects (optional)
  - name: wall
    shape: half_space          # half_space | box | sphere | cylinder | mesh | union
    fixed: true                # false: a free body (not for half_space), needs mass_kg
    position_mm: [80, 0, 0]
    normal: [-1, 0, 0]         # half_space: outward normal (towards the hand)
    rpy_deg: [0, 0, 0]         # box/sphere/cylinder orientation
    size_mm: [0, 0, 0]         # box edge lengths
    radius_mm: 0               # sphere/cylinder
    length_mm: 0               # cylinder (along its z)
    # mesh_file: ../data/meshes/box_70x50x120_corner.obj   # shape mesh: OBJ/STL, convex hull of its vertices
    # mesh_scale_to_m: 0.001   # shape mesh: file units to metres (0.001: file in mm)
    # parts:                   # shape union: convex parts of one rigid body, each posed in the object frame
    #   - {shape: box, position_mm: [0, 0, 0], rpy_deg: [0, 0, 0], size_mm: [130, 30, 28]}
    #   - {shape: cylinder, position_mm: [90, 0, -22], radius_mm: 20, length_mm: 30}
    #   # part keys: shape (box | sphere | cylinder | mesh), position_mm, rpy_deg, size_mm,
    #   # radius_mm, length_mm, mesh_file, mesh_scale_to_m. A shape-mesh OBJ with several
    #   # o/g groups is a union too: one convex part per group.
    mass_kg: 0
    stiffness_N_per_m: 1.0e5   # Ke ([Barrett2013] eq. 11)
    damping_N_s_per_m: 0       # Be
    mu: 0                      # Coulomb friction
    material: metal
contacts:                      # contact points on the hand (trajectory; required with objects)
  - name: tip                  # default: the link's name
    link: tip
    point_mm: [0, 0, 0]        # in the link frame
    radius_mm: 0               # 0: a point; > 0: a sphere
# contact_points:              # grasp, teleop: spheres sampled on the links' URDF collision shapes
#   links: []                  # empty: every link with collision geometry
#   spacing_mm: 15
#   sphere_radius_mm: 1
#   faces: ["+z"]              # faces (of the shape frame) that carry spheres: +x .. -z, or all; mesh facets by their normal
contact_model:
  law: linear                  # default linear_clamped (never pulls) for every kind;
                               # linear = eq. 11 as printed (pulls while separating) | hunt_crossley
  hc_exponent: 1.5
  hc_c_s_per_m: 0
  friction: true
  transition_velocity_m_per_s: 0.001   # regularised Coulomb
integrator:
  name: cvode                  # cvode (SUNDIALS BDF) | cpodes (Simbody BDF) | rk-merson
  accuracy: 1.0e-6
  max_steps: 20000000          # internal steps before the run fails
  min_step_s: 1.0e-14          # a step below this is a step-size collapse: the run fails
  abs_tolerance_scale: 1.0e-3  # cvode: absolute tolerance = accuracy x this, on every state
  check_accuracy: false        # true: run again at accuracy/10; meta.json accuracy_check, a warning
                               # when a joint differs by more than 10 x accuracy (rad or m)
duration_s: 1.0
sample_interval_s: 0.001
output:
  plots: true                  # `handsim run --plot` makes the figures
# sweep:                       # `handsim sweep` only
#   mode: product              # product | zip
#   parameters:
#     - path: objects.0.stiffness_N_per_m    # dotted path into this file
#       log_range: {from: 1.0e3, to: 1.0e7, num: 5}
#     - path: controller.omega_n_rad_per_s
#       values: [10, 20, 40]                 # or range: {from, to, num}
