// Task-space control of a fingertip station ([Barrett2013] eqs. 8-9: ẋ = J q̇,
// ẍ = J q̈ + J̇ q̇, τ = Jᵀ F), on the actuated coordinates q_a of any HandModel
// (J_a = P J S: Simbody's station Jacobian J (3 x nu), the coupling S, and P,
// the k task axes as rows):
//
// Task coordinates: e = P (p_d - p), ė = P (ṗ_d - ṗ) (k entries, m and m/s,
// one per task axis); gains act per task axis as diagonal matrices,
// K = diag(k_1 … k_k), given as one value for all axes or one per axis (in
// the order of StationTask::axes_W).
//
// Task-space computed torque (operational-space formulation, as Simbody's
// TaskSpaceControl-UR10 example):
//   Λ = (J_a M_a⁻¹ J_aᵀ)⁻¹,  J̄ = M_a⁻¹ J_aᵀ Λ,  M_a = Sᵀ M S,  b_a = Sᵀ (C + G)
//   F = Λ (P ẍ_d + K_d ė + K_p e) + μ + p,   μ + p = J̄ᵀ b_a - Λ P J̇u
//   τ = J_aᵀ F + (I - J_aᵀ J̄ᵀ)(b_a - c q̇_a)
//   K_p = diag(kp_i) (1/s²), K_d = diag(kd_i) (1/s)
// With an exact model each task axis i obeys ë_i + kd_i ė_i + kp_i e_i = 0;
// the null-space term compensates bias forces and damps (gain c) the motions
// the task leaves free (a redundant finger, and every DOF of the other fingers).
//
// Jacobian-transpose PD (model-free, for comparison):
//   τ = J_aᵀ (K_x e + B_x ė) - c q̇_a          (no M, C, G)
//   K_x = diag(stiffness_i) (N/m), B_x = diag(damping_i) (N s/m)
//
// Task dimensions (fingertipTask). Let n be the number of actuated DOFs that
// move the station and r the dimension of the span of their station-Jacobian
// columns over a few configurations. r = 2 (a planar chain, e.g. the planar
// finger in the x-z plane): k = 2, the plane's axes (World axes when the plane
// normal is one). r = 3 and n >= 3: k = 3, the World axes. r = 3 with n < 3
// (a coupled or 2-DOF spatial finger, whose tip moves on a curved surface):
// no constant task axes exist, give them explicitly (StationTask::axes_W).
// k < n leaves n - k null-space DOFs, damped by c.
#pragma once
#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "control/computed_torque.h"
#include "control/hand_controller.h"
#include "control/operational_space.h"
#include "control/reference_trajectory.h"
#include "model/hand_model.h"

namespace handsim {

/// A station on a link controlled along k orthonormal World directions.
struct StationTask {
  std::string link;                       ///< e.g. "tip", "f1_tip"
  SimTK::Vec3 p_L{0};                     ///< station in the link frame (m)
  std::vector<SimTK::UnitVec3> axes_W;    ///< task directions (World); empty: picked by fingertipTask's rule
};

/// The task of a fingertip station with its axes picked by the rule above
/// (evaluated at the default state). Throws std::invalid_argument naming the
/// link when no actuated DOF moves it, or when the rule cannot pick axes.
StationTask fingertipTask(const HandModel& model, const std::string& tip_link, const SimTK::Vec3& p_L = SimTK::Vec3(0));

/// Gains per task axis: each list has 1 entry (all k task axes) or k entries
/// (one per axis of StationTask::axes_W, in that order).
struct TaskSpaceGains {
  std::vector<double> kp_per_s2;   ///< Kp (1/s²) per task axis
  std::vector<double> kd_per_s;    ///< Kd (1/s) per task axis
  double null_damping_Nms = 0;     ///< c, null-space joint damping (N m s/rad)
};

class TaskSpaceComputedTorque : public HandController {
 public:
  /// Throws std::invalid_argument on: unknown link, axes not orthonormal or
  /// more than 3, a gain list whose size is neither 1 nor k (the message
  /// names the gain, its size and k), negative / non-finite gains (named,
  /// with the axis), no reference.
  TaskSpaceComputedTorque(const HandModel& plant, const StationTask& task,
                          std::shared_ptr<const CartesianReference> reference, const TaskSpaceGains& gains,
                          const ControllerOptions& options = {});
  const StationTask& task() const { return task_; }
  /// Kp and Kd of each of the k task axes (1/s², 1/s), expanded from the gains given.
  const std::vector<double>& kpPerAxis() const { return kp_; }
  const std::vector<double>& kdPerAxis() const { return kd_; }
  /// Allocates this law's Scratch in each State (after HandController's entry).
  void realizeTopology(SimTK::State& state) const override;

