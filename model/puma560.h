// The Puma 560 arm of [VisionGrasp] step 3: standard Denavit-Hartenberg
// kinematics with the parameters of [Puma1986] (as in Corke's toolbox model):
// a = [0, 0.4318, 0.0203, 0, 0, 0] m, d = [0, 0, 0.15005, 0.4318, 0, 0] m,
// α = [π/2, 0, -π/2, π/2, -π/2, 0]. Frame 0 = the base (World here), frame 6
// = the flange (tool frame T); T_{i-1,i} = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i).
#pragma once
#include <array>

#include "model/simbody.h"

namespace handsim {

/// Standard DH parameters of one joint (revolute: θ is the joint variable).
struct DhJoint {
  double a_m = 0, d_m = 0, alpha_rad = 0;
};

/// [Puma1986]'s six joints (the header's table).
const std::array<DhJoint, 6>& puma560Dh();

using Joints6 = std::array<double, 6>;

/// X_{i-1,i} = Rz(θ) Tz(d) Tx(a) Rx(α) of one DH joint at angle θ (rad).
SimTK::Transform dhTransform(const DhJoint& j, double theta_rad);

/// The flange pose X_0T = Π X_{i-1,i}(q_i) (forward kinematics).
SimTK::Transform puma560Fk(const Joints6& q_rad);

/// Geometric Jacobian at q, 6 x 6, rows (ω; v) of the flange in frame 0:
/// column i = (z_{i-1}; z_{i-1} × (p_T - p_{i-1})).
SimTK::Mat66 puma560Jacobian(const Joints6& q_rad);

/// Inverse kinematics by damped Newton from q0: q <- q + Jᵀ(JJᵀ + μ²I)⁻¹ e with the
/// pose error e = (rotation vector of R_target R(q)ᵀ; p_target - p(q)), until |e| <
/// tol (rad, m). Returns false (q holds the last iterate) when it does not converge
/// in max_iterations (e.g. an unreachable target).
bool puma560Ik(const SimTK::Transform& X_0Target, const Joints6& q0_rad, Joints6& q_rad, double tol = 1e-12,
               int max_iterations = 200);

}  // namespace handsim
