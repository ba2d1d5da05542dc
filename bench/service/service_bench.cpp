// graspd/bench/service/service_bench.cpp: what the server costs and what its workers buy.
//
//   1. overhead: one EvaluateGrasps (a cylinder, three_point, 2 lift trials) through a real
//      graspd (1 worker, one call at a time) vs the same planning and trials run in-process with
//      the same library calls (server/service/planning.h, server/sim/trial.h). Target <= 5 %.
//      The two are interleaved rep by rep and compared by their medians (and fastest reps), so
//      a machine busy with other work slows both alike.
//   2. workers: trials per second of graspd --workers 1 vs --workers 2 with four calls in
//      flight, as a ratio (ideal: the number of free cores, at most 2 here).
// A driver printing a table, not Google Benchmark: each figure is a ratio of two measurements
// made in this run. `--benchmark_min_time=X` with X < 0.1 (the CTest smoke run) or --smoke runs
// one rep of each and prints the same table.
#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "client/local_server.h"
#include "graspd/v1/grasp_service.grpc.pb.h"
#include "server/plugin/registry.h"
#include "server/service/evaluation.h"
#include "server/service/hand_models.h"
#include "server/service/planning.h"
#include "server/sim/sim_object.h"

namespace {

namespace v1 = graspd::v1;
namespace service = graspd::service;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

v1::EvaluateGraspsRequest LiftRequest(std::uint64_t seed) {
  v1::EvaluateGraspsRequest request;
  auto* cylinder = request.mutable_object()->mutable_primitive()->mutable_cylinder();
  cylinder->set_radius_m(0.035);
  cylinder->set_height_m(0.15);
  request.mutable_object()->set_mass_kg(0.3);
  auto* style = request.add_styles();
  style->set_plugin("graspd.style.three_point");
  style->set_max_candidates(2);
  request.mutable_protocol()->mutable_lift();
  request.set_seed(seed);
  return request;
}

// Through the server: the whole stream read; returns the number of outcomes.
int EvaluateRemote(v1::GraspService::Stub& stub, const v1::EvaluateGraspsRequest& request) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::minutes(5));
  auto reader = stub.EvaluateGrasps(&context, request);
  v1::EvaluateGraspsEvent event;
  int outcomes = 0;
  while (reader->Read(&event))
    outcomes += event.has_outcome();
  const grpc::Status status = reader->Finish();
  if (!status.ok()) {
    std::fprintf(stderr, "EvaluateGrasps failed: %s\n", status.error_message().c_str());
    std::exit(1);
  }
  return outcomes;
}

// The same work in-process, with the calls GraspServiceImpl::RunEvaluation makes.
class InProcess {
 public:
  explicit InProcess(const std::string& plugin_dir) {
    for (const auto& error : registry_.LoadDirectory(plugin_dir)) {
      std::fprintf(stderr, "plugin refused: %s\n", error.message.c_str());
    }
  }
  int Evaluate(const v1::EvaluateGraspsRequest& request) {
    auto styles = service::PrepareStyles(request.styles(), registry_);
    auto settings = service::PrepareEvaluation(request);
    auto model = hands_.Find(request.hand_preset());
    auto object = service::BuildObject(request.object(), {}, "object");
    if (!styles.ok() || !settings.ok() || !model.ok() || !object.ok()) {
      std::fprintf(stderr, "in-process setup failed\n");
      std::exit(1);
    }
    graspd::sim::SimObjectOptions options;
    options.mass_kg = object->mass_kg;
    auto sim_object = graspd::sim::SimObject::Create(object->model, options);
    auto sim_hand = sim_hands_.Get(**model);
    int outcomes = 0;
    for (std::size_t i = 0; i < styles->size(); ++i) {
      auto run = service::RunStyle((*styles)[i], *object, **model, settings->friction,
                                   request.seed() + 7919 * i, nullptr);
      if (!run.ok()) std::exit(1);
      for (std::size_t k = 0; k < run->candidates.size(); ++k) {
        graspd::sim::TrialRequest trial;
        trial.hand = sim_hand;
        trial.object = sim_object;
        trial.grasp = service::GraspPoseOf(run->candidates[k]);
        trial.protocol = settings->protocol;
        trial.X_WO = settings->X_WO;
        trial.object_friction = settings->friction;
        trial.hand_friction = 1.0;
        trial.solver.time_step_s = settings->time_step_s;
        trial.trajectory = settings->trajectory;
        trial.seed = request.seed() + k;
        const graspd::sim::TrialResult result = graspd::sim::RunTrial(trial);
        outcomes += result.outcome != graspd::sim::Outcome::kCancelled;
      }
    }
    return outcomes;
  }

