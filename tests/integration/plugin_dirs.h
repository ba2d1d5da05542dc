// graspd/tests/integration/plugin_dirs.h: plugin directories for servers that need a test plugin
// beside the build's own (graspd takes one --plugin-dir).
#pragma once

#include <filesystem>

namespace graspd::integration {

// Makes `dir` hold symbolic links to every .so in `build_plugins` and to `extra`; returns `dir`.
inline std::filesystem::path PluginDirWith(const std::filesystem::path& dir,
                                           const std::filesystem::path& build_plugins,
                                           const std::filesystem::path& extra) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  for (const fs::directory_entry& e : fs::directory_iterator(build_plugins)) {
    if (e.path().extension() == ".so") fs::create_symlink(e.path(), dir / e.path().filename());
  }
  fs::create_symlink(extra, dir / extra.filename());
  return dir;
}

}  // namespace graspd::integration
