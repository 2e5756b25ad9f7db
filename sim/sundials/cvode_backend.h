// SUNDIALS 6.4 CVODE (BDF, Newton, dense direct solver, difference-quotient
// Jacobian, root finding, projection) behind a plain C++ interface.
//
// Why a separate shared library (handsim_cvode): Debian's libSimTKmath.so
// exports the old SUNDIALS 2.x bundled with CPodes (N_VNew_Serial, N_VClone,
// denseGETRF, ...). Linked side by side, those symbols interpose on
// SUNDIALS 6's and CVODE breaks (seen: SUNLinSol_Dense returns NULL). This
// library links the static SUNDIALS archives with --exclude-libs,ALL so its
// SUNDIALS symbols stay private; it includes no Simbody header.
#pragma once
#include <functional>
#include <memory>
#include <string>

namespace handsim::cvode {

struct Problem {
  int n = 0;  ///< state size
  /// ẏ = f(t, y); return 0 ok, > 0 recoverable (CVODE retries smaller), < 0 fatal.
  std::function<int(double t, const double* y, double* ydot)> rhs;
  int num_roots = 0;
  /// g_i(t, y), i < num_roots; return 0 ok, nonzero fatal.
  std::function<int(double t, const double* y, double* g)> roots;
  /// corr = P(y) - y onto the constraint manifold; empty = no projection.
  /// Return 0 ok, > 0 recoverable failure.
  std::function<int(double t, const double* y, double* corr)> project;
};

struct Settings {
  double rtol = 1e-6, atol = 1e-9;
  long max_steps = 500;
  double min_step = 0, max_step = 0;  ///< 0: none
  double stop_time = 0;               ///< never integrate past this (CVodeSetStopTime)
};

struct Counters {
  long steps = 0, rhs_evals = 0, jac_evals = 0, err_test_fails = 0, conv_fails = 0, projections = 0;
};

class Solver {
 public:
  enum class Flag { Success, Root, Failure };
  /// Throws std::runtime_error if CVODE cannot be set up.
  Solver(const Problem& problem, const Settings& settings, double t0, const double* y0);
  ~Solver();
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  /// Integrates toward tout (CV_NORMAL); on return t and y hold the time and
  /// state reached (tout, a root, or the failure time).
  Flag advance(double tout, double& t, double* y);
  /// After Flag::Root: dirs[i] = +1 (g_i rising), -1 (falling), 0 (no root); num_roots entries.
  void rootInfo(int* dirs) const;
  /// Restarts at (t, y) after a root (order 1, new step size), keeping settings and roots.
  void reinit(double t, const double* y);
  /// Totals over all segments since construction.
  Counters counters() const;
  /// Text of the last failure (flag name and CVODE's message).
  const std::string& lastError() const;

  struct Impl;  ///< SUNDIALS objects (opaque; public only for the C callbacks)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace handsim::cvode
