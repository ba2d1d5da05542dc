// graspd: the grasp-evaluation server. See graspd --help and server/service/server_config.h.
//
// Exit codes: 0 after a clean shutdown (SIGTERM or SIGINT), 2 for a bad configuration, 3 when
// the listen address cannot be bound.
#include <pthread.h>
#include <signal.h>

#include <cstdio>
#include <iostream>
#include <thread>

#include "server/service/logging.h"
#include "server/service/server.h"

namespace {

graspd::service::LogLevel ParseLevel(const std::string& name) {
  using graspd::service::LogLevel;
  if (name == "debug") return LogLevel::kDebug;
  if (name == "warning") return LogLevel::kWarning;
  if (name == "error") return LogLevel::kError;
  return LogLevel::kInfo;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace graspd::service;
  // Block the shutdown signals in every thread; one thread waits for them with sigwait, so no
  // work happens inside a signal handler.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  std::string help;
  absl::StatusOr<ServerConfig> config = ParseServerConfig(argc, argv, &help);
  if (!config.ok()) {
    if (config.status().code() == absl::StatusCode::kCancelled) {
      std::cout << help;
      return 0;
    }
    std::cerr << "graspd: " << config.status().message() << "\n";
    return 2;
  }
  SetLogLevel(ParseLevel(config->log_level));

  absl::StatusOr<std::unique_ptr<GraspdServer>> server = GraspdServer::Start(*config);
  if (!server.ok()) {
    std::cerr << "graspd: " << server.status().message() << "\n";
    return server.status().code() == absl::StatusCode::kFailedPrecondition ? 3 : 2;
  }
  // The one line a parent process (graspctl, tests) waits for.
  std::printf("graspd listening on %s\n", (*server)->address().c_str());
  std::fflush(stdout);

  std::thread waiter([&] {
    int signal_number = 0;
    sigwait(&signals, &signal_number);
    Log(LogLevel::kInfo, "signal", {{"signal", static_cast<long long>(signal_number)}});
    (*server)->BeginShutdown();
  });
  (*server)->Wait();
  // Wait() returned because of the signal; the waiter thread has finished its work.
  waiter.join();
  Log(LogLevel::kInfo, "stopped");
  return 0;
}