  /// Per-run buffers of the law (a cache entry of each plant State).
  struct Scratch {
    Scratch(const InverseDynamicsWorkspace& workspace, int na, int k) : os(workspace, na, k), F(k), tau(na), xstar(k) {}
    OperationalSpace os;
    Eigen::VectorXd F, tau, xstar;
  };

 protected:
  void computeCommand(const SimTK::State& plant_state, ControlSample& out) const override;

 private:
  StationTask task_;
  std::shared_ptr<const CartesianReference> reference_;
  TaskSpaceGains gains_;
  std::vector<double> kp_, kd_;           // per task axis (k)
  bool uniform_ = true;                   // the same Kp and the same Kd on every axis
  SimTK::MobilizedBodyIndex mobod_;
  SimTK::Vec3 p_B_;                       // station in the body frame
  Eigen::MatrixXd P_;                     // k x 3
  // Topology information (set in realizeTopology), not per-run data.
  mutable SimTK::CacheEntryIndex scratch_index_;
};

/// Cartesian stiffness and damping per task axis: each list has 1 entry (all
/// k task axes) or k entries (one per axis of StationTask::axes_W).
struct JacobianTransposeGains {
  std::vector<double> stiffness_N_per_m;  ///< K_x (N/m) per task axis
  std::vector<double> damping_Ns_per_m;   ///< B_x (N s/m) per task axis
  double joint_damping_Nms = 0;           ///< c (N m s/rad)
};

class JacobianTransposePd : public HandController {
 public:
  /// Same checks as TaskSpaceComputedTorque (stiffness, damping, joint damping).
  JacobianTransposePd(const HandModel& plant, const StationTask& task,
                      std::shared_ptr<const CartesianReference> reference, const JacobianTransposeGains& gains,
                      const ControllerOptions& options = {});
  const StationTask& task() const { return task_; }
  /// K_x and B_x of each of the k task axes (N/m, N s/m), expanded from the gains given.
  const std::vector<double>& stiffnessPerAxis() const { return K_; }
  const std::vector<double>& dampingPerAxis() const { return B_; }
  /// Allocates this law's Scratch in each State (after HandController's entry).
  void realizeTopology(SimTK::State& state) const override;

  /// Per-run buffers of the law (a cache entry of each plant State).
  struct Scratch {
    SimTK::Matrix J;
  };

 protected:
  void computeCommand(const SimTK::State& plant_state, ControlSample& out) const override;

 private:
  StationTask task_;
  std::shared_ptr<const CartesianReference> reference_;
  JacobianTransposeGains gains_;
  std::vector<double> K_, B_;             // per task axis (k)
  bool uniform_ = true;                   // the same K_x and the same B_x on every axis
  SimTK::MobilizedBodyIndex mobod_;
  SimTK::Vec3 p_B_;
  Eigen::MatrixXd P_;
  // Topology information (set in realizeTopology), not per-run data.
  mutable SimTK::CacheEntryIndex scratch_index_;
};

/// Build, add to plant.forces() (before plant.finalize()) and return for logging.
TaskSpaceComputedTorque& addTaskSpaceComputedTorque(HandModel& plant, const StationTask& task,
                                                    std::shared_ptr<const CartesianReference> reference,
                                                    const TaskSpaceGains& gains, const ControllerOptions& options = {});
JacobianTransposePd& addJacobianTransposePd(HandModel& plant, const StationTask& task,
                                            std::shared_ptr<const CartesianReference> reference,
                                            const JacobianTransposeGains& gains, const ControllerOptions& options = {});

}  // namespace handsim