 private:
  graspd::plugin::PluginRegistry registry_;
  service::HandModels hands_;
  service::SimHands sim_hands_;
};

std::unique_ptr<graspd::client::LocalServer> StartGraspd(int workers) {
  graspd::client::LocalServerOptions options;
  options.binary = GRASPD_BINARY;
  options.extra_args = {"--workers", std::to_string(workers), "--plugin-dir", PLUGIN_DIR};
  return std::make_unique<graspd::client::LocalServer>(options);
}

std::unique_ptr<v1::GraspService::Stub> Connect(const std::string& address) {
  return v1::GraspService::NewStub(
      grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
}

// Trials per second with `in_flight` calls at once, `calls` in all.
double Throughput(int workers, int in_flight, int calls) {
  auto server = StartGraspd(workers);
  auto stub = Connect(server->address());
  EvaluateRemote(*stub, LiftRequest(1));  // warm: hand model, plugins, connection
  std::atomic<int> next{0}, trials{0};
  const auto start = Clock::now();
  std::vector<std::thread> threads;
  for (int t = 0; t < in_flight; ++t) {
    threads.emplace_back([&] {
      for (int i = next++; i < calls; i = next++)
        trials += EvaluateRemote(*stub, LiftRequest(100 + static_cast<std::uint64_t>(i)));
    });
  }
  for (auto& thread : threads)
    thread.join();
  return trials / Seconds(start);
}

}  // namespace

int main(int argc, char** argv) {
  bool smoke = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--smoke") == 0) smoke = true;
    if (std::strncmp(argv[i], "--benchmark_min_time=", 21) == 0 && std::atof(argv[i] + 21) < 0.1)
      smoke = true;
  }
  const int reps = smoke ? 1 : 25;
  const int throughput_calls = smoke ? 2 : 16;

  // 1. Overhead of the server on one evaluation.
  InProcess local(PLUGIN_DIR);
  auto server = StartGraspd(1);
  auto stub = Connect(server->address());
  const auto request = LiftRequest(42);
  int trials_remote = EvaluateRemote(*stub, request);  // warm both paths
  int trials_local = local.Evaluate(request);
  if (trials_remote != trials_local) {
    std::fprintf(stderr, "server and in-process disagree: %d vs %d trials\n", trials_remote,
                 trials_local);
    return 1;
  }
  std::vector<double> remote_s, local_s;
  for (int r = 0; r < reps; ++r) {
    auto start = Clock::now();
    local.Evaluate(request);
    local_s.push_back(Seconds(start));
    start = Clock::now();
    EvaluateRemote(*stub, request);
    remote_s.push_back(Seconds(start));
  }
  server.reset();
  const double local_median = Median(local_s), remote_median = Median(remote_s);
  const double overhead = remote_median / local_median - 1.0;
  // The fastest rep of each: the least disturbed by other work on a shared machine.
  const double local_min = *std::min_element(local_s.begin(), local_s.end());
  const double remote_min = *std::min_element(remote_s.begin(), remote_s.end());

  // 2. Worker scaling.
  const double one = Throughput(1, 4, throughput_calls);
  const double two = Throughput(2, 4, throughput_calls);

  std::printf("graspd service benchmark (%s; %u hardware threads)\n", smoke ? "smoke" : "full",
              std::thread::hardware_concurrency());
  std::printf("%-52s %12s %12s %10s\n", "measure", "baseline", "measured", "ratio");
  std::printf("%-52s %10.2fms %10.2fms %9.3fx  (overhead %+.1f %%, target <= 5 %%)\n",
              "EvaluateGrasps, 2 lift trials: in-process vs graspd", local_median * 1e3,
              remote_median * 1e3, remote_median / local_median, overhead * 100.0);
  std::printf("%-52s %10.2fms %10.2fms %9.3fx  (fastest of %d reps each)\n",
              "  the same, fastest rep", local_min * 1e3, remote_min * 1e3, remote_min / local_min,
              reps);
  std::printf("%-52s %8.1f t/s %8.1f t/s %9.3fx  (ideal: min(2, free cores))\n",
              "lift trials/s, 4 calls in flight: 1 vs 2 workers", one, two, two / one);
  return 0;
}
