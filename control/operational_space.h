// The operational-space quantities of a station task on the actuated
// coordinates q_a, shared by the task-space computed torque and the Cartesian
// impedance ([Barrett2013] eqs. 8-9; the operational-space formulation, as
// Simbody's TaskSpaceControl-UR10 example):
//   J_a = P J S (k x na),  M_a = Sᵀ M S,  b_a = Sᵀ (C + G)
//   Λ = (J_a M_a⁻¹ J_aᵀ)⁻¹,  J̄ = M_a⁻¹ J_aᵀ Λ,  N = I - J_aᵀ J̄ᵀ
//   τ = J_aᵀ F + N (b_a - c q̇_a)
// J is Simbody's station Jacobian (3 x nu, World), P the k task axes as rows.
#pragma once
#include <Eigen/Dense>

#include "control/computed_torque.h"
#include "control/controller_model.h"
#include "model/hand_model.h"

namespace handsim {

/// Per-run buffers (a law keeps one in each State's cache) and the result.
struct OperationalSpace {
  /// Sized for na actuated DOFs and k task axes.
  OperationalSpace(const InverseDynamicsWorkspace& workspace, int na, int k);
  InverseDynamicsWorkspace ws;
  SimTK::Matrix J, M_a;
  SimTK::Vector b_a;
  Eigen::MatrixXd Ja, Ma, MinvJt, Lambda, Jbar, Nt;  ///< J_a, M_a, M_a⁻¹ J_aᵀ, Λ, J̄, N = I - J_aᵀ J̄ᵀ
  Eigen::VectorXd b, qdot;                           ///< b_a, q̇_a
  Eigen::Vector3d Jdotu = Eigen::Vector3d::Zero();   ///< J̇u of the station (m/s², World)
};

/// J_a = P J S (k x na) from Simbody's station Jacobian J (3 x nu) and the coupling S.
void reducedTaskJacobian(const SimTK::Matrix& J, const ActuationMap& map, const Eigen::MatrixXd& P, Eigen::MatrixXd& Ja);

/// Fills `os` at `s` (realized to Velocity) for the station p_B on `body`:
/// J_a, J̇u, M_a, b_a, q̇_a (from qdot_a, size na), Λ, J̄ and N, the equations above.
/// `model` and `map` are the ones `os.ws` was made with. No allocation after the first call.
void computeOperationalSpace(const HandModel& model, const ActuationMap& map, const SimTK::State& s,
                             SimTK::MobilizedBodyIndex body, const SimTK::Vec3& p_B, const Eigen::MatrixXd& P,
                             const SimTK::Vector& qdot_a, OperationalSpace& os);

/// τ = J_aᵀ F + N (b_a - c q̇_a) (N m): the task force F (k, N) and the
/// null-space bias compensation with joint damping c (N m s/rad).
void operationalTorque(const OperationalSpace& os, const Eigen::VectorXd& F, double null_damping_Nms, Eigen::VectorXd& tau);

}  // namespace handsim
