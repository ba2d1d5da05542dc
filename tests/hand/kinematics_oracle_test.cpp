// Tests of server/hand/kinematics.h against ../shared/oracle/bh8_fk_cases.json (an independent
// numpy D-H model of the BH8 manual). Every case of the file is checked, whatever its count and
// presets, so the test also runs on any other file of that format (GRASPD_ORACLE_DIR).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <string>

#include "server/hand/barrett_hand_model.h"
#include "server/hand/hand_state.h"
#include "server/hand/kinematics.h"
#include "tests/support/oracle.h"

namespace graspd::hand {
namespace {

using nlohmann::json;

// The oracle's own tolerance (its header: "1e-9 m on points, 1e-9 on axes").
constexpr double kPointToleranceM = 1e-9;
constexpr double kAxisTolerance = 1e-9;

const char* const kPointFields[] = {"proximal_joint", "distal_joint", "distal_link_end",
                                    "fingertip"};
const char* const kAxisFields[] = {"proximal_axis", "distal_axis"};

Eigen::Vector3d Vector(const json& v) {
  return {v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>()};
}

// The model of a case is built from the case's own parameters, not from a preset name, so a
// file with other numbers under the same names is still checked correctly.
BarrettHandModel ModelOf(const json& c) {
  BarrettHandParameters p = BarrettHandModel::Builtin().parameters();  // limits, drivetrain
  p.preset = c.at("preset").get<std::string>();
  const json& k = c.at("parameters");
  p.kinematics.aw = k.at("Aw").get<double>();
  p.kinematics.a1 = k.at("A1").get<double>();
  p.kinematics.a2 = k.at("A2").get<double>();
  p.kinematics.a3 = k.at("A3").get<double>();
  p.kinematics.dw = k.at("Dw").get<double>();
  p.kinematics.d3 = k.at("D3").get<double>();
  p.kinematics.phi2 = k.at("Phi2").get<double>();
  p.kinematics.phi3 = k.at("Phi3").get<double>();
  return BarrettHandModel::FromParameters(p);
}

HandState StateOf(const json& c) {
  const json& j = c.at("joints");
  HandState s;
  s.spread = j.at("spread").get<double>();
  const bool coupled = j.at("coupled").get<bool>();
  for (int k = 0; k < 3; ++k) {
    s.proximal[k] = j.at("proximal").at(k).get<double>();
    s.distal[k] = j.at("distal").at(k).get<double>();  // "distal always holds the angles used"
    s.breakaway[k] = !coupled;
  }
  return s;
}

struct Worst {
  double error = 0.0;
  std::string where = "(none)";
  int compared = 0;
  void Update(double e, const std::string& w) {
    if (compared++ == 0 || e > error) {
      error = e;
      where = w;
    }
  }
};

// Every point and axis of every finger of every case agrees with the oracle to 1e-9.
TEST(KinematicsOracleTest, EveryCaseMatchesTheDhOracle) {
  const auto path = testing::OracleDir() / "bh8_fk_cases.json";
  const json file = testing::LoadJson(path);
  ASSERT_TRUE(file.contains("cases") && file.at("cases").is_array()) << path;
  const json& cases = file.at("cases");
  ASSERT_FALSE(cases.empty()) << path << " has no cases";

  std::map<std::string, Worst> points_by_preset, axes_by_preset;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const json& c = cases[i];
    const std::string preset = c.at("preset").get<std::string>();
    const BarrettHandModel model = ModelOf(c);
    const HandState state = StateOf(c);
    HandKinematics fk;
    ComputeHandKinematics(model, state, fk);
    for (Finger f : kFingers) {
      const std::string name(FingerName(f));
      ASSERT_TRUE(c.at("expected").contains(name)) << "case " << i << " lacks " << name;
      const json& expected = c.at("expected").at(name);
      const FingerKinematics& got = fk[f];
      const cga::Point* points[] = {&got.proximal_joint, &got.distal_joint, &got.distal_link_end,
                                    &got.fingertip};
      for (int p = 0; p < 4; ++p) {
        const std::string where =
            "case " + std::to_string(i) + " (" + preset + ") " + name + " " + kPointFields[p];
        ASSERT_TRUE(expected.contains(kPointFields[p])) << where << " missing in the file";
        const double e =
            (points[p]->Euclidean() - Vector(expected.at(kPointFields[p]))).cwiseAbs().maxCoeff();
        points_by_preset[preset].Update(e, where);
        EXPECT_LE(e, kPointToleranceM) << where;
      }
      const cga::Line* axes[] = {&got.proximal_axis, &got.distal_axis};
      for (int a = 0; a < 2; ++a) {
        const std::string where =
            "case " + std::to_string(i) + " (" + preset + ") " + name + " " + kAxisFields[a];
        ASSERT_TRUE(expected.contains(kAxisFields[a])) << where << " missing in the file";
        const double e = (axes[a]->Direction().normalized() - Vector(expected.at(kAxisFields[a])))
                             .cwiseAbs()
                             .maxCoeff();
        axes_by_preset[preset].Update(e, where);
        EXPECT_LE(e, kAxisTolerance) << where;
      }
    }
  }
  for (const auto& [preset, w] : points_by_preset) {
    std::cout << "[oracle] preset " << preset << ": worst point error " << w.error << " m at "
              << w.where << "; worst axis error " << axes_by_preset[preset].error << " at "
              << axes_by_preset[preset].where << " (" << cases.size() << " cases in file)\n";
    ::testing::Test::RecordProperty("worst_point_error_" + preset, std::to_string(w.error));
  }
}

}  // namespace
}  // namespace graspd::hand
