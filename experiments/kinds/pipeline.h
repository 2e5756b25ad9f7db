// Kind `pipeline`: the see-plan-grasp loop of [VisionGrasp], steps 1-3: a
// calibrated pinhole camera (perception/pinhole_camera.h) observes the object's
// model feature points (box corners, cylinder rims, part corners, mesh hull
// vertices) at its true World pose with seeded Gaussian pixel noise; POSIT and
// Levenberg-Marquardt (perception/pose_estimation.h) estimate its pose; the grasp
// planner (kind plan, pipeline.plan_config) plans in the object frame and its
// top grasps are executed in the dynamics with the hand placed relative to the
// *estimated* object while the object sits at its true pose
// (plan.execute.pose_error = X_OtrueOest). A study sweeps pipeline.pixel_noise_px.
// Own section `pipeline:` {plan_config, seed, pixel_noise_px, object_position_mm,
// object_rpy_deg, camera {fx_px, fy_px, cx_px, cy_px, width_px, height_px,
// position_mm, target_mm, up}}. Files: features.csv (true, measured and
// reprojected pixels per feature), pose_estimate.json; plan/ (the nested plan run
// and its execute/rank_N). Metrics: visible_features, reprojection_rms_px,
// pose_error_mm, pose_error_deg, planned_epsilon, executed_grasps, held_grasps,
// best_executed_epsilon. Not yet ([VisionGrasp] steps 4-5): the Puma 560 arm
// carrying the hand (model/puma560.h has its kinematics), visual servoing of the
// grasped object (perception/visual_servo.h has the law) and the monitor.
#pragma once

namespace handsim {

class ExperimentKind;
const ExperimentKind& pipelineKind();

}  // namespace handsim
