// Cartesian impedance control of a fingertip station, with force tracking
// ([Seraji1997]), on the actuated coordinates q_a of any HandModel (task
// Jacobian J_a = P J S as in control/task_space_control.h; k task axes).
//
// Per task axis i, with the reference p_r(t) (m, World), the measured force
// F (N, the force the tip exerts on the environment, World, projected on the
// axis) and the desired force F_d:
//   e_i = P_i (p_r - p),  ė_i = P_i (ṗ_r - ṗ)         (position axis, K_i > 0)
//   e_i = 0,              ė_i = -P_i ṗ                 (force axis, K_i = 0: the reference is ignored)
//   w_i = K_i e_i + B_i ė_i + F_d,i + kf_i (F_d,i - F_i)            (N)
// With the feed-forward a_ff,i = P_i p̈_r on position axes (0 on force axes), b_a = Sᵀ (C + G):
// without inertia shaping (M_d empty: the finger keeps its own task inertia Λ):
//   F_cmd = w + Λ (a_ff - P J̇u) + J̄ᵀ b_a,   τ = J_aᵀ F_cmd + N (b_a - c q̇_a)
// so Λ (ẍ - a_ff) = w - F: at rest K_i e_i + F_d,i + kf_i (F_d,i - F_i) = F_i.
// With inertia shaping (M_d = diag(m_i), needs the sensor):
//   a* = a_ff + (w - F) / m,   F_cmd = Λ (a* - P J̇u) + J̄ᵀ b_a + F,   τ as above
// so with an exact model and sensor each axis obeys
//   m_i ë_i + B_i ė_i + K_i e_i = (1 + kf_i)(F_i - F_d,i)   (e = p_r - p).
// Λ = (J_a M_a⁻¹ J_aᵀ)⁻¹, J̄ = M_a⁻¹ J_aᵀ Λ, N = I - J_aᵀ J̄ᵀ (N = 0 when k = na).
//
// Force tracking against a wall of stiffness K_e at x_e along the axis:
// known stiffness ([Seraji1997]): a position axis with p_r = x_e + F_d / K_e
// rests at F = F_d; unknown stiffness: a force axis (K_i = 0), whose position
// is the integral of the force error (B ẋ = (1 + kf)(F_d - F) at low
// frequency), rests at F = F_d for any K_e and x_e, and in free space moves
// toward the wall at the guard speed v_g = (1 + kf) F_d / B (the guarded
// approach: speed-limited until the contact force rises, then force control).
//
// Sensing (control/force_sensor.h): the sensor is any TipForceSensor (the
// contact model's force, J⁻ᵀ τ_ext from joint torques, either with seeded
// noise); with sensor_lag_s = T > 0 the law sees F_s, a Simbody z variable per
// World component with Ḟ_s = (F - F_s) / T, F_s(0) = 0 (a first-order lag).
//
// Force tracking on the force axis i (the one task axis with F_d,i != 0;
// s = sign F_d,i, δ = s (P_i p - x_e) the penetration, f = s F_s,i):
//   known stiffness: P_i p_r = x_e + s |F_d,i| / K_e     ([Seraji1997])
//   adaptive:        P_i p_r = x_e + s |F_d,i| / K̂e, with the normalised gradient law
//     dK̂e/dt = γ δ (f - K̂e δ) / (δ² + δ0²) for δ > 0 (0 apart; K̂e held above 1e-3 K̂e(0)),
//   a Simbody z variable. On a spring wall (f = K_e δ, δ >> δ0) it is
//   dK̂e/dt = γ (K_e - K̂e): K̂e - K_e = (K̂e(0) - K_e) e^(-γ t) while in contact,
//   within 1 % of the initial error after ln(100) / γ. (Adaptive force tracking is
//   [Seraji1997]'s idea; this estimator, with x_e known, is our own form of it.)
//   P_i ṗ_r = P_i p̈_r = 0 there.
#pragma once
#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include "control/computed_torque.h"
#include "control/hand_controller.h"
#include "control/operational_space.h"
#include "control/reference_trajectory.h"
#include "control/task_space_control.h"
#include "model/hand_model.h"

