// Tests of server/hand/barrett_hand_model.h: presets, loading errors, home geometry.
#include "server/hand/barrett_hand_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "server/cga/multivector.h"
#include "server/hand/kinematics.h"
#include "tests/support/oracle.h"

namespace graspd::hand {
namespace {

using nlohmann::json;

constexpr double kDeg = M_PI / 180.0;
// Parameters go through one unit conversion (mm / 1000, deg * pi / 180): a few ulp.
constexpr double kParameterTolerance = 1e-15;
// The reference file prints the home pose with 6 decimals (micrometres).
constexpr double kPrintedTolerance = 1e-6;
// Sandwich products of the general Multivector against the typed motors: rounding only.
constexpr double kAlgebraTolerance = 1e-14;

std::string DataText() {
  return std::string(BarrettHandModel::BuiltinJson());
}

json DataJson() {
  return json::parse(DataText());
}

// Expects `call` to throw std::invalid_argument whose message contains `needle`.
template <typename F>
void ExpectInvalid(F&& call, const std::string& needle) {
  try {
    call();
    ADD_FAILURE() << "no exception; expected one mentioning '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message: " << e.what() << "\nexpected to contain: " << needle;
  }
}

// The default preset is the BH8-282 of the brief: Aw 25, A1 50, A2 70, A3 50, D3 9.5,
// Dw 84 mm, Phi2 2.46 deg, Phi3 42 deg.
TEST(BarrettHandModelTest, DefaultPresetIsTheBh8_282) {
  const BarrettHandModel model = BarrettHandModel::Builtin();
  EXPECT_EQ(model.preset(), "bh8_282");
  const KinematicParameters& k = model.kinematics();
  EXPECT_NEAR(k.aw, 0.025, kParameterTolerance);
  EXPECT_NEAR(k.a1, 0.050, kParameterTolerance);
  EXPECT_NEAR(k.a2, 0.070, kParameterTolerance);
  EXPECT_NEAR(k.a3, 0.050, kParameterTolerance);
  EXPECT_NEAR(k.d3, 0.0095, kParameterTolerance);
  EXPECT_NEAR(k.dw, 0.084, kParameterTolerance);
  EXPECT_NEAR(k.phi2, 2.46 * kDeg, kParameterTolerance);
  EXPECT_NEAR(k.phi3, 42.0 * kDeg, kParameterTolerance);
}

// The paper preset differs in Phi3 = 50 deg and D3 = 0.
TEST(BarrettHandModelTest, PaperPresetHasPhi3Of50DegreesAndNoFingertipOffset) {
  const BarrettHandModel model = BarrettHandModel::Builtin("paper");
  EXPECT_NEAR(model.kinematics().phi3, 50.0 * kDeg, kParameterTolerance);
  EXPECT_EQ(model.kinematics().d3, 0.0);
  EXPECT_NEAR(model.kinematics().a2, 0.070, kParameterTolerance);
}

// The data file lists its presets, and its default_preset is the model's default.
TEST(BarrettHandModelTest, BuiltinFileListsItsPresetsAndDefault) {
  const std::vector<std::string> presets = BarrettHandModel::BuiltinPresets();
  for (const char* name : {"bh8_282", "paper", "bh280_cad", "bh282_cad"}) {
    EXPECT_NE(std::find(presets.begin(), presets.end(), name), presets.end()) << name;
    EXPECT_NO_THROW(BarrettHandModel::Builtin(name)) << name;
  }
  EXPECT_EQ(DataJson().at("default_preset").get<std::string>(),
            std::string(BarrettHandModel::kDefaultPreset));
}

// The file in the repository is the one compiled into the library.
TEST(BarrettHandModelTest, RepositoryDataFileEqualsTheBuiltinCopy) {
  const auto path =
      std::filesystem::path(GRASPD_SOURCE_DIR) / "server" / "hand" / "data" / "barrett_bh8.json";
  const BarrettHandModel from_file = BarrettHandModel::FromFile(path, "paper");
  const BarrettHandModel builtin = BarrettHandModel::Builtin("paper");
  EXPECT_EQ(from_file.kinematics().phi3, builtin.kinematics().phi3);
  EXPECT_EQ(from_file.kinematics().d3, builtin.kinematics().d3);
  EXPECT_EQ(from_file.limits().proximal_upper, builtin.limits().proximal_upper);
}

// Joint limits, drivetrain and the derived coupling rates are the brief's.
TEST(BarrettHandModelTest, LimitsAndDrivetrainAreTheBh8s) {
  const BarrettHandModel model = BarrettHandModel::Builtin();
  const JointLimits& l = model.limits();
  EXPECT_EQ(l.spread_lower, 0.0);
  EXPECT_NEAR(l.spread_upper, M_PI, kParameterTolerance);
  EXPECT_EQ(l.proximal_lower, 0.0);
  EXPECT_NEAR(l.proximal_upper, 140.0 * kDeg, kParameterTolerance);
  EXPECT_EQ(l.distal_lower, 0.0);
  EXPECT_NEAR(l.distal_upper, 48.0 * kDeg, kParameterTolerance);
  const Drivetrain& d = model.drivetrain();
  EXPECT_EQ(d.spread_ratio, 17.5);
  EXPECT_EQ(d.proximal_ratio, 125.0);
  EXPECT_EQ(d.distal_drive_ratio, 93.75);
  EXPECT_NEAR(d.CouplingRatio(), 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(d.CoupledDistalRate(), 1.0 / 375.0, 1e-17);
  EXPECT_NEAR(d.BreakawayDistalRate(), 4.0 / 375.0, 1e-17);
  EXPECT_EQ(model.encoders().bh8_262_counts_per_revolution, 360.0);
  EXPECT_EQ(model.encoders().bh8_280_282_counts_per_revolution, 4096.0);
}

// Link bodies and masses come from the file in SI units.
TEST(BarrettHandModelTest, BodiesAreLoadedInSiUnits) {
  const BarrettHandModel model = BarrettHandModel::Builtin();
  const HandBodies& b = model.bodies();
  EXPECT_NEAR(b.palm_radius, 0.0445, kParameterTolerance);
  EXPECT_NEAR(b.palm_mass, 0.388, kParameterTolerance);
  EXPECT_NEAR(b.finger_mass, 0.179, kParameterTolerance);
  EXPECT_NEAR(b.distal_link.length, 0.0585, kParameterTolerance);
  EXPECT_NEAR(b.proximal_link.mass, 0.062139, kParameterTolerance);
  // A preset may override the base mass (the BH8-280's is heavier).
  EXPECT_NEAR(BarrettHandModel::Builtin("bh280_cad").bodies().palm_mass, 0.664,
              kParameterTolerance);
}

// An unknown preset names itself and the known ones.
TEST(BarrettHandModelTest, UnknownPresetThrowsListingTheKnownOnes) {
  ExpectInvalid([] { BarrettHandModel::Builtin("bh8_999"); }, "unknown preset 'bh8_999'");
  ExpectInvalid([] { BarrettHandModel::Builtin("bh8_999"); }, "bh8_282");
}

// Text that is not JSON is rejected with the origin's name.
TEST(BarrettHandModelTest, NonJsonThrows) {
  ExpectInvalid([] { BarrettHandModel::FromJson("{ not json", "bh8_282", "broken.json"); },
                "broken.json: not valid JSON");
}

// A missing field is named by its path.
TEST(BarrettHandModelTest, MissingFieldThrowsNamingIt) {
  json data = DataJson();
  data["presets"]["bh8_282"].erase("A2");
  ExpectInvalid([&] { BarrettHandModel::FromJson(data.dump()); }, "presets.bh8_282.A2: missing");
}

// A unit of the wrong kind is rejected.
TEST(BarrettHandModelTest, WrongUnitThrows) {
  json data = DataJson();
  data["presets"]["bh8_282"]["Phi3"]["unit"] = "mm";
  ExpectInvalid([&] { BarrettHandModel::FromJson(data.dump()); }, "unit 'mm' is not an angle unit");
}

// A value given as a bare number instead of {value, unit} is rejected.
TEST(BarrettHandModelTest, BareNumberForAPhysicalValueThrows) {
  json data = DataJson();
  data["presets"]["bh8_282"]["Aw"] = 0.025;
  ExpectInvalid([&] { BarrettHandModel::FromJson(data.dump()); },
                "presets.bh8_282.Aw: must be an object");
}

// Values that break an invariant are rejected with the rule.
TEST(BarrettHandModelTest, InvalidValuesThrowWithTheRule) {
  BarrettHandParameters p = BarrettHandModel::Builtin().parameters();
  p.kinematics.a2 = -0.07;
  ExpectInvalid([&] { BarrettHandModel::FromParameters(p); }, "A2 must be > 0");
  p = BarrettHandModel::Builtin().parameters();
  p.limits.distal_upper = -1.0;
  ExpectInvalid([&] { BarrettHandModel::FromParameters(p); }, "distal limits need lower < upper");
  p = BarrettHandModel::Builtin().parameters();
  p.drivetrain.distal_drive_ratio = 200.0;
  ExpectInvalid([&] { BarrettHandModel::FromParameters(p); }, "must exceed distal_drive_ratio");
  p = BarrettHandModel::Builtin().parameters();
  p.kinematics.phi2 = std::nan("");
  ExpectInvalid([&] { BarrettHandModel::FromParameters(p); }, "Phi2 must be finite");
}

// A file that cannot be read names its path.
TEST(BarrettHandModelTest, MissingFileThrowsNamingThePath) {
  ExpectInvalid([] { BarrettHandModel::FromFile("/nonexistent/hand.json"); },
                "/nonexistent/hand.json");
}

// The home pose (eqs. 21-31, all joint angles zero) is the one printed in the reference
// file for its 'manual' parameters (Phi3 = 50 deg, D3 = 9.5 mm).
TEST(BarrettHandModelTest, HomeGeometryMatchesTheReferenceHomePose) {
  const json ref = testing::LoadJson(testing::SharedDir() / "reference" / "barrett_bh8.json");
  const json& manual = ref.at("presets_in_fk_oracle").at("manual");
  BarrettHandParameters p = BarrettHandModel::Builtin().parameters();
  p.kinematics = {manual.at("Aw").get<double>(),   manual.at("A1").get<double>(),
                  manual.at("A2").get<double>(),   manual.at("A3").get<double>(),
                  manual.at("D3").get<double>(),   manual.at("Dw").get<double>(),
                  manual.at("Phi2").get<double>(), manual.at("Phi3").get<double>()};
  const BarrettHandModel model = BarrettHandModel::FromParameters(p);
  const json& home = ref.at("home_position").at("frames_at_home_in_W_manual_preset");
  auto vec = [](const json& v) {
    return Eigen::Vector3d(v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>());
  };
  for (Finger f : kFingers) {
    const json& e = home.at(std::string(FingerName(f)));
    const FingerGeometry& g = model.finger(f);
    EXPECT_LE((g.spread_point - vec(e.at("spread_axis_point"))).norm(), kPrintedTolerance);
    EXPECT_LE((g.proximal_joint.Euclidean() - vec(e.at("proximal_joint"))).norm(),
              kPrintedTolerance);
    EXPECT_LE((g.distal_joint.Euclidean() - vec(e.at("distal_joint"))).norm(), kPrintedTolerance);
    EXPECT_LE((g.fingertip.Euclidean() - vec(e.at("fingertip_frame_origin"))).norm(),
              kPrintedTolerance);
    EXPECT_LE((g.proximal_axis.Direction() - vec(e.at("proximal_axis_dir_positive_close"))).norm(),
              kPrintedTolerance);
    EXPECT_LE((g.distal_axis.Direction() - vec(e.at("distal_axis_dir_positive_close"))).norm(),
              kPrintedTolerance);
    // The fingertip frame's z axis (the fingertip's inward normal).
    const Eigen::Vector3d z_t = g.fingertip_frame.RotationMatrix().col(2);
    EXPECT_LE((z_t - vec(e.at("fingertip_frame_z"))).norm(), kPrintedTolerance);
    if (g.has_spread) {
      EXPECT_LE((g.spread_axis.Direction() - vec(e.at("spread_axis_dir_positive_spread"))).norm(),
                kPrintedTolerance);
    } else {
      EXPECT_TRUE(e.at("spread_axis_dir_positive_spread").is_null());
    }
  }
}

// Eqs. 27-31 through the general Multivector: x2 = M2o x2o ~M2o, x3 = M2o M3o x3o ~M3o ~M2o,
// L3 = M2o L3o ~M2o, with Mjo = cos(Phi/2) - sin(Phi/2) Ljo built from the lines' blades.
TEST(BarrettHandModelTest, HomeMotorsFollowEqs27To31) {
  const BarrettHandModel model = BarrettHandModel::Builtin();
  const KinematicParameters& k = model.kinematics();
  for (Finger f : kFingers) {
    const FingerGeometry& g = model.finger(f);
    const cga::Multivector one = cga::Multivector::Scalar(1.0);
    const cga::Multivector m2o =
        std::cos(k.phi2 / 2) * one - std::sin(k.phi2 / 2) * g.proximal_axis.ToMultivector();
    const cga::Multivector m3o =
        std::cos(k.phi3 / 2) * one - std::sin(k.phi3 / 2) * g.extended_distal_axis.ToMultivector();
    const cga::Multivector x2 = m2o * g.extended_distal_joint.ToMultivector() * ~m2o;
    const cga::Multivector x3 =
        m2o * m3o * g.extended_distal_link_end.ToMultivector() * ~m3o * ~m2o;
    const cga::Multivector l3 = m2o * g.extended_distal_axis.ToMultivector() * ~m2o;
    EXPECT_TRUE(x2.IsNearlyEqualTo(g.distal_joint.ToMultivector(), kAlgebraTolerance));
    EXPECT_TRUE(x3.IsNearlyEqualTo(g.distal_link_end.ToMultivector(), kAlgebraTolerance));
    EXPECT_TRUE(l3.IsNearlyEqualTo(g.distal_axis.ToMultivector(), kAlgebraTolerance));
    // Eqs. 21-23: the extended finger lies on its radial line at the finger plane's height.
    const Eigen::Vector3d x3o = g.extended_distal_link_end.Euclidean();
    EXPECT_NEAR((x3o - g.spread_point).dot(g.radial), k.a1 + k.a2 + k.a3, 1e-15);
    EXPECT_NEAR(x3o.z(), k.dw, 1e-15);
  }
}

// One const model serves several threads at once; each gets the single-thread answer.
TEST(BarrettHandModelTest, OneModelIsSharedByThreads) {
  const BarrettHandModel model = BarrettHandModel::Builtin();
  const HandState state = CoupledHandState(model, 0.7, {0.4, 1.1, 1.9});
  HandKinematics expected;
  ComputeHandKinematics(model, state, expected);
  std::vector<std::thread> threads;
  std::vector<double> worst(4, 0.0);
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      HandKinematics fk;
      for (int i = 0; i < 2000; ++i) {
        ComputeHandKinematics(model, state, fk);
        for (Finger f : kFingers) {
          worst[t] = std::fmax(
              worst[t], (fk[f].fingertip.Euclidean() - expected[f].fingertip.Euclidean()).norm());
        }
      }
    });
  }
  for (std::thread& th : threads)
    th.join();
  for (double w : worst)
    EXPECT_EQ(w, 0.0);
}

}  // namespace
}  // namespace graspd::hand
