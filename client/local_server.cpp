#include "client/local_server.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>

#include "client/channel.h"
#include "client/health_check.h"
#include "server/common/strings.h"

namespace graspd::client {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr std::string_view kListeningPrefix = "graspd listening on ";

bool IsExecutable(const fs::path& path) {
  std::error_code error;
  return fs::is_regular_file(path, error) && access(path.c_str(), X_OK) == 0;
}

fs::path SelfDirectory() {
  std::error_code error;
  fs::path self = fs::read_symlink("/proc/self/exe", error);
  return error ? fs::path() : self.parent_path();
}

CommandError ServerError(const std::string& message) {
  return CommandError(kExitLocalServer, message);
}

void WriteAll(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    ssize_t written = write(fd, bytes.data(), bytes.size());
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) return;  // the log is best effort
    bytes.remove_prefix(static_cast<std::size_t>(written));
  }
}

}  // namespace

std::string FindGraspdBinary(const std::string& explicit_path) {
  if (!explicit_path.empty()) {
    if (IsExecutable(explicit_path)) return explicit_path;
    throw ServerError(Cat("--graspd '", explicit_path, "' is not an executable file"));
  }
  if (const char* from_environment = std::getenv("GRASPD_BINARY");
      from_environment && *from_environment) {
    if (IsExecutable(from_environment)) return from_environment;
    throw ServerError(Cat("GRASPD_BINARY='", from_environment, "' is not an executable file"));
  }
  std::vector<fs::path> tried;
  fs::path self = SelfDirectory();
  if (!self.empty()) {
    tried.push_back(self / "graspd");
    // The build tree: build/client/graspctl and build/server/graspd (server/CMakeLists.txt).
    tried.push_back((self / ".." / "server" / "graspd").lexically_normal());
  }
  for (const fs::path& candidate : tried) {
    if (IsExecutable(candidate)) return candidate.string();
  }
  if (const char* path = std::getenv("PATH")) {
    std::string_view list(path);
    while (!list.empty()) {
      auto colon = list.find(':');
      std::string_view entry = list.substr(0, colon);
      if (!entry.empty() && IsExecutable(fs::path(entry) / "graspd")) {
        return (fs::path(entry) / "graspd").string();
      }
      if (colon == std::string_view::npos) break;
      list.remove_prefix(colon + 1);
    }
  }
  std::string places;
  for (const fs::path& candidate : tried)
    places += "\n  " + candidate.string();
  throw ServerError(
      Cat("cannot find the graspd executable to start a local server (give "
          "--server HOST:PORT, --graspd PATH or GRASPD_BINARY); tried:",
          places, "\n  graspd on PATH"));
}

LocalServer::LocalServer(LocalServerOptions options) : options_(std::move(options)) {
  options_.binary = FindGraspdBinary(options_.binary);
  try {
    Start();
  } catch (...) {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, &wait_status_, 0);
      pid_ = -1;
    }
    if (drain_.joinable()) drain_.join();
    if (stdout_fd_ >= 0) close(stdout_fd_);
    if (log_fd_ >= 0) close(log_fd_);
    stdout_fd_ = log_fd_ = -1;
    throw;
  }
}

LocalServer::~LocalServer() {
  Stop();
}

