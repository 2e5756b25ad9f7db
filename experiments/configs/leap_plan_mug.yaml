# kind plan: find grasps of the decomposed mug of leap_grasp_mug.yaml
# (experiments/data/mug_decomposed.obj: 30 convex parts, a union) with the
# LEAP hand (model/hands/leap_hand/) by simulated annealing
# ([EigenGrasp2009] energies, [Ingber1989] schedule and neighbours), as
# barrett_plan_mug.yaml does for the BarrettHand. The search state is the hand
# frame's (`base`) pose in the mug's frame and three eigengrasp amplitudes over
# LEAP's 16 joints: the thumb's opposition (joint 12), the finger spread (index
# abduction 0 and ring abduction 8 apart) and the closing (every MCP, PIP and
# DIP flexion and the thumb's flexions 14 and 15 together; the last one closes
# the hand). Virtual contacts: spheres on every face of every link's collision
# shapes, 10 mm apart; a state where any sampled point of a link lies inside
# the mug (or inside a link two moving joints away) is illegal. The best
# distinct states are closed to contact kinematically and ranked by epsilon
# and volume; the top 3 are executed in the dynamics with the auto-grasp,
# contact points (6 mm, every face) and integrator of leap_grasp_mug.yaml.
# Budget: 4 restarts x 5000 steps, as barrett_plan_mug.yaml.
# A pre-grasp whose execute contact spheres start inside the mug is backed off
# against plan.approach_direction (plan.cpp clearPreGrasp): LEAP's palm normal +x
# of `base` (the default, +z, is the BarrettHand's and runs along LEAP's fingers).
# Measured, brute force (handsim 2e02099, before the broad phase; one core): 398 s wall in
# all; the annealing about 105 s (190 energy evaluations a second), rank 1's
# execution 108 s. 5 force-closure grasps among the 20 kept (best planned
# epsilon 0.269, 15 virtual contacts); of the top 3 the dynamics holds 1
# (rank 1: 5 contacts on 4 links, executed epsilon 0.0005); ranks 2 and 3 are
# not run: after the 5 mm retreat along -z their execute contact spheres still
# start inside the mug (0.4 mm and 3.3 mm).
# Run: handsim run experiments/configs/leap_plan_mug.yaml
kind: plan
hand:
  urdf: ../../model/hands/leap_hand/leap_hand_right.urdf
initial:                          # the posture at zero eigengrasp amplitude: all joints 0
  q_deg: {"12": 0}
objects:
  - name: mug
    shape: mesh                   # 30 o groups: a union of 30 convex hulls
    mesh_file: ../data/mug_decomposed.obj
    mesh_scale_to_m: 1            # the file is in metres
    position_mm: [0, 0, 0]        # the planner moves the hand, not the mug
    material: glass
    mu: 1.0                       # rubber-glass (the GraspIt! table)
    stiffness_N_per_m: 20000      # the dynamics of plan.execute (as leap_grasp_mug.yaml)
    damping_N_s_per_m: 20
    fixed: true
contact_points:                   # virtual contacts: every face of every link's collision shapes
  links: []
  spacing_mm: 10
  sphere_radius_mm: 1
  faces: [all]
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
  position_lo_mm: [-220, -220, -160]   # the hand root in the mug frame (mug: z 0..120 mm, r 40 mm);
  position_hi_mm: [220, 220, 280]      # the palm is ~100 mm from the root, the fingertips ~230 mm
  position_jump_mm: 100
  eigengrasps:                    # the last one is the closing direction
    - name: thumb_opposition
      direction: {"12": 1}        # rad per unit amplitude
      lo: 0
      hi: 2.09
    - name: spread
      direction: {"0": -1, "8": 1}   # index toward +y, ring toward -y
      lo: -0.3
      hi: 0.5
    - name: close
      direction: {"1": 1, "5": 1, "9": 1, "2": 1, "6": 1, "10": 1, "3": 1, "7": 1, "11": 1,
                  "14": 1, "15": 1}
      lo: 0
      hi: 1.6
  energy: potential_quality       # potential_quality | contact
  approach_direction: [1, 0, 0]   # the palm normal in the hand frame: pre-grasps back off along -x
  execute:                        # the top grasps in the dynamics (kind grasp)
    grasps: 3
    config: leap_grasp_mug.yaml   # its hand base, contact points, auto-grasp, integrator
