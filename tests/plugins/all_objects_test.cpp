// Every style plans on every object of issue 4 (Table 1, the primitives, the 16 YCB meshes)
// and returns a reachable, collision-free candidate or a stated reason; a table of which is
// printed.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "tests/plugins/style_fixture.h"

namespace graspd::styles::testing {
namespace {

struct Row {
  std::string object;
  std::string outcome[3];
};

std::string Outcome(const plugin::StyleResult& r, double ms) {
  char buf[160];
  if (!r.candidates.empty() && r.candidates.front().reachable && r.reason_if_empty.empty()) {
    std::snprintf(buf, sizeof buf, "reachable x%zu, best score %.2f (%.0f ms)", r.candidates.size(),
                  r.candidates.front().score, ms);
    return buf;
  }
  return "reason (" + std::to_string(static_cast<int>(ms)) + " ms): " + r.reason_if_empty;
}

// With GRASPD_STYLE_VERBOSE set: the full reason and the first candidates.
void PrintDetail(const char* style, const std::string& object, const plugin::StyleResult& r) {
  std::printf("%s on %s: %s\n", style, object.c_str(), r.reason_if_empty.c_str());
  for (std::size_t i = 0; i < r.candidates.size() && i < 3; ++i) {
    const plugin::GraspCandidate& c = r.candidates[i];
    std::printf("  #%zu score %.3f reachable %d miss %.2f mm: %s\n   ", i, c.score, c.reachable,
                c.reach_miss_m * 1e3, c.note.c_str());
    for (const auto& [name, value] : c.metrics)
      std::printf(" %s=%.3g", name.c_str(), value);
    std::printf("\n");
  }
}

void CheckObjects(const std::vector<NamedObject>& objects) {
  std::vector<Row> rows;
  for (const NamedObject& o : objects) {
    Row row{o.name, {}};
    for (int s = 0; s < 3; ++s) {
      if (!Registry().Find(kStyleNames[s]).ok()) {
        row.outcome[s] = "(plugin not built)";
        continue;
      }
      const auto t0 = std::chrono::steady_clock::now();
      const plugin::StyleResult r = Plan(kStyleNames[s], *o.object);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      const bool reachable =
          !r.candidates.empty() && r.candidates.front().reachable && r.reason_if_empty.empty();
      EXPECT_TRUE(reachable || !r.reason_if_empty.empty())
          << kStyleNames[s] << " on " << o.name << ": neither a reachable candidate nor a reason";
      EXPECT_LE(static_cast<int>(r.candidates.size()), 8);
      row.outcome[s] = Outcome(r, ms);
      if (std::getenv("GRASPD_STYLE_VERBOSE") != nullptr) PrintDetail(kStyleNames[s], o.name, r);
    }
    rows.push_back(row);
  }
  // One line per object and style: the reasons are long.
  std::printf("\n%-22s %-12s outcome\n", "object", "style");
  for (const Row& r : rows) {
    for (int s = 0; s < 3; ++s) {
      std::printf("%-22s %-12s %s\n", r.object.c_str(),
                  std::string(kStyleNames[s]).substr(13).c_str(), r.outcome[s].c_str());
    }
  }
}

// Table 1 and the primitives.
TEST(AllObjects, AnalyticObjectsGiveAGraspOrAReason) {
  CheckObjects(AnalyticObjects());
}

// The 16 YCB meshes (65k triangles each).
TEST(AllObjects, YcbMeshesGiveAGraspOrAReason) {
  const std::vector<std::string> names = YcbNames();
  ASSERT_EQ(names.size(), 16u) << "expected the 16 YCB meshes under "
                               << graspd::testing::DatasetsDir();
  std::vector<NamedObject> objects;
  for (const std::string& n : names)
    objects.push_back({n, Ycb(n)});
  CheckObjects(objects);
}

}  // namespace
}  // namespace graspd::styles::testing
