// Work-precision of handsim's integrators on the planar finger
// pressed into a wall (bench/wall_scenario.h), Ke = 1e3, 1e5, 1e7 N/m.
//
// Per (Ke, integrator, accuracy):
//  - a timing run (2 s, samples every 10 ms): CPU and wall time of simulate(),
//    integrator statistics, trajectory error max_k |q(t_k) - q_ref(t_k)| and
//    final-state error |q(2 s) - q_ref(2 s)| (rad, max over the joints);
//  - a peak run, the same settings in two segments: to the start of the impact
//    window (coarse samples), then through the window sampled every
//    kPeakSample_s, where PeakTracker finds the peak contact force (parabolic
//    refinement, onset limit). The restart at the window start is the only
//    difference to the timing run.
// The reference is the same pair of runs at accuracy 1e-12 (RK-Merson, or
// CVODE where RK-Merson exceeds its step budget: the CSV says which).
//
// Usage: handsim_work_precision OUT_DIR [--quick]
// Writes OUT_DIR/work_precision.csv and OUT_DIR/reference.csv (the reference
// trajectory samples and peak, read by the MuJoCo peer).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bench/wall_scenario.h"
#include "contact/contact_force.h"
#include "sim/integrators.h"
#include "control/computed_torque.h"
#include "model/urdf_loader.h"

