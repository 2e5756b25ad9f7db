// Tip-force sensing as a controller sees it (control/impedance_control.h):
// from the external joint torques, F = (P J)ᵀ⁺ τ_ext on the task axes, and a
// seeded Gaussian noise held over each sensor period. The first-order lag of
// a sensor needs a state variable and lives in CartesianImpedance
// (ImpedanceGains::sensor_lag_s). The contact model is not included here:
// experiments/ supplies τ_ext (e.g. ContactModel::handGeneralizedForces) as a
// std::function, as it supplies a TipForceSensor.
#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <functional>

#include "control/impedance_control.h"
#include "control/task_space_control.h"
#include "model/hand_model.h"

namespace handsim {

/// τ_ext (nu entries, N m | N per mobility): the generalized force the
/// environment applies to the hand at a State realized to Velocity.
using JointTorqueSensor = std::function<SimTK::Vector(const SimTK::State&)>;

/// Least-squares tip force from external joint torques: with the station
/// Jacobian J_W (3 x nu, World) and the task axes P (k x 3, orthonormal rows,
/// World), f = argmin |(P J_W)ᵀ f + τ_ext| (the force the tip exerts on the
/// environment is minus the force on the hand, τ_ext = J_Wᵀ F_Hand_W) and
/// F_Tip_W = Pᵀ f (N, World; components off the task axes are 0). Exact when
/// the environment touches only the station and P J_W has full row rank (the
/// planar finger: square). Throws std::invalid_argument on mismatched sizes.
SimTK::Vec3 tipForceFromJointTorques(const SimTK::Matrix& J_W, const Eigen::MatrixXd& P, const SimTK::Vector& tau_ext);

/// A TipForceSensor reading F_Tip_W = tipForceFromJointTorques(J_W(q), P, τ_ext)
/// at the task's station on the plant (its J_W from plant_state, realized to
/// Velocity). Throws std::invalid_argument on an unknown link, non-orthonormal
/// axes or an empty tau_ext function.
TipForceSensor makeJointTorqueTipForceSensor(const HandModel& plant, const StationTask& task, JointTorqueSensor tau_ext);

/// A standard normal draw that depends only on (seed, sample, component):
/// Box-Muller on two unitUniform draws of a SplitMix64 hash, the same bits on
/// every standard library (no std::normal_distribution).
double sensorGaussian(std::uint64_t seed, std::int64_t sample, int component);

/// `sensor` plus Gaussian noise of std noise_std_N (N) on each World
/// component, held over each sensor period: at time t the noise is
/// noise_std_N · sensorGaussian(seed, floor(t / period_s), i). noise_std_N = 0
/// returns `sensor` itself. Throws std::invalid_argument on an empty sensor,
/// noise_std_N < 0 or non-finite, or period_s not > 0 with noise.
TipForceSensor withSensorNoise(TipForceSensor sensor, double noise_std_N, double period_s, std::uint64_t seed);

}  // namespace handsim
