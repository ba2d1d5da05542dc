// graspd/tests/support/oracle.h: where tests find the shared reference data.
//
// The oracle folder comes from GRASPD_ORACLE_DIR when set (so the same tests run on any file of
// the same format), else ../shared/oracle beside the source tree. Datasets (YCB meshes) come
// from GRASPD_DATASETS_DIR, else ../shared/datasets.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#ifndef GRASPD_SOURCE_DIR
#error "tests are built with GRASPD_SOURCE_DIR defined (cmake/GraspdTargets.cmake)"
#endif

namespace graspd::testing {

inline std::filesystem::path SharedDir() {
  return std::filesystem::path(GRASPD_SOURCE_DIR).parent_path() / "shared";
}

inline std::filesystem::path OracleDir() {
  if (const char* dir = std::getenv("GRASPD_ORACLE_DIR"); dir != nullptr && *dir != '\0') {
    return dir;
  }
  return SharedDir() / "oracle";
}

inline std::filesystem::path DatasetsDir() {
  if (const char* dir = std::getenv("GRASPD_DATASETS_DIR"); dir != nullptr && *dir != '\0') {
    return dir;
  }
  return SharedDir() / "datasets";
}

// @throws std::runtime_error naming the file when it is missing or not JSON.
inline nlohmann::json LoadJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("not valid JSON: " + path.string() + ": " + e.what());
  }
}

}  // namespace graspd::testing