namespace {

using namespace handsim;
using namespace handsim_bench;

constexpr double kReferenceAccuracy = 1e-12;
constexpr double kPeakSample_s = 5e-7;
constexpr double kWindowBefore_s = 3e-3, kWindowAfter_s = 6e-3;
constexpr double kOnsetScanSample_s = 1e-4;
constexpr long kReferenceMaxSteps = 3000000;
constexpr double kRepeatBelowCpu_s = 0.3;  // repeat a timing run (min of 3) when it is this fast

struct Scenario {
  std::unique_ptr<HandModel> model;
  std::unique_ptr<ContactModel> contact;
  SimTK::State state;
};

std::unique_ptr<Scenario> build(const HandDescription& desc, double Ke) {
  auto sc = std::make_unique<Scenario>();
  sc->model = std::make_unique<HandModel>(desc, ModelOptions{});
  ContactMaterial m;
  m.stiffness_N_per_m = Ke;
  m.damping_N_s_per_m = kBe_N_s_per_m;
  ContactOptions co;
  co.law.clamp_nonnegative = false;  // the paper's law
  co.friction = false;
  sc->contact = std::make_unique<ContactModel>(
      *sc->model, std::vector<ContactObjectSpec>{makeWall("wall", SimTK::Vec3(wallX_m(), 0, 0), SimTK::UnitVec3(-1, 0, 0), m)},
      std::vector<ContactPointSpec>{fingertipPoint("tip")}, co);
  SimTK::Vector q0(2), qf(2);
  for (int i = 0; i < 2; ++i) {
    q0[i] = kQ0_rad[i];
    qf[i] = kQf_rad[i];
  }
  addJointComputedTorque(*sc->model, makeJointExponential(q0, qf, kRefTimeConstant_s),
                         uniformGains(2, kOmegaN_rad_per_s, kZeta));
  sc->model->finalize();
  sc->state = sc->model->makeState();
  setActuatedQ(*sc->model, sc->state, q0);
  return sc;
}

SimulationOptions options(const std::string& integrator, double accuracy, double t_final, double dt, const Scenario& sc) {
  SimulationOptions o;
  o.integrator = integratorFromName(integrator);
  o.accuracy = accuracy;
  o.t_final_s = t_final;
  o.sample_dt_s = dt;
  o.events = sc.contact->eventFunctions();
  return o;
}

struct Timing {
  SimulationResult res;
  double cpu_s = 0, wall_s = 0;
  std::vector<double> q1, q2;  // at the trajectory samples
  double onset_s = -1;         // first scan sample in contact (scan runs only)
};

// 2 s with samples every `dt`; trajectory kept at every kTrajectorySample_s.
Timing timingRun(const HandDescription& desc, double Ke, const std::string& integ, double acc, double dt,
                 long max_steps = 20000000) {
  auto sc = build(desc, Ke);
  Timing t;
  SimulationOptions o = options(integ, acc, kDuration_s, dt, *sc);
  o.max_steps = max_steps;
  const long every = std::lround(kTrajectorySample_s / dt);
  long k = 0;
  const double wall_x = wallX_m();
  auto cb = [&](const SimTK::State& s) {
    if (k++ % every == 0) {
      t.q1.push_back(s.getQ()[0]);
      t.q2.push_back(s.getQ()[1]);
    }
    if (t.onset_s < 0 && dt < kTrajectorySample_s) {
      const double x = stationLocationInWorld(*sc->model, s, "tip", SimTK::Vec3(0))[0];
      if (x > wall_x) t.onset_s = s.getTime();
    }
  };
  const double c0 = processCpuTime_s(), w0 = wallClock_s();
  t.res = simulate(*sc->model, sc->state, o, cb);
  t.cpu_s = processCpuTime_s() - c0;
  t.wall_s = wallClock_s() - w0;
  return t;
}

struct Peak {
  SimulationResult res;
  double peak_N = 0, t_peak_s = 0;
  long onsets = 0;
};

Peak peakRun(const HandDescription& desc, double Ke, const std::string& integ, double acc, double window0,
             double window1, long max_steps = 20000000) {
  auto sc = build(desc, Ke);
  Peak p;
  PeakTracker tracker(Ke);
  SimulationOptions o = options(integ, acc, window0, kTrajectorySample_s, *sc);
  o.max_steps = max_steps;
  p.res = simulate(*sc->model, sc->state, o, [](const SimTK::State&) {});
  if (p.res.status != RunStatus::Ok) return p;
  o.t_final_s = window1;
  o.sample_dt_s = kPeakSample_s;
  const SimulationResult r2 = simulate(*sc->model, sc->state, o, [&](const SimTK::State& s) {
    const ContactReport r = sc->contact->report(s).front();
    tracker.add(s.getTime(), r.penetration_m, r.penetration_rate_m_per_s);
  });
  p.res.stats.steps += r2.stats.steps;
  if (r2.status != RunStatus::Ok) {
    p.res.status = r2.status;
    p.res.reason = r2.reason;
  }
  p.peak_N = tracker.peak_N();
  p.t_peak_s = tracker.samplePeakTime_s();
  p.onsets = tracker.onsets();
  return p;
}

double maxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0;
  const size_t n = std::min(a.size(), b.size());
  for (size_t i = 0; i < n; ++i) e = std::max(e, std::abs(a[i] - b[i]));
  if (a.size() != b.size()) return INFINITY;
  return e;
}

