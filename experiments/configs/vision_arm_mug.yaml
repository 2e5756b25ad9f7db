# kind pipeline, the whole loop of [VisionGrasp]: (1) a calibrated camera about
# 2 m from the workcell sees the mug standing on the table (its eight rim points,
# 0.3 px noise); (2) POSIT + Levenberg-Marquardt estimate its pose; (3) the
# planner of barrett_plan_mug.yaml plans in the mug's frame and its top grasps
# are executed by the hand alone (plan/execute/rank_N); (4) the best-ranked of
# them that the Puma 560 can reach is carried out by the arm and hand of
# arm_grasp_mug.yaml relative to the *estimated* mug (the mug stays where it
# truly is), lifted and servoed by the camera through that config's goal poses,
# while the monitor watches for slip, a drop or a lost track (arm/).
# Figures: plots/vision_figures.py DIR (camera view, servo error, slip).
# Run: handsim run experiments/configs/vision_arm_mug.yaml --plot
kind: pipeline
duration_s: 0.001                 # no dynamics of its own
sample_interval_s: 0.001
pipeline:
  plan_config: barrett_plan_mug.yaml
  arm_config: arm_grasp_mug.yaml
  seed: 1
  pixel_noise_px: 0.3
  object_position_mm: [600, 100, -250]   # the mug's true pose in World (the arm's base frame): lying on the table
  object_rpy_deg: [180, -90, 0]            # its axis along x_W, the bottom toward the arm
  camera:                         # as arm_grasp_mug.yaml's: the servo uses the same camera
    fx_px: 2500
    fy_px: 2500
    cx_px: 320
    cy_px: 240
    width_px: 640
    height_px: 480
    position_mm: [2400, 700, 300]
    target_mm: [620, 170, -150]
    up: [0, 0, 1]
