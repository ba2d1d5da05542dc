// graspd/tests/client/graspctl_process.h: graspctl as a child process, for the client tests
// (against the fake graspd) and the integration tests (against the real one).
#pragma once

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "tests/client/test_support.h"

namespace graspd::client::testing {

struct GraspctlResult {
  int exit_code = -1;  // 128 + signal when the child was killed
  std::string out;
  std::string err;
};

// Starts `graspctl` with `args` in `dir`, stdout/stderr to files there. A local server it starts
// is `graspd` (GRASPD_BINARY); GRASPCTL_SERVER is cleared so the caller's shell cannot redirect
// the test to another server.
inline pid_t SpawnGraspctl(const std::string& graspctl, const std::string& graspd,
                           const TempDir& dir, const std::vector<std::string>& args) {
  std::vector<std::string> argv = {graspctl};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> pointers;
  for (std::string& arg : argv)
    pointers.push_back(arg.data());
  pointers.push_back(nullptr);
  const std::string out = dir.File("stdout.txt"), err = dir.File("stderr.txt");
  pid_t pid = fork();
  if (pid == 0) {
    if (chdir(dir.path().c_str()) != 0) _exit(126);
    setenv("GRASPD_BINARY", graspd.c_str(), 1);
    unsetenv("GRASPCTL_SERVER");
    int out_fd = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int err_fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out_fd, STDOUT_FILENO);
    dup2(err_fd, STDERR_FILENO);
    execv(pointers[0], pointers.data());
    _exit(127);
  }
  return pid;
}

// Waits for the child and reads what it printed.
inline GraspctlResult FinishGraspctl(const TempDir& dir, pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  GraspctlResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = ReadText(dir.File("stdout.txt"));
  result.err = ReadText(dir.File("stderr.txt"));
  return result;
}

}  // namespace graspd::client::testing