std::string csvSafe(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '\n' || c == '"') c = ';';
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: " << argv[0] << " OUT_DIR [--quick]\n";
    return 2;
  }
  const std::string out_dir = argv[1];
  const bool quick = argc > 2 && std::string(argv[2]) == "--quick";
  const HandDescription desc = loadUrdfFile(std::string(HANDSIM_SOURCE_DIR) + "/model/hands/planar_finger.urdf");
  const std::vector<double> kes = {1e3, 1e5, 1e7};
  const std::vector<std::string> integrators = {"rk-merson", "cpodes", "cvode"};
  std::vector<double> accs;
  for (int e = 3; e <= (quick ? 6 : 9); ++e) accs.push_back(std::pow(10.0, -e));

  std::ofstream ref_csv(out_dir + "/reference.csv");
  ref_csv << "Ke_N_per_m,reference,window0_s,window1_s,peak_N,t_peak_s,k,t_s,q1_rad,q2_rad\n";
  std::ofstream csv(out_dir + "/work_precision.csv");
  csv << "Ke_N_per_m,integrator,accuracy,status,cpu_s,wall_s,repeats,steps,rhs_evals,jac_evals,err_test_fails,"
         "roots,err_traj_rad,err_final_rad,peak_N,peak_ref_N,peak_rel_err,onsets,reference,reason\n";
  csv.precision(6);
  ref_csv.precision(12);

  for (double Ke : kes) {
    // reference: RK-Merson at 1e-12 if it finishes within its step budget, else CVODE
    std::string ref_name = "rk-merson";
    double c0 = processCpuTime_s();
    Timing ref = timingRun(desc, Ke, ref_name, kReferenceAccuracy, kOnsetScanSample_s, kReferenceMaxSteps);
    if (ref.res.status != RunStatus::Ok) {
      std::cerr << "Ke " << Ke << ": rk-merson reference failed (" << ref.res.reason << "), using cvode\n";
      ref_name = "cvode";
      ref = timingRun(desc, Ke, ref_name, kReferenceAccuracy, kOnsetScanSample_s);
    }
    if (ref.res.status != RunStatus::Ok || ref.onset_s < 0) {
      std::cerr << "Ke " << Ke << ": reference failed: " << ref.res.reason << "\n";
      return 1;
    }
    const double w0 = std::max(0.0, ref.onset_s - kWindowBefore_s), w1 = ref.onset_s + kWindowAfter_s;
    const Peak ref_peak = peakRun(desc, Ke, ref_name, kReferenceAccuracy, w0, w1);
    std::cerr << "Ke " << Ke << ": reference " << ref_name << " cpu " << processCpuTime_s() - c0 << " s, onset "
              << ref.onset_s << " s, peak " << ref_peak.peak_N << " N at " << ref_peak.t_peak_s << " s\n";
    for (size_t k = 0; k < ref.q1.size(); ++k)
      ref_csv << Ke << "," << ref_name << "," << w0 << "," << w1 << "," << ref_peak.peak_N << "," << ref_peak.t_peak_s
              << "," << k << "," << k * kTrajectorySample_s << "," << ref.q1[k] << "," << ref.q2[k] << "\n";
    ref_csv.flush();

    for (const std::string& integ : integrators) {
      for (double acc : accs) {
        Timing t = timingRun(desc, Ke, integ, acc, kTrajectorySample_s);
        int repeats = 1;
        while (t.res.status == RunStatus::Ok && t.cpu_s < kRepeatBelowCpu_s && repeats < 3) {
          Timing again = timingRun(desc, Ke, integ, acc, kTrajectorySample_s);
          ++repeats;
          if (again.cpu_s < t.cpu_s) t = again;
        }
        const bool ok = t.res.status == RunStatus::Ok;
        const Peak p = ok ? peakRun(desc, Ke, integ, acc, w0, w1) : Peak{};
        const double err_traj = ok ? std::max(maxAbsDiff(t.q1, ref.q1), maxAbsDiff(t.q2, ref.q2)) : NAN;
        const double err_final = ok ? std::max(std::abs(t.q1.back() - ref.q1.back()), std::abs(t.q2.back() - ref.q2.back())) : NAN;
        const double peak_err = ok && p.res.status == RunStatus::Ok ? std::abs(p.peak_N - ref_peak.peak_N) / ref_peak.peak_N : NAN;
        const auto& st = t.res.stats;
        csv << Ke << "," << integ << "," << acc << "," << (ok ? "ok" : "failed") << "," << t.cpu_s << "," << t.wall_s << ","
            << repeats << "," << st.steps << "," << st.rhs_evaluations << "," << st.jacobian_evaluations << ","
            << st.error_test_failures << "," << st.root_events << "," << err_traj << "," << err_final << "," << p.peak_N
            << "," << ref_peak.peak_N << "," << peak_err << "," << p.onsets << "," << ref_name << ","
            << csvSafe(t.res.reason + (p.res.reason.empty() ? "" : " peak run: " + p.res.reason)) << "\n";
        csv.flush();
        std::cerr << "  " << integ << " " << acc << ": cpu " << t.cpu_s << " s, err " << err_traj << ", peak err "
                  << peak_err << (ok ? "" : " FAILED " + t.res.reason) << "\n";
      }
    }
  }
  return 0;
}
