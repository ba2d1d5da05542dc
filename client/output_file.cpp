#include "client/output_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "client/exit_codes.h"
#include "server/common/strings.h"

namespace graspd::client {
namespace {

namespace fs = std::filesystem;

bool IsSpecialFile(const std::string& path) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  return fs::exists(status) && !fs::is_regular_file(status) && !fs::is_directory(status);
}

std::string PartialPath(const std::string& path) {
  return path + ".partial";
}

}  // namespace

std::string WhyNotWritable(const std::string& path) {
  if (path.empty() || path == "-" || IsSpecialFile(path)) return "";
  std::error_code error;
  if (fs::is_directory(path, error)) return "it is a folder";
  const fs::path folder = fs::path(path).has_parent_path() ? fs::path(path).parent_path() : ".";
  if (!fs::is_directory(folder, error))
    return Cat("the folder '", folder.string(), "' does not exist");
  // The file is written beside its target and renamed (WriteOutputFile), so the folder must
  // take a new file: try exactly that. access(2) would not do: it says yes to root everywhere.
  const std::string probe = PartialPath(path);
  const int fd = open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) {
    if (errno == EEXIST) return "";  // a stale partial file: the folder did take it once
    return Cat("cannot create a file in '", folder.string(), "': ", std::strerror(errno));
  }
  close(fd);
  fs::remove(probe, error);
  return "";
}

void CheckOutputWritable(const std::string& path, std::string_view flag, int exit_code) {
  const std::string why = WhyNotWritable(path);
  if (!why.empty()) throw CommandError(exit_code, Cat(flag, " '", path, "': ", why));
}

void WriteOutputFile(const std::string& path, const std::function<void(std::ostream&)>& write) {
  if (path == "-") {
    write(std::cout);
    std::cout.flush();
    if (!std::cout) throw UsageError("writing to stdout failed");
    return;
  }
  if (IsSpecialFile(path)) {
    std::ofstream out(path, std::ios::binary);
    if (!out) throw UsageError(Cat("cannot write '", path, "'"));
    write(out);
    out.close();
    if (!out) throw UsageError(Cat("writing '", path, "' failed"));
    return;
  }
  const std::string partial = PartialPath(path);
  try {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) throw UsageError(Cat("cannot write '", path, "'"));
    write(out);
    out.close();
    if (!out) throw UsageError(Cat("writing '", path, "' failed (disk full?)"));
    std::error_code error;
    fs::rename(partial, path, error);
    if (error) throw UsageError(Cat("cannot write '", path, "': ", error.message()));
  } catch (...) {
    std::error_code ignored;
    fs::remove(partial, ignored);
    throw;
  }
}

}  // namespace graspd::client
