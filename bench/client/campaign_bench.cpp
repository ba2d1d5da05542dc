// graspd/bench/client/campaign_bench.cpp: the same campaign on 1 graspd vs 2 graspd (each with
// one worker), run by the graspctl executable with --server A or --server A,B and four jobs; the
// ratio of wall times is the scaling round_robin buys (ideal 2x when two cores are free).
// The runs alternate (1, 2, 1, 2, ...) and are compared by their medians.
// A driver printing a table; `--benchmark_min_time=X` with X < 0.1 (the CTest smoke run) or
// --smoke runs a 6-item campaign once per setup.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "client/local_server.h"

namespace {

using Clock = std::chrono::steady_clock;

std::string Campaign(int poses) {
  return "campaign: scale_bench\nseed: 11\nmode: physics\nobjects:\n"
         "  - {name: ball, sphere: {radius_m: 0.035}, mass_kg: 0.2}\n"
         "  - {name: block, box: {size_m: [0.05, 0.07, 0.09]}, mass_kg: 0.3}\n"
         "  - {name: can, cylinder: {radius_m: 0.033, height_m: 0.12}, mass_kg: 0.35}\n"
         "poses: {count: " +
         std::to_string(poses) +
         ", seed: 3, x_m: [-0.005, 0.005], y_m: [-0.005, 0.005]}\n"
         "styles:\n  - {plugin: graspd.style.three_point, max_candidates: 2}\n"
         "  - {plugin: graspd.style.base_plane, max_candidates: 2}\n"
         "friction: [0.8]\nprotocol:\n  lift: {lift_height_m: 0.1, hold_s: 1.0}\n";
}

// Runs graspctl to completion with a fresh database; returns the wall time.
double RunCampaign(const std::filesystem::path& dir, const std::string& servers) {
  const std::string db = (dir / "bench.sqlite").string();
  std::filesystem::remove(db);
  std::vector<std::string> argv = {GRASPCTL,
                                   "campaign",
                                   (dir / "campaign.yaml").string(),
                                   "--server",
                                   servers,
                                   "--jobs",
                                   "4",
                                   "--db",
                                   db,
                                   "--no-summary",
                                   "-q"};
  std::vector<char*> pointers;
  for (std::string& arg : argv)
    pointers.push_back(arg.data());
  pointers.push_back(nullptr);
  const auto start = Clock::now();
  pid_t pid = fork();
  if (pid == 0) {
    execv(pointers[0], pointers.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "graspctl campaign failed (status %d)\n", status);
    std::exit(1);
  }
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  bool smoke = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--smoke") == 0) smoke = true;
    if (std::strncmp(argv[i], "--benchmark_min_time=", 21) == 0 && std::atof(argv[i] + 21) < 0.1)
      smoke = true;
  }
  const int poses = smoke ? 1 : 6;
  const int reps = smoke ? 1 : 5;
  const int items = 3 * poses * 2;

  std::string pattern = (std::filesystem::temp_directory_path() / "campaign-bench-XXXXXX").string();
  const std::filesystem::path dir = mkdtemp(pattern.data());
  std::ofstream(dir / "campaign.yaml") << Campaign(poses);

  graspd::client::LocalServerOptions options;
  options.binary = GRASPD_BINARY;
  options.extra_args = {"--workers", "1", "--plugin-dir", PLUGIN_DIR};
  graspd::client::LocalServer a(options), b(options);
  RunCampaign(dir, a.address() + "," + b.address());  // warm both servers
  std::vector<double> one, two;
  for (int r = 0; r < reps; ++r) {
    one.push_back(RunCampaign(dir, a.address()));
    two.push_back(RunCampaign(dir, a.address() + "," + b.address()));
  }
  std::filesystem::remove_all(dir);

  const double t1 = Median(one), t2 = Median(two);
  std::printf("graspd campaign benchmark (%s; %u hardware threads; %d items, --jobs 4)\n",
              smoke ? "smoke" : "full", std::thread::hardware_concurrency(), items);
  std::printf("%-44s %12s %12s %10s\n", "measure", "1 server", "2 servers", "speed-up");
  std::printf("%-44s %11.2fs %11.2fs %9.3fx  (ideal: min(2, free cores))\n",
              "campaign wall time, 1 worker per server", t1, t2, t1 / t2);
  return 0;
}
