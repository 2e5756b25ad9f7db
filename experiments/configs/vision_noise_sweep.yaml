# The vision pipeline over pixel noise ([VisionGrasp]'s study of a grasp that
# needs a precise pose): pose error, planned vs executed epsilon and held grasps
# per noise level in summary.csv.
# Run: handsim sweep experiments/configs/vision_noise_sweep.yaml --jobs 2
kind: pipeline
duration_s: 0.001
sample_interval_s: 0.001
pipeline:
  plan_config: barrett_plan_mug.yaml
  seed: 1
  pixel_noise_px: 0.5
  object_position_mm: [400, 100, 50]
  object_rpy_deg: [0, 90, 20]
  camera:
    position_mm: [2400, 600, 900]
    target_mm: [400, 100, 50]
    up: [0, 0, 1]
sweep:
  mode: product
  parameters:
    - path: pipeline.pixel_noise_px
      values: [0, 1, 4, 16]
