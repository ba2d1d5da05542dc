// graspd/tests/sim/campaign_objects.h: the objects of the simulator's campaign test and driver -
// the four primitives and the 16 YCB meshes of ../shared/datasets/ycb with their YCB masses.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "server/geometry/mesh_object.h"
#include "server/geometry/primitive_object.h"
#include "server/sim/sim_object.h"
#include "tests/support/oracle.h"

namespace graspd::sim::testing {

struct CampaignObject {
  std::string name;
  std::shared_ptr<const geometry::ObjectModel> model;
  double mass_kg = 0.0;
};

// Masses as listed in the YCB paper (../shared/datasets/ycb/README.md), kg.
inline const std::vector<std::pair<std::string, double>>& YcbMasses() {
  static const std::vector<std::pair<std::string, double>> masses = {
      {"banana", 0.066},          {"chips_can", 0.205},
      {"cracker_box", 0.411},     {"foam_brick", 0.028},
      {"gelatin_box", 0.097},     {"hammer", 0.665},
      {"master_chef_can", 0.414}, {"medium_clamp", 0.059},
      {"mustard_bottle", 0.603},  {"pear", 0.049},
      {"potted_meat_can", 0.370}, {"power_drill", 0.895},
      {"scissors", 0.082},        {"strawberry", 0.018},
      {"tennis_ball", 0.058},     {"tomato_soup_can", 0.349}};
  return masses;
}

inline std::filesystem::path YcbMeshPath(const std::string& name) {
  return graspd::testing::DatasetsDir() / "ycb" / name / "nontextured.stl";
}

inline std::vector<CampaignObject> PrimitiveObjects() {
  return {
      {"sphere r40", geometry::PrimitiveObject::Create(geometry::Sphere{0.04}), 0.2},
      {"box 60x80x100", geometry::PrimitiveObject::Create(geometry::Box{{0.06, 0.08, 0.10}}), 0.4},
      {"cylinder r35 L120", geometry::PrimitiveObject::Create(geometry::Cylinder{0.035, 0.12}),
       0.3},
      {"capsule r20 L80", geometry::PrimitiveObject::Create(geometry::Capsule{0.02, 0.08}), 0.15},
  };
}

// The YCB objects whose mesh exists (all 16 when the dataset is present).
inline std::vector<CampaignObject> YcbObjects() {
  std::vector<CampaignObject> out;
  for (const auto& [name, mass] : YcbMasses()) {
    const std::filesystem::path path = YcbMeshPath(name);
    if (!std::filesystem::exists(path)) continue;
    out.push_back({name, geometry::LoadMeshObjectFromFile(path), mass});
  }
  return out;
}

}  // namespace graspd::sim::testing
