// Tests of client/local_server.h with fake_graspd, a stand-in that keeps graspd's start-up
// contract and can misbehave on request.
#include "client/local_server.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <cstdlib>

#include "client/channel.h"
#include "client/health_check.h"
#include "tests/client/test_support.h"

namespace graspd::client {
namespace {

LocalServerOptions Options(std::vector<std::string> extra = {}) {
  LocalServerOptions options;
  options.binary = FAKE_GRASPD;
  options.extra_args = std::move(extra);
  options.start_timeout_s = 20.0;
  return options;
}

void ExpectStartFails(LocalServerOptions options, const std::vector<std::string>& needles) {
  try {
    LocalServer server(std::move(options));
    ADD_FAILURE() << "started";
  } catch (const CommandError& e) {
    EXPECT_EQ(e.exit_code(), kExitLocalServer);
    for (const std::string& needle : needles) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
          << "message: " << e.what() << "\nexpected: " << needle;
    }
  }
}

// It starts, reads the port from the listening line, serves health, and stops on SIGTERM.
TEST(LocalServer, StartsServesAndStops) {
  LocalServer server(Options());
  ASSERT_EQ(server.address().rfind("127.0.0.1:", 0), 0u) << server.address();
  EXPECT_NE(server.address(), "127.0.0.1:0");
  auto channel = MakeChannel(ChannelTarget{server.address(), {}, ""}, TlsFiles{});
  EXPECT_TRUE(CheckHealth(channel, CallOptions{5.0, ""}).ok());
  const pid_t pid = server.pid();
  const std::string log = server.log_path();
  int status = server.Stop();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  EXPECT_NE(kill(pid, 0), 0);                  // reaped
  EXPECT_FALSE(std::filesystem::exists(log));  // a clean stop removes the temporary log
  EXPECT_EQ(server.Stop(), status);            // idempotent
}

// Two local servers get two different free ports.
TEST(LocalServer, EachGetsItsOwnPort) {
  LocalServer a(Options());
  LocalServer b(Options());
  EXPECT_NE(a.address(), b.address());
}

// A graspd that exits at once is reported with its exit code and the end of its log.
TEST(LocalServer, ReportsAServerThatExits) {
  ExpectStartFails(Options({"--fake-exit-at-start"}),
                   {"exited before listening", "exit code 3", "config error: exiting as asked"});
}

// A graspd that never prints the listening line times out, naming the line it waited for.
TEST(LocalServer, TimesOutWithoutTheListeningLine) {
  LocalServerOptions options = Options({"--fake-never-listen"});
  options.start_timeout_s = 1.0;
  ExpectStartFails(options, {"did not print 'graspd listening on HOST:PORT'"});
}

// A graspd that ignores SIGTERM is killed after the grace period.
TEST(LocalServer, KillsAServerThatIgnoresSigterm) {
  LocalServerOptions options = Options({"--fake-ignore-sigterm"});
  options.stop_grace_s = 0.3;
  LocalServer server(options);
  int status = server.Stop();
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << status;
}

// An explicit log file receives graspd's stderr and is kept.
TEST(LocalServer, WritesTheLogWhereAsked) {
  testing::TempDir dir;
  LocalServerOptions options = Options();
  options.log_path = dir.File("graspd.log");
  { LocalServer server(options); }
  const std::string log = testing::ReadText(options.log_path);
  EXPECT_NE(log.find("fake_graspd: serving on"), std::string::npos) << log;
  EXPECT_NE(log.find("graspd listening on"), std::string::npos) << log;
  EXPECT_NE(log.find("fake_graspd: stopped"), std::string::npos) << log;
}

// The binary comes from the argument, then $GRASPD_BINARY; a bad one is named.
TEST(LocalServer, FindsTheBinary) {
  EXPECT_EQ(FindGraspdBinary(FAKE_GRASPD), FAKE_GRASPD);
  EXPECT_THROW(FindGraspdBinary("/nonexistent/graspd"), CommandError);
  setenv("GRASPD_BINARY", FAKE_GRASPD, 1);
  EXPECT_EQ(FindGraspdBinary(""), FAKE_GRASPD);
  setenv("GRASPD_BINARY", "/nonexistent/graspd", 1);
  try {
    FindGraspdBinary("");
    ADD_FAILURE() << "no error";
  } catch (const CommandError& e) {
    EXPECT_NE(std::string(e.what()).find("GRASPD_BINARY='/nonexistent/graspd'"), std::string::npos);
  }
  unsetenv("GRASPD_BINARY");
}

}  // namespace
}  // namespace graspd::client
