# kind plan on a non-convex object: GraspIt!'s parallel-jaw gripper and the
# phone handset of gripper_grasp_phone.yaml (a union of three boxes). The
# search state is the gripper frame's pose in the handset's frame and one
# eigengrasp (the jaw opening); virtual contacts on both plates' inner faces;
# a state with any sampled point of a link inside the handset is illegal.
# The top 3 grasps are executed in the dynamics with the auto-grasp of
# gripper_grasp_phone.yaml. See barrett_plan_mug.yaml for what the files hold.
# Run: handsim run experiments/configs/gripper_plan_phone.yaml
kind: plan
hand:
  urdf: ../../model/hands/parallel_jaw.urdf
initial:
  q_mm: {jaw_left: 0}             # the posture at zero amplitude: fully open
objects:
  - name: phone
    shape: union
    position_mm: [0, 0, 0]        # the planner moves the gripper
    parts:
      - shape: box                # handle bar
        size_mm: [130, 30, 28]
      - shape: box                # earpiece: wider, offset down
        position_mm: [90, 0, -22]
        size_mm: [50, 50, 30]
      - shape: box                # mouthpiece
        position_mm: [-90, 0, -22]
        size_mm: [50, 50, 30]
    material: plastic
    mu: 1.0                       # rubber-plastic (the GraspIt! table)
    stiffness_N_per_m: 5000       # the dynamics of plan.execute (as gripper_grasp_phone.yaml)
    damping_N_s_per_m: 10
    fixed: true
contact_points:
  links: [left_plate, right_plate]
  spacing_mm: 15
  sphere_radius_mm: 1
  faces: ["+z"]
duration_s: 0.001                 # no dynamics: the plan is computed once
sample_interval_s: 0.001
plan:
  seed: 1
  steps: 8000                     # per restart: 4 x 8000 = 32000 (GraspIt!: 70000 per plan)
  restarts: 4
  keep_best: 20
  distinct_distance: 0.2
  T0: 10
  c: 0.54
  d: 3
  position_lo_mm: [-150, -150, -150]
  position_hi_mm: [150, 150, 150]
  position_jump_mm: 100
  eigengrasps:
    - name: close                 # the jaw: m per unit amplitude (prismatic)
      direction: {jaw_left: 1}
      lo: 0
      hi: 0.045
  energy: potential_quality
  execute:                        # the top grasps in the dynamics (kind grasp)
    grasps: 3
    config: gripper_grasp_phone.yaml
