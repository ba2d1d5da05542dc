#include "client/report/headless_chromium.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "client/exit_codes.h"
#include "server/common/strings.h"

extern char** environ;

namespace graspd::client::report {
namespace {

namespace fs = std::filesystem;

// Time Chromium's virtual clock may run ahead for the page's scripts and first frame.
constexpr int kVirtualTimeBudget_ms = 2000;
constexpr std::size_t kLogTail = 2000;

bool IsExecutable(const fs::path& path) {
  std::error_code error;
  return fs::is_regular_file(path, error) && access(path.c_str(), X_OK) == 0;
}

// Removes a temporary folder on every way out.
class TemporaryFolder {
 public:
  TemporaryFolder() {
    std::string pattern = (fs::temp_directory_path() / "graspctl-render-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) {
      throw UsageError(Cat("cannot create a temporary folder: ", std::strerror(errno)));
    }
    path_ = pattern;
  }
  ~TemporaryFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string ReadTail(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  std::string all = text.str();
  return all.size() > kLogTail ? all.substr(all.size() - kLogTail) : all;
}

}  // namespace

std::string FindChromium(const std::string& explicit_path) {
  if (!explicit_path.empty()) {
    if (IsExecutable(explicit_path)) return explicit_path;
    throw UsageError(Cat("--chromium '", explicit_path, "' is not an executable file"));
  }
  if (const char* env = std::getenv("GRASPD_CHROMIUM"); env && *env) {
    if (IsExecutable(env)) return env;
    throw UsageError(Cat("$GRASPD_CHROMIUM '", env, "' is not an executable file"));
  }
  if (IsExecutable("/usr/bin/chromium")) return "/usr/bin/chromium";
  if (const char* path = std::getenv("PATH")) {
    std::stringstream folders(path);
    std::string folder;
    while (std::getline(folders, folder, ':')) {
      for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
        if (!folder.empty() && IsExecutable(fs::path(folder) / name)) {
          return (fs::path(folder) / name).string();
        }
      }
    }
  }
  throw UsageError(
      "no Chromium found (apt-get install chromium, or give --chromium PATH or "
      "$GRASPD_CHROMIUM)");
}

void TakeScreenshot(const ScreenshotRequest& request) {
  const std::string chromium = FindChromium(request.chromium);
  TemporaryFolder profile;
  const fs::path log = profile.path() / "chromium.log";
  const fs::path page = fs::absolute(request.page);
  const fs::path png = fs::absolute(request.png);
  std::error_code ignored;
  fs::remove(png, ignored);

  std::vector<std::string> args = {
      chromium,
      "--headless",
      "--no-sandbox",
      "--disable-gpu",
      "--enable-unsafe-swiftshader",
      "--disable-background-networking",
      "--disable-component-update",
      "--disable-sync",
      "--disable-quic",
      "--no-first-run",
      "--no-default-browser-check",
      "--hide-scrollbars",
      "--user-data-dir=" + (profile.path() / "profile").string(),
      Cat("--window-size=", request.width_px, ",", request.height_px),
      Cat("--virtual-time-budget=", kVirtualTimeBudget_ms),
      "--screenshot=" + png.string(),
      "file://" + page.string() + (request.fragment.empty() ? "" : "#" + request.fragment)};
  std::vector<char*> argv;
  for (std::string& arg : args)
    argv.push_back(arg.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  // Its own process group, so a timeout ends Chromium's helper processes too.
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  pid_t pid = 0;
  const int spawned =
      posix_spawn(&pid, chromium.c_str(), &actions, &attributes, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (spawned != 0) throw UsageError(Cat("cannot start ", chromium, ": ", std::strerror(spawned)));

  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(request.timeout_s);
  int status = 0;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR)
      throw UsageError(Cat("waiting for Chromium: ", std::strerror(errno)));
    if (std::chrono::steady_clock::now() > deadline) {
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      throw UsageError(
          Cat("Chromium took more than ", request.timeout_s, " s; its output:\n", ReadTail(log)));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(-pid, SIGKILL);  // helpers that outlive the browser process
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !fs::is_regular_file(png, ignored) ||
      fs::file_size(png, ignored) == 0) {
    throw UsageError(
        Cat(chromium, " wrote no picture (",
            WIFEXITED(status) ? Cat("exit ", WEXITSTATUS(status)) : std::string("killed"),
            "); its output:\n", ReadTail(log)));
  }
}

}  // namespace graspd::client::report
