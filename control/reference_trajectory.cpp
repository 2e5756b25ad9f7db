#include "control/reference_trajectory.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace handsim {

namespace {

void requirePositiveFinite(double v, const std::string& what) {
  if (!(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(what + " must be positive and finite, got " + std::to_string(v));
}

int dim(const SimTK::Vector& v) { return v.size(); }
int dim(const SimTK::Vec3&) { return 3; }
double* data(SimTK::Vector& v) { return v.updContiguousScalarData(); }
double* data(SimTK::Vec3& v) { return &v[0]; }
bool allFinite(const SimTK::Vector& v) {
  for (int i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}
bool allFinite(const SimTK::Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

template <class V>
class Blend {
 public:
  explicit Blend(const BlendSpec<V>& spec) : spec_(spec) {
    const size_t np = spec_.points.size();
    if (np < 2) throw std::invalid_argument("reference: need at least 2 points, got " + std::to_string(np));
    const size_t nt_expected = spec_.shape == ProfileShape::MinimumJerk ? np : np - 1;
    if (spec_.times_s.size() != nt_expected)
      throw std::invalid_argument("reference: expected " + std::to_string(nt_expected) + " times for " +
                                  std::to_string(np) + " points, got " + std::to_string(spec_.times_s.size()));
    for (size_t i = 0; i < np; ++i) {
      if (dim(spec_.points[i]) != dim(spec_.points[0]))
        throw std::invalid_argument("reference: point " + std::to_string(i) + " has size " +
                                    std::to_string(dim(spec_.points[i])) + ", point 0 has " +
                                    std::to_string(dim(spec_.points[0])));
      if (!allFinite(spec_.points[i]))
        throw std::invalid_argument("reference: point " + std::to_string(i) + " is not finite");
    }
    for (size_t i = 0; i < spec_.times_s.size(); ++i) {
      if (!std::isfinite(spec_.times_s[i]))
        throw std::invalid_argument("reference: time " + std::to_string(i) + " is not finite");
      if (i > 0 && !(spec_.times_s[i] > spec_.times_s[i - 1]))
        throw std::invalid_argument("reference: times must increase strictly, time " + std::to_string(i) + " = " +
                                    std::to_string(spec_.times_s[i]) + " after " +
                                    std::to_string(spec_.times_s[i - 1]));
    }
    if (spec_.shape == ProfileShape::Exponential) requirePositiveFinite(spec_.time_constant_s, "reference: time constant T");
    nseg_ = static_cast<int>(np) - 1;
    for (const V& p : spec_.points)
      for (int k = 0; k < size(); ++k) points_flat_.push_back(p[k]);
    // a_0 = p_0; a_{i+1} = a_i + (p_{i+1} - a_i) s_i(t_{i+1})
    start_.push_back(spec_.points[0]);
    for (int i = 0; i + 1 < nseg_; ++i) {
      const Profile pr = profile(i, spec_.times_s[i + 1]);
      start_.push_back(start_[i] + (spec_.points[i + 1] - start_[i]) * pr.s);
    }
    for (const V& a : start_)
      for (int k = 0; k < size(); ++k) start_flat_.push_back(a[k]);
  }

  int size() const { return dim(spec_.points[0]); }
  const std::vector<V>& points() const { return spec_.points; }

  // x = a_i + (p_{i+1} - a_i) s,  ẋ = (p_{i+1} - a_i) ṡ,  ẍ = (p_{i+1} - a_i) s̈
  template <class Out>
  void evaluate(double t, Out& x_out, Out& xd_out, Out& xdd_out) const {
    const int n = size();
    double *x = data(x_out), *xd = data(xd_out), *xdd = data(xdd_out);
    if (t < spec_.times_s[0]) {
      for (int k = 0; k < n; ++k) {
        x[k] = points_flat_[k];
        xd[k] = 0;
        xdd[k] = 0;
      }
      return;
    }
    int i = 0;
    while (i + 1 < nseg_ && t >= spec_.times_s[i + 1]) ++i;
    const Profile pr = profile(i, t);
    const double* a = &start_flat_[i * n];
    const double* b = &points_flat_[(i + 1) * n];
    for (int k = 0; k < n; ++k) {
      const double d = b[k] - a[k];
      x[k] = a[k] + d * pr.s;
      xd[k] = d * pr.sdot;
      xdd[k] = d * pr.sddot;
    }
  }

 private:
  Profile profile(int seg, double t) const {
    const double t0 = spec_.times_s[seg];
    switch (spec_.shape) {
      case ProfileShape::Step: return stepProfile(t, t0);
      case ProfileShape::Exponential: return exponentialProfile(t, t0, spec_.time_constant_s);
      case ProfileShape::MinimumJerk: return minimumJerkProfile(t, t0, spec_.times_s[seg + 1] - t0);
    }
    return {};
  }

  BlendSpec<V> spec_;
  std::vector<V> start_;
  std::vector<double> points_flat_, start_flat_;  // row k: point / segment start k
  int nseg_ = 0;
};

class JointBlend final : public JointReference {
 public:
  explicit JointBlend(const BlendSpec<SimTK::Vector>& spec) : blend_(spec) {}
  int size() const override { return blend_.size(); }
  void evaluate(double t_s, SimTK::Vector& q, SimTK::Vector& qdot, SimTK::Vector& qddot) const override {
    const int n = size();
    if (q.size() != n) q.resize(n);
    if (qdot.size() != n) qdot.resize(n);
    if (qddot.size() != n) qddot.resize(n);
    blend_.evaluate(t_s, q, qdot, qddot);
  }

 private:
  Blend<SimTK::Vector> blend_;
};

class CartesianBlend final : public CartesianReference {
 public:
  explicit CartesianBlend(const BlendSpec<SimTK::Vec3>& spec) : blend_(spec) {}
  void evaluate(double t_s, SimTK::Vec3& p_W, SimTK::Vec3& v_W, SimTK::Vec3& a_W) const override {
    blend_.evaluate(t_s, p_W, v_W, a_W);
  }
  std::vector<SimTK::Vec3> keyPoints() const override { return blend_.points(); }

 private:
  Blend<SimTK::Vec3> blend_;
};

template <class V>
BlendSpec<V> twoPoint(ProfileShape shape, const V& a, const V& b, std::vector<double> times, double T) {
  BlendSpec<V> spec;
  spec.shape = shape;
  spec.points = {a, b};
  spec.times_s = std::move(times);
  spec.time_constant_s = T;
  return spec;
}

}  // namespace

Profile exponentialProfile(double t_s, double t0_s, double T_s) {
  requirePositiveFinite(T_s, "exponential reference: time constant T");
  if (t_s < t0_s) return {};
  // s = 1 - e^(-τ/T), ṡ = e^(-τ/T)/T, s̈ = -e^(-τ/T)/T²
  const double e = std::exp(-(t_s - t0_s) / T_s);
  return {1 - e, e / T_s, -e / (T_s * T_s)};
}

Profile minimumJerkProfile(double t_s, double t0_s, double duration_s) {
  requirePositiveFinite(duration_s, "minimum-jerk reference: duration");
  const double tau = (t_s - t0_s) / duration_s;
  if (tau <= 0) return {};
  if (tau >= 1) return {1, 0, 0};
  // s = 10τ³ - 15τ⁴ + 6τ⁵; ṡ = 30τ²(1-τ)²/D; s̈ = 60τ(1 - 3τ + 2τ²)/D²
  const double t2 = tau * tau, t3 = t2 * tau;
  return {10 * t3 - 15 * t3 * tau + 6 * t3 * t2, (30 * t2 - 60 * t3 + 30 * t2 * t2) / duration_s,
          (60 * tau - 180 * t2 + 120 * t3) / (duration_s * duration_s)};
}

Profile stepProfile(double t_s, double t0_s) { return t_s >= t0_s ? Profile{1, 0, 0} : Profile{}; }

std::shared_ptr<JointReference> makeJointBlend(const BlendSpec<SimTK::Vector>& spec) {
  return std::make_shared<JointBlend>(spec);
}
std::shared_ptr<CartesianReference> makeCartesianBlend(const BlendSpec<SimTK::Vec3>& spec) {
  return std::make_shared<CartesianBlend>(spec);
}

std::shared_ptr<JointReference> makeJointExponential(const SimTK::Vector& q0, const SimTK::Vector& qf, double T_s) {
  return makeJointBlend(twoPoint(ProfileShape::Exponential, q0, qf, {0.0}, T_s));
}
std::shared_ptr<JointReference> makeJointStep(const SimTK::Vector& q0, const SimTK::Vector& qf, double t_step_s) {
  return makeJointBlend(twoPoint(ProfileShape::Step, q0, qf, {t_step_s}, 0));
}
std::shared_ptr<JointReference> makeJointMinimumJerk(const SimTK::Vector& q0, const SimTK::Vector& qf, double t0_s,
                                                     double duration_s) {
  return makeJointBlend(twoPoint(ProfileShape::MinimumJerk, q0, qf, {t0_s, t0_s + duration_s}, 0));
}
std::shared_ptr<JointReference> makeJointViaPoints(const std::vector<double>& times_s,
                                                   const std::vector<SimTK::Vector>& points) {
  BlendSpec<SimTK::Vector> spec;
  spec.shape = ProfileShape::MinimumJerk;
  spec.times_s = times_s;
  spec.points = points;
  return makeJointBlend(spec);
}
std::shared_ptr<JointReference> makeJointConstant(const SimTK::Vector& q) {
  return makeJointBlend(twoPoint(ProfileShape::Step, q, q, {0.0}, 0));
}

std::shared_ptr<CartesianReference> makeCartesianExponential(const SimTK::Vec3& p0_W, const SimTK::Vec3& pf_W,
                                                             double T_s) {
  return makeCartesianBlend(twoPoint(ProfileShape::Exponential, p0_W, pf_W, {0.0}, T_s));
}
std::shared_ptr<CartesianReference> makeCartesianStep(const SimTK::Vec3& p0_W, const SimTK::Vec3& pf_W,
                                                      double t_step_s) {
  return makeCartesianBlend(twoPoint(ProfileShape::Step, p0_W, pf_W, {t_step_s}, 0));
}
std::shared_ptr<CartesianReference> makeCartesianMinimumJerk(const SimTK::Vec3& p0_W, const SimTK::Vec3& pf_W,
                                                             double t0_s, double duration_s) {
  return makeCartesianBlend(twoPoint(ProfileShape::MinimumJerk, p0_W, pf_W, {t0_s, t0_s + duration_s}, 0));
}
std::shared_ptr<CartesianReference> makeCartesianViaPoints(const std::vector<double>& times_s,
                                                           const std::vector<SimTK::Vec3>& points_W) {
  BlendSpec<SimTK::Vec3> spec;
  spec.shape = ProfileShape::MinimumJerk;
  spec.times_s = times_s;
  spec.points = points_W;
  return makeCartesianBlend(spec);
}

}  // namespace handsim