namespace handsim {

/// The force F_Tip_W (N, World) the controlled station exerts on the
/// environment at a State realized to Velocity (e.g. from a contact model).
using TipForceSensor = std::function<SimTK::Vec3(const SimTK::State&)>;

/// Impedance per task axis: each list has 1 entry (all k axes) or k entries.
struct ImpedanceGains {
  std::vector<double> stiffness_N_per_m;  ///< K_d per axis (0: a force axis)
  std::vector<double> damping_Ns_per_m;   ///< B_d per axis
  std::vector<double> inertia_kg;         ///< M_d per axis (> 0); empty: no inertia shaping
  std::vector<double> force_gain;         ///< kf per axis (dimensionless, >= 0); empty: 0
  SimTK::Vec3 F_Tip_W_desired{0};         ///< F_d: force the tip should exert on the environment (N, World)
  double null_damping_Nms = 0;            ///< c (N m s/rad)
  double sensor_lag_s = 0;                ///< T of the sensed force's first-order lag (s); 0: none
};

/// How the force axis' reference is made (see the header comment).
enum class ForceTracking {
  None,            ///< the reference as given (a force axis, K_i = 0, integrates the force error)
  KnownStiffness,  ///< P_i p_r = x_e + F_d,i / K_e
  Adaptive,        ///< P_i p_r = x_e + F_d,i / K̂e, K̂e by the gradient law
};

struct ForceTrackingOptions {
  ForceTracking mode = ForceTracking::None;
  double environment_position_m = NAN;       ///< x_e: the environment's surface on the force axis (m, World, P_i p)
  double environment_stiffness_N_per_m = NAN;  ///< known: K_e; adaptive: the initial estimate K̂e(0) (N/m)
  double adaptation_rate_per_s = 0;          ///< γ (1/s), adaptive only
  double adaptation_deadband_m = 1e-6;       ///< δ0 (m), adaptive only
};

class CartesianImpedance : public HandController {
 public:
  /// Throws std::invalid_argument on: unknown link, bad axes, a gain list
  /// whose size is neither 1 nor k, negative or non-finite gains, an inertia
  /// that is not > 0, no reference, or inertia shaping / force gain without a sensor.
  /// With force tracking (not None) also on: no single task axis with F_d,i != 0, K_i = 0 on it,
  /// x_e non-finite, K_e not > 0, γ not > 0 (adaptive), δ0 not > 0 (adaptive), adaptive without
  /// a sensor; and on sensor_lag_s < 0 or non-finite, or a lag without a sensor.
  CartesianImpedance(const HandModel& plant, const StationTask& task, std::shared_ptr<const CartesianReference> reference,
                     const ImpedanceGains& gains, TipForceSensor sensor, const ControllerOptions& options = {},
                     const ForceTrackingOptions& tracking = {});
  const StationTask& task() const { return task_; }
  /// K_d, B_d, M_d (0 when not shaped), kf and F_d of each task axis (N/m, N s/m, kg, 1, N).
  const std::vector<double>& stiffnessPerAxis() const { return K_; }
  const std::vector<double>& dampingPerAxis() const { return B_; }
  const std::vector<double>& inertiaPerAxis() const { return M_; }
  const std::vector<double>& forceGainPerAxis() const { return kf_; }
  const std::vector<double>& desiredForcePerAxis() const { return Fd_; }
  /// Free-space speed (m/s) of force axis i toward F_d: (1 + kf_i) |F_d,i| / B_i; 0 on a position axis.
  double guardSpeed(int axis) const;
  /// Force-tracking axis (index into task().axes_W), -1 without force tracking.
  int forceAxis() const { return ft_axis_; }
  /// The force the law sees, F_s (N, World): the sensor's reading, or its lagged z
  /// variables when sensor_lag_s > 0; plant_state realized to Velocity (Position with a lag).
  /// 0 without a sensor.
  SimTK::Vec3 sensedForce(const SimTK::State& plant_state) const;
  /// K̂e (N/m): the adaptive estimate (a z variable), K_e for known stiffness, NaN otherwise.
  double stiffnessEstimate(const SimTK::State& plant_state) const;
  /// Allocates this law's Scratch in each State (after HandController's entry) and the z
  /// variables of the lag (3) and of the adaptive estimate (1).
  void realizeTopology(SimTK::State& state) const override;
  /// HandController::calcForce, then the z derivatives: Ḟ_s = (F - F_s) / T and dK̂e/dt.
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;

  /// Per-run buffers of the law (a cache entry of each plant State).
  struct Scratch {
    Scratch(const InverseDynamicsWorkspace& workspace, int na, int k)
        : os(workspace, na, k), w(k), Fk(k), acc(k), Fcmd(k), tau(na) {}
    OperationalSpace os;
    Eigen::VectorXd w, Fk, acc, Fcmd, tau;
    SimTK::Vec3 F_raw_W{0};   // the sensor's reading at the last evaluation (N, World)
    double delta_m = 0;       // force axis: penetration δ at the last evaluation
  };

 protected:
  void computeCommand(const SimTK::State& plant_state, ControlSample& out) const override;

 private:
  void taskWrench(const SimTK::State& s, const SimTK::State& plant_state, ControlSample& out, Scratch& sc,
                  Eigen::Vector3d& a_r) const;

  StationTask task_;
  std::shared_ptr<const CartesianReference> reference_;
  ImpedanceGains gains_;
  TipForceSensor sensor_;
  ForceTrackingOptions tracking_;
  int ft_axis_ = -1;
  double ft_sign_ = 1, K_floor_ = 0;
  std::vector<double> K_, B_, M_, kf_, Fd_;  // per task axis (k)
  bool shaped_ = false;
  SimTK::MobilizedBodyIndex mobod_;
  SimTK::Vec3 p_B_;
  Eigen::MatrixXd P_;  // k x 3
  mutable SimTK::CacheEntryIndex scratch_index_;
  mutable SimTK::ZIndex z_lag_, z_stiffness_;  // topology information, as scratch_index_
};

/// Build, add to plant.forces() (before plant.finalize()) and return for logging.
CartesianImpedance& addCartesianImpedance(HandModel& plant, const StationTask& task,
                                          std::shared_ptr<const CartesianReference> reference,
                                          const ImpedanceGains& gains, TipForceSensor sensor = {},
                                          const ControllerOptions& options = {},
                                          const ForceTrackingOptions& tracking = {});

/// Steady contact force (N) of an impedance K_d (N/m) with its rest point Δ = x_d - x_e (m)
/// inside a wall K_e (N/m): springs in series, F = K_d K_e Δ / (K_d + K_e); 0 when Δ <= 0.
double seriesSpringForce(double Kd_N_per_m, double Ke_N_per_m, double xd_minus_xe_m);

/// Reference position (m) along the wall normal that rests at F_d on a wall of known
/// stiffness ([Seraji1997]): x_r = x_e + F_d / K_e. Throws std::invalid_argument if K_e <= 0.
double forceTrackingReference(double x_e_m, double Fd_N, double Ke_N_per_m);

/// Closed-form solution e(t), ė(t) of m ë + b ė + k e = 0 (m > 0, b, k >= 0, not both
/// 0) from e(0) = e0, ė(0) = v0 (under-, critically and over-damped cases).
void dampedOscillatorResponse(double m, double b, double k, double e0, double v0, double t_s, double& e, double& edot);

}  // namespace handsim
