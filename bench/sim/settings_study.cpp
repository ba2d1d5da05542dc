// graspd/bench/sim/settings_study.cpp: the measurement behind SolverSettings' defaults
// (server/sim/sim_settings.h). Runs a fixed set of grasp trials under several solver settings
// and prints, per setting, how often the outcome agrees with a fine reference (1 kHz, 100
// iterations), the slip error against it, and the CPU time per trial and per step.
// Usage: sim_settings_study [quick]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "server/geometry/primitive_object.h"
#include "server/sim/power_grasp.h"
#include "server/sim/trial.h"

namespace {

using namespace graspd;

double CpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Case {
  std::string name;
  geometry::Primitive shape;
  double mass_kg;
  double mu;
  std::string protocol;
};

struct Setting {
  std::string name;
  sim::SolverSettings solver;
};

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::string(argv[1]) == "quick";
  const auto hand = sim::SimHand::Create(hand::BarrettHandModel::Builtin());
  const geometry::Cylinder cylinder{0.035, 0.12};
  std::vector<Case> cases = {
      {"cyl mu0.05 shake", cylinder, 0.3, 0.05, "shake"},
      {"cyl mu0.1 shake", cylinder, 0.3, 0.1, "shake"},
      {"cyl mu0.5 shake", cylinder, 0.3, 0.5, "shake"},
      {"cyl mu0.5 3kg lift", cylinder, 3.0, 0.5, "lift"},
      {"cyl mu0.5 8kg lift", cylinder, 8.0, 0.5, "lift"},
      {"cyl mu0.5 12kg lift", cylinder, 12.0, 0.5, "lift"},
      {"sphere40 mu0.5 shake", geometry::Sphere{0.04}, 0.2, 0.5, "shake"},
      {"box mu0.5 gravity6", geometry::Box{Eigen::Vector3d(0.05, 0.07, 0.12)}, 0.3, 0.5,
       "gravity6"},
      {"capsule mu0.3 tug", geometry::Capsule{0.025, 0.08}, 0.2, 0.3, "tug"},
  };
  if (quick) cases = {cases[0], cases[4], cases[6]};

  std::vector<Setting> settings;
  auto add = [&](const char* name, double dt, int iterations) {
    sim::SolverSettings s;
    s.time_step_s = dt;
    s.solver_iterations = iterations;
    settings.push_back({name, s});
  };
  add("reference 1kHz x100", 1e-3, 100);
  if (quick) {
    add("240Hz x20", 1.0 / 240, 20);
  } else {
    add("240Hz x8", 1.0 / 240, 8);
    add("240Hz x12", 1.0 / 240, 12);
    add("240Hz x20", 1.0 / 240, 20);
    add("240Hz x30", 1.0 / 240, 30);
    add("1kHz x8", 1e-3, 8);
    add("1kHz x20", 1e-3, 20);
  }

  std::vector<std::vector<sim::TrialResult>> results(settings.size());
  std::vector<double> cpu(settings.size(), 0.0);
  std::vector<long> steps(settings.size(), 0);
  for (std::size_t s = 0; s < settings.size(); ++s) {
    for (const Case& c : cases) {
      const auto model = geometry::PrimitiveObject::Create(c.shape);
      sim::SimObjectOptions options;
      options.mass_kg = c.mass_kg;
      sim::TrialRequest r;
      r.hand = hand;
      r.object = sim::SimObject::Create(model, options);
      r.grasp = sim::CentredPowerGrasp(hand->articulation(), *model);
      r.protocol = sim::ProtocolPreset(c.protocol);
      r.object_friction = c.mu;
      r.solver = settings[s].solver;
      r.compute_quality = false;

      const double t0 = CpuSeconds();
      results[s].push_back(sim::RunTrial(r));
      cpu[s] += CpuSeconds() - t0;
      steps[s] += results[s].back().steps;
    }
  }
  std::printf("%-22s %6s %9s %9s %10s %9s\n", "setting", "agree", "slip err", "max err", "ms/trial",
              "us/step");
  for (std::size_t s = 0; s < settings.size(); ++s) {
    int agree = 0;
    double err = 0.0, worst = 0.0;
    for (std::size_t c = 0; c < cases.size(); ++c) {
      const sim::TrialResult& a = results[s][c];
      const sim::TrialResult& ref = results[0][c];
      if (a.outcome == ref.outcome) ++agree;
      const double e = std::abs(a.metrics.slip_distance_m - ref.metrics.slip_distance_m);
      err += e;
      worst = std::max(worst, e);
    }
    std::printf("%-22s %3d/%-2zu %7.2fmm %7.2fmm %10.1f %9.1f\n", settings[s].name.c_str(), agree,
                cases.size(), 1e3 * err / cases.size(), 1e3 * worst, 1e3 * cpu[s] / cases.size(),
                1e6 * cpu[s] / steps[s]);
  }
  std::printf("\noutcomes (slip mm):\n%-22s", "case");
  for (const Setting& s : settings)
    std::printf(" %20.20s", s.name.c_str());
  std::printf("\n");
  for (std::size_t c = 0; c < cases.size(); ++c) {
    std::printf("%-22s", cases[c].name.c_str());
    for (std::size_t s = 0; s < settings.size(); ++s) {
      const sim::TrialResult& r = results[s][c];
      std::printf(" %12.12s %7.2f", std::string(sim::OutcomeName(r.outcome)).c_str(),
                  1e3 * r.metrics.slip_distance_m);
    }
    std::printf("\n");
  }
  return 0;
}
