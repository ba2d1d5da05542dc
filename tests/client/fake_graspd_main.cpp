// fake_graspd: a stand-in for the graspd executable in client tests. It speaks graspd's
// start-up contract (`--listen 127.0.0.1:0`, one line `graspd listening on 127.0.0.1:PORT` on
// stdout, health SERVING, SIGTERM ends it) around the in-process FakeGraspService.
// Extra flags make it misbehave for LocalServer's error paths:
//   --fake-exit-at-start  --fake-never-listen  --fake-ignore-sigterm  --fake-delay-ms N
//   --fake-unavailable-first N  --fake-token T  --fake-invalid-object NAME
#include <signal.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "tests/client/fake_grasp_service.h"

int main(int argc, char** argv) {
  using graspd::client::testing::FakeBehaviour;
  using graspd::client::testing::FakeServer;
  FakeBehaviour behaviour;
  bool exit_at_start = false, never_listen = false, ignore_sigterm = false;
  for (int i = 1; i < argc; ++i) {
    std::string flag = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "fake_graspd: %s needs a value\n", flag.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (flag == "--listen") {
      next();  // always 127.0.0.1:0
    } else if (flag == "--fake-exit-at-start") {
      exit_at_start = true;
    } else if (flag == "--fake-never-listen") {
      never_listen = true;
    } else if (flag == "--fake-ignore-sigterm") {
      ignore_sigterm = true;
    } else if (flag == "--fake-delay-ms") {
      behaviour.delay_ms_per_candidate = std::stoi(next());
    } else if (flag == "--fake-unavailable-first") {
      behaviour.unavailable_first_calls_per_seed = std::stoi(next());
    } else if (flag == "--fake-token") {
      behaviour.required_token = next();
    } else if (flag == "--fake-invalid-object") {
      behaviour.invalid_objects.insert(next());
    } else {
      std::fprintf(stderr, "fake_graspd: unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  if (exit_at_start) {
    std::fprintf(stderr, "fake_graspd: config error: exiting as asked\n");
    return 3;
  }
  // Signals are taken by sigwait below, so block them before gRPC starts its threads.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  FakeServer server(behaviour);
  std::fprintf(stderr, "fake_graspd: serving on %s\n", server.address().c_str());
  if (!never_listen) {
    std::printf("graspd listening on %s\n", server.address().c_str());
    std::fflush(stdout);
  }
  for (;;) {
    int received = 0;
    sigwait(&signals, &received);
    if (ignore_sigterm) continue;
    break;
  }
  server.Shutdown();
  std::fprintf(stderr, "fake_graspd: stopped\n");
  return 0;
}
