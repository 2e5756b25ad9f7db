#include "control/force_sensor.h"

#include <cmath>
#include <stdexcept>

#include "control/simulated_annealing.h"

namespace handsim {

namespace {

// SplitMix64's finaliser: a bijective mix of 64 bits.
std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

SimTK::Vec3 tipForceFromJointTorques(const SimTK::Matrix& J_W, const Eigen::MatrixXd& P, const SimTK::Vector& tau_ext) {
  const int nu = J_W.ncol(), k = static_cast<int>(P.rows());
  if (J_W.nrow() != 3 || P.cols() != 3 || tau_ext.size() != nu || k < 1)
    throw std::invalid_argument("tipForceFromJointTorques: expected J_W 3 x nu, P k x 3 and tau_ext of nu entries");
  Eigen::MatrixXd PJt(nu, k);  // (P J_W)ᵀ
  for (int u = 0; u < nu; ++u)
    for (int i = 0; i < k; ++i) PJt(u, i) = P(i, 0) * J_W(0, u) + P(i, 1) * J_W(1, u) + P(i, 2) * J_W(2, u);
  Eigen::VectorXd rhs(nu);
  for (int u = 0; u < nu; ++u) rhs[u] = -tau_ext[u];
  const Eigen::VectorXd f = PJt.completeOrthogonalDecomposition().solve(rhs);
  const Eigen::Vector3d F = P.transpose() * f;
  return SimTK::Vec3(F[0], F[1], F[2]);
}

TipForceSensor makeJointTorqueTipForceSensor(const HandModel& plant, const StationTask& task, JointTorqueSensor tau_ext) {
  if (!tau_ext) throw std::invalid_argument("makeJointTorqueTipForceSensor: no joint-torque sensor");
  const LinkInfo& li = plant.link(task.link);
  const SimTK::MobilizedBodyIndex mobod = li.mobod;
  const SimTK::Vec3 p_B = li.X_BL * task.p_L;
  const int k = static_cast<int>(task.axes_W.size());
  if (k < 1 || k > 3) throw std::invalid_argument("makeJointTorqueTipForceSensor: expected 1 to 3 task axes");
  Eigen::MatrixXd P(k, 3);
  for (int i = 0; i < k; ++i)
    for (int c = 0; c < 3; ++c) P(i, c) = task.axes_W[i][c];
  if (!(P * P.transpose()).isApprox(Eigen::MatrixXd::Identity(k, k), 1e-9))
    throw std::invalid_argument("makeJointTorqueTipForceSensor: task axes must be orthonormal");
  const HandModel* model = &plant;
  return [model, mobod, p_B, P, tau_ext](const SimTK::State& s) {
    SimTK::Matrix J_W;
    model->matter().calcStationJacobian(s, mobod, p_B, J_W);
    return tipForceFromJointTorques(J_W, P, tau_ext(s));
  };
}

double sensorGaussian(std::uint64_t seed, std::int64_t sample, int component) {
  const std::uint64_t h = mix64(mix64(mix64(seed) ^ static_cast<std::uint64_t>(sample)) ^ static_cast<std::uint64_t>(component));
  const double u1 = 1 - unitUniform(mix64(h)), u2 = unitUniform(mix64(h ^ 0xD1B54A32D192ED03ull));
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

TipForceSensor withSensorNoise(TipForceSensor sensor, double noise_std_N, double period_s, std::uint64_t seed) {
  if (!sensor) throw std::invalid_argument("withSensorNoise: no sensor");
  if (!std::isfinite(noise_std_N) || noise_std_N < 0)
    throw std::invalid_argument("withSensorNoise: noise std must be finite and >= 0 N");
  if (noise_std_N == 0) return sensor;
  if (!std::isfinite(period_s) || !(period_s > 0))
    throw std::invalid_argument("withSensorNoise: the sensor period must be finite and > 0 s");
  return [sensor, noise_std_N, period_s, seed](const SimTK::State& s) {
    const auto sample = static_cast<std::int64_t>(std::floor(s.getTime() / period_s));
    SimTK::Vec3 F = sensor(s);
    for (int i = 0; i < 3; ++i) F[i] += noise_std_N * sensorGaussian(seed, sample, i);
    return F;
  };
}

}  // namespace handsim
