# kind pipeline ([VisionGrasp] steps 1-3): a calibrated camera 2 m from the
# workcell sees the mug's eight rim points at its true pose with 0.5 px noise;
# POSIT + Levenberg-Marquardt estimate its pose; the planner of
# barrett_plan_mug.yaml plans in the mug's frame and executes its top grasps
# in the dynamics with the hand placed relative to the *estimated* mug while
# the mug stays where it truly is. pose_estimate.json, features.csv, and plan/
# (the plan run and its execute/rank_N). vision_noise_sweep.yaml sweeps the noise.
# The arm (Puma 560), visual servoing and the monitor ([VisionGrasp] steps 4-5): vision_arm_mug.yaml.
# Run: handsim run experiments/configs/vision_mug.yaml
kind: pipeline
duration_s: 0.001                 # no dynamics of its own
sample_interval_s: 0.001
pipeline:
  plan_config: barrett_plan_mug.yaml
  seed: 1                         # the pixel noise draws
  pixel_noise_px: 0.5
  object_position_mm: [400, 100, 50]   # the mug's true pose in World
  object_rpy_deg: [0, 90, 20]
  camera:                         # a CCD with a 25 mm lens and 10 um pixels: f = 2500 px
    fx_px: 2500
    fy_px: 2500
    cx_px: 320
    cy_px: 240
    width_px: 640
    height_px: 480
    position_mm: [2400, 600, 900]      # about 2 m from the mug
    target_mm: [400, 100, 50]
    up: [0, 0, 1]
