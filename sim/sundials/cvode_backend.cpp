#include "sim/sundials/cvode_backend.h"

#include <cvode/cvode.h>
#include <cvode/cvode_proj.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cstdlib>
#include <stdexcept>

namespace handsim::cvode {

struct Solver::Impl {
  Problem problem;
  Settings settings;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* mem = nullptr;
  Counters done;  // totals of finished segments (CVodeReInit resets CVODE's counters)
  std::string cvode_msg, error;

  ~Impl() {
    if (mem) CVodeFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }

  static void check(int flag, const char* what) {
    if (flag < 0) throw std::runtime_error(std::string("CVODE setup: ") + what + " returned " + std::to_string(flag));
  }

  void configure() {
    check(CVodeSStolerances(mem, settings.rtol, settings.atol), "CVodeSStolerances");
    check(CVodeSetMaxNumSteps(mem, settings.max_steps), "CVodeSetMaxNumSteps");
    if (settings.min_step > 0) check(CVodeSetMinStep(mem, settings.min_step), "CVodeSetMinStep");
    if (settings.max_step > 0) check(CVodeSetMaxStep(mem, settings.max_step), "CVodeSetMaxStep");
    if (settings.stop_time > 0) check(CVodeSetStopTime(mem, settings.stop_time), "CVodeSetStopTime");
  }

  Counters segment() const {
    long nst = 0, nfe = 0, nfeLS = 0, nje = 0, netf = 0, ncfn = 0, npe = 0;
    CVodeGetNumSteps(mem, &nst);
    CVodeGetNumRhsEvals(mem, &nfe);
    CVodeGetNumLinRhsEvals(mem, &nfeLS);
    CVodeGetNumJacEvals(mem, &nje);
    CVodeGetNumErrTestFails(mem, &netf);
    CVodeGetNumNonlinSolvConvFails(mem, &ncfn);
    if (problem.project) CVodeGetNumProjEvals(mem, &npe);
    return Counters{nst, nfe + nfeLS, nje, netf, ncfn, npe};
  }
};

namespace {

int rhsFn(realtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* impl = static_cast<Solver::Impl*>(user);
  return impl->problem.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
}

int rootFn(realtype t, N_Vector y, realtype* g, void* user) {
  auto* impl = static_cast<Solver::Impl*>(user);
  return impl->problem.roots(t, N_VGetArrayPointer(y), g);
}

int projFn(realtype t, N_Vector y, N_Vector corr, realtype, N_Vector, void* user) {
  auto* impl = static_cast<Solver::Impl*>(user);
  return impl->problem.project(t, N_VGetArrayPointer(y), N_VGetArrayPointer(corr));
}

void errFn(int, const char* module, const char* function, char* msg, void* user) {
  static_cast<Solver::Impl*>(user)->cvode_msg = std::string(module) + "::" + function + ": " + msg;
}

}  // namespace

Solver::Solver(const Problem& problem, const Settings& settings, double t0, const double* y0)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.problem = problem;
  m.settings = settings;
  Impl::check(SUNContext_Create(nullptr, &m.ctx), "SUNContext_Create");
  m.y = N_VNew_Serial(problem.n, m.ctx);
  if (!m.y) throw std::runtime_error("CVODE setup: N_VNew_Serial failed");
  double* py = N_VGetArrayPointer(m.y);
  for (int i = 0; i < problem.n; ++i) py[i] = y0[i];
  // BDF with the default Newton iteration
  m.mem = CVodeCreate(CV_BDF, m.ctx);
  if (!m.mem) throw std::runtime_error("CVODE setup: CVodeCreate failed");
  Impl::check(CVodeInit(m.mem, rhsFn, t0, m.y), "CVodeInit");
  Impl::check(CVodeSetUserData(m.mem, &m), "CVodeSetUserData");
  Impl::check(CVodeSetErrHandlerFn(m.mem, errFn, &m), "CVodeSetErrHandlerFn");
  // dense direct solver; no Jacobian function: CVODE's difference quotients
  m.A = SUNDenseMatrix(problem.n, problem.n, m.ctx);
  m.LS = SUNLinSol_Dense(m.y, m.A, m.ctx);
  Impl::check(CVodeSetLinearSolver(m.mem, m.LS, m.A), "CVodeSetLinearSolver");
  m.configure();
  if (problem.num_roots > 0) Impl::check(CVodeRootInit(m.mem, problem.num_roots, rootFn), "CVodeRootInit");
  if (problem.project) {
    Impl::check(CVodeSetProjFn(m.mem, projFn), "CVodeSetProjFn");
    Impl::check(CVodeSetProjErrEst(m.mem, SUNFALSE), "CVodeSetProjErrEst");
  }
}

Solver::~Solver() = default;

Solver::Flag Solver::advance(double tout, double& t, double* y) {
  Impl& m = *impl_;
  const int flag = CVode(m.mem, tout, m.y, &t, CV_NORMAL);
  const double* py = N_VGetArrayPointer(m.y);
  for (int i = 0; i < m.problem.n; ++i) y[i] = py[i];
  if (flag < 0) {
    CVodeGetCurrentTime(m.mem, &t);
    // CVodeGetReturnFlagName mallocs its result: the caller frees it
    char* name = CVodeGetReturnFlagName(flag);
    m.error = name ? name : "unknown CVODE flag " + std::to_string(flag);
    std::free(name);
    if (!m.cvode_msg.empty()) m.error += " (" + m.cvode_msg + ")";
    return Flag::Failure;
  }
  return flag == CV_ROOT_RETURN ? Flag::Root : Flag::Success;
}

void Solver::rootInfo(int* dirs) const { CVodeGetRootInfo(impl_->mem, dirs); }

void Solver::reinit(double t, const double* y) {
  Impl& m = *impl_;
  const Counters seg = m.segment();
  m.done.steps += seg.steps;
  m.done.rhs_evals += seg.rhs_evals;
  m.done.jac_evals += seg.jac_evals;
  m.done.err_test_fails += seg.err_test_fails;
  m.done.conv_fails += seg.conv_fails;
  m.done.projections += seg.projections;
  double* py = N_VGetArrayPointer(m.y);
  for (int i = 0; i < m.problem.n; ++i) py[i] = y[i];
  Impl::check(CVodeReInit(m.mem, t, m.y), "CVodeReInit");
  m.configure();
}

Counters Solver::counters() const {
  const Counters seg = impl_->segment();
  const Counters& d = impl_->done;
  return Counters{d.steps + seg.steps, d.rhs_evals + seg.rhs_evals, d.jac_evals + seg.jac_evals,
                  d.err_test_fails + seg.err_test_fails, d.conv_fails + seg.conv_fails,
                  d.projections + seg.projections};
}

const std::string& Solver::lastError() const { return impl_->error; }

}  // namespace handsim::cvode
