# The whole loop of vision_arm_mug.yaml over pixel noise and noise draws
# ([VisionGrasp]'s second example, a grasp that needs a precise pose): per run the
# pose error, the planned and executed epsilon, which rank the arm carried out and
# whether it held the mug to the last goal (arm_dropped), in summary.csv.
# Run: handsim sweep experiments/configs/vision_arm_noise_sweep.yaml --jobs 2
#      plots/vision_figures.py out/vision_arm_noise_sweep  (pose_error.png)
kind: pipeline
duration_s: 0.001
sample_interval_s: 0.001
pipeline:
  plan_config: barrett_plan_mug.yaml
  arm_config: arm_grasp_mug.yaml
  seed: 1
  pixel_noise_px: 0.3
  object_position_mm: [600, 100, -250]
  object_rpy_deg: [180, -90, 0]
  camera:
    position_mm: [2400, 700, 300]
    target_mm: [620, 170, -150]
    up: [0, 0, 1]
sweep:
  mode: product
  parameters:
    - path: pipeline.pixel_noise_px
      values: [0, 0.3, 1, 3]
    - path: pipeline.seed
      values: [1, 2, 3]
