// Kind `arm`: a grasp executed by an arm and a hand, then servoed by the
// camera ([VisionGrasp] steps 3-4, the monitor of its loop). One HandModel
// holds the Puma 560 of [Puma1986] and the hand on its flange
// (model/hands/puma560_barrett.urdf). The object (free) stands on a table,
// modelled as a 6-DoF spring-damper holding it at its placed pose until the
// lift (the contact model has no object-object contact), released over
// arm.table.release_s.
//   1. move:     joint computed torque (control/arm_servo.h) from the home
//                posture (initial.q_deg) to the pre-grasp, the IK solution
//                (model/puma560.h) of X_WH = X_WOest X_OH Tz(-approach);
//   2. approach: to the grasp X_WOest X_OH along z_H;
//   3. close:    the hand's auto-grasp (control/auto_grasp.h) from t_grasp;
//   4. lift:     to the grasp raised by arm.lift_mm (World z);
//   5. servo:    image-based visual servoing ([Chaumette2006]) of the held
//                object through arm.servo.goals: at each camera frame the
//                visible features (not behind a hand link's box) with pixel
//                noise, the pose tracked from the last frame (POSIT at the
//                first, then Levenberg-Marquardt: perception/pose_estimation.h)
//                for the depths, V_C = -λ L⁺ (s - s*), the object's twist
//                -V_C carried to the flange, q̇ = Jᵀ (J Jᵀ + μ² I)⁻¹ V.
//                A goal is reached when the RMS image error is below
//                goal_tolerance_px; then the next one is servoed to.
// Monitor: the object's pose in the hand frame against its pose at the end
// of the close (slip in mm and deg), the contacts, the grasp's epsilon at the
// end of the close and at the end; a drop (slip beyond drop_mm or no contact
// after the release), a slip (beyond slip_mm / slip_deg) and a lost track
// (a frame with fewer than 4 visible features: the arm holds) are flagged.
// Own section `arm:` (experiments/configs/arm_grasp_mug.yaml documents each key).
// Files: trajectory.csv (phase, arm reference and torques, object pose, servo
// goal, image error, visible features, slip, contacts), monitor.json.
#pragma once

namespace handsim {

class ExperimentKind;
const ExperimentKind& armKind();

}  // namespace handsim
