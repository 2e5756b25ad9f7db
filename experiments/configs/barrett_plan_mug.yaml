# kind plan: find grasps of the mug of barrett_grasp_cylinder.yaml with the
# BarrettHand by simulated annealing ([EigenGrasp2009] energies, [Ingber1989]
# schedule and neighbours): the search state is the hand frame's pose in the
# mug's frame (position, rotation axis (theta, phi) and angle) and two
# eigengrasp amplitudes (spread, close). Each state's energy is the potential
# quality of the virtual contacts (contact_points: the inner faces of the
# finger links); a state where any sampled point of a link
# lies inside the mug is illegal. The best distinct states are closed to
# contact kinematically and ranked by epsilon and volume (grasps.csv); plan.csv
# has the energy and temperature per step. Same seed, same files.
# The top 3 grasps are then executed in the dynamics: the auto-grasp of
# barrett_grasp_cylinder.yaml closes the hand from each planned pre-grasp on
# this mug (execute/rank_N, one kind grasp run each); grasps.csv reports the
# planned and the executed epsilon and whether the dynamics holds the grasp.
# Run: handsim run experiments/configs/barrett_plan_mug.yaml
kind: plan
hand:
  urdf: ../../model/hands/barrett_bh8.urdf
initial:                          # the posture at zero eigengrasp amplitude
  q_deg: {f1_spread: 0, f1_j2: 0, f2_j2: 0, f3_j2: 0}
objects:
  - name: mug
    shape: cylinder
    position_mm: [0, 0, 0]        # the planner moves the hand, not the mug
    radius_mm: 45
    length_mm: 120
    material: glass
    mu: 1.0                       # rubber-glass (the GraspIt! table)
    stiffness_N_per_m: 20000      # the dynamics of plan.execute (as barrett_grasp_cylinder.yaml)
    damping_N_s_per_m: 20
    fixed: true
contact_points:                   # virtual contacts: the inner (+z) faces of the finger links
  links: [f1_link2, f1_link3, f2_link2, f2_link3, f3_link2, f3_link3]
  spacing_mm: 25
  sphere_radius_mm: 1
  faces: ["+z"]
duration_s: 0.001                 # no dynamics: the plan is computed once
sample_interval_s: 0.001
plan:
  seed: 1
  steps: 5000                     # per restart (GraspIt!'s default budget is 70000 per plan)
  restarts: 4                     # independent searches, restart r seeded with seed + r
  keep_best: 20
  distinct_distance: 0.2
  T0: 10                          # T(k) = T0 exp(-c k^(1/d))
  c: 0.54
  d: 3
  position_lo_mm: [-150, -150, -150]
  position_hi_mm: [150, 150, 150]
  position_jump_mm: 100
  eigengrasps:                    # the last one is the closing direction
    - name: spread
      direction: {f1_spread: 1}
      lo: 0
      hi: 3.14159
    - name: close
      direction: {f1_j2: 1, f2_j2: 1, f3_j2: 1}
      lo: 0
      hi: 2.4
  energy: potential_quality       # potential_quality | contact
  execute:                        # the top grasps in the dynamics (kind grasp)
    grasps: 3
    config: barrett_grasp_cylinder.yaml   # its hand base, contact points, auto-grasp, integrator