void LocalServer::Start() {
  if (options_.log_path.empty()) {
    const char* temporary = std::getenv("TMPDIR");
    std::string pattern = Cat(temporary && *temporary ? temporary : "/tmp", "/graspctl-graspd-",
                              getpid(), "-XXXXXX.log");
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    log_fd_ = mkostemps(name.data(), 4, O_CLOEXEC);
    if (log_fd_ < 0) throw ServerError(Cat("cannot create a log file: ", std::strerror(errno)));
    log_path_ = name.data();
    remove_log_ = true;
  } else {
    log_path_ = options_.log_path;
    log_fd_ = open(log_path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (log_fd_ < 0) {
      throw ServerError(Cat("cannot open --graspd-log '", log_path_, "': ", std::strerror(errno)));
    }
  }
  int pipe_fds[2];
  if (pipe2(pipe_fds, O_CLOEXEC) != 0) {
    throw ServerError(Cat("cannot create a pipe: ", std::strerror(errno)));
  }
  stdout_fd_ = pipe_fds[0];

  // Everything the child needs is prepared before fork(): between fork and exec only
  // async-signal-safe calls are allowed in a threaded process.
  std::vector<std::string> arguments = {options_.binary, "--listen", "127.0.0.1:0"};
  arguments.insert(arguments.end(), options_.extra_args.begin(), options_.extra_args.end());
  std::vector<char*> argv;
  for (std::string& argument : arguments)
    argv.push_back(argument.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const int log_fd = log_fd_;
  static constexpr char kExecFailed[] = "graspctl: exec of graspd failed\n";

  pid_ = fork();
  if (pid_ < 0) {
    close(pipe_fds[1]);
    throw ServerError(Cat("fork failed: ", std::strerror(errno)));
  }
  if (pid_ == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the parent died before prctl took effect
    setpgid(0, 0);  // Ctrl-C reaches graspctl only; graspctl stops graspd in order
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    dup2(pipe_fds[1], STDOUT_FILENO);
    dup2(log_fd, STDERR_FILENO);
    execv(argv[0], argv.data());
    (void)!write(STDERR_FILENO, kExecFailed, sizeof(kExecFailed) - 1);
    _exit(127);
  }
  close(pipe_fds[1]);

  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(options_.start_timeout_s));
  std::string pending;
  while (address_.empty()) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) {
      throw ServerError(Cat("graspd (", options_.binary, ") did not print '", kListeningPrefix,
                            "HOST:PORT' within ", options_.start_timeout_s, " s", LogTail()));
    }
    pollfd poll_fd{stdout_fd_, POLLIN, 0};
    int ready = poll(&poll_fd, 1, static_cast<int>(std::min<int64_t>(left.count(), 200)));
    if (ready < 0 && errno != EINTR) throw ServerError(Cat("poll: ", std::strerror(errno)));
    if (ready <= 0) continue;
    char buffer[4096];
    ssize_t got = read(stdout_fd_, buffer, sizeof(buffer));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) {
      waitpid(pid_, &wait_status_, 0);
      pid_ = -1;
      throw ServerError(Cat("graspd (", options_.binary, ") exited before listening (",
                            WIFEXITED(wait_status_) ? Cat("exit code ", WEXITSTATUS(wait_status_))
                                                    : Cat("signal ", WTERMSIG(wait_status_)),
                            ")", LogTail()));
    }
    pending.append(buffer, static_cast<std::size_t>(got));
    std::size_t newline;
    while (address_.empty() && (newline = pending.find('\n')) != std::string::npos) {
      std::string line = pending.substr(0, newline);
      pending.erase(0, newline + 1);
      WriteAll(log_fd_, line + "\n");
      if (line.rfind(kListeningPrefix, 0) == 0) {
        address_ = line.substr(kListeningPrefix.size());
        address_.erase(address_.find_last_not_of(" \r\t") + 1);
      }
    }
  }
  WriteAll(log_fd_, pending);
  // graspd may keep writing to stdout; a full pipe would block it, so keep draining.
  drain_ = std::thread([stdout_fd = stdout_fd_, log_fd = log_fd_] {
    char buffer[4096];
    for (;;) {
      ssize_t got = read(stdout_fd, buffer, sizeof(buffer));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) return;
      WriteAll(log_fd, std::string_view(buffer, static_cast<std::size_t>(got)));
    }
  });

  ChannelTarget target{address_, {address_}, ""};
  auto channel = MakeChannel(target, TlsFiles{});
  HealthReport last;
  while (Clock::now() < deadline) {
    last = CheckHealth(channel, CallOptions{1.0, ""});
    if (last.ok()) return;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      wait_status_ = status;
      pid_ = -1;
      throw ServerError(Cat("graspd exited while starting", LogTail()));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  throw ServerError(Cat(
      "graspd at ", address_, " did not become SERVING within ", options_.start_timeout_s,
      " s (last: ", last.status.ok() ? ServingStatusName(last.serving) : FormatStatus(last.status),
      ")", LogTail()));
}

int LocalServer::Stop() {
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(options_.stop_grace_s));
    bool exited = false;
    while (Clock::now() < deadline) {
      if (waitpid(pid_, &wait_status_, WNOHANG) == pid_) {
        exited = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (!exited) {
      kill(pid_, SIGKILL);
      waitpid(pid_, &wait_status_, 0);
    }
    pid_ = -1;
  }
  if (drain_.joinable()) drain_.join();
  if (stdout_fd_ >= 0) close(stdout_fd_);
  if (log_fd_ >= 0) close(log_fd_);
  stdout_fd_ = log_fd_ = -1;
  const bool clean = WIFEXITED(wait_status_) && WEXITSTATUS(wait_status_) == 0;
  if (remove_log_ && clean) {
    std::error_code ignored;
    fs::remove(log_path_, ignored);
    remove_log_ = false;
  }
  return wait_status_;
}

std::string LocalServer::LogTail() const {
  std::ifstream in(log_path_);
  std::deque<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    lines.push_back(line);
    if (lines.size() > 20) lines.pop_front();
  }
  std::string tail = Cat("; graspd's log: ", log_path_);
  for (const std::string& kept : lines)
    tail += "\n  | " + kept;
  return tail;
}

}  // namespace graspd::client
