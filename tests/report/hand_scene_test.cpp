// Tests of client/report/hand_scene.h: the link poses the viewer is given.
#include "client/report/hand_scene.h"

#include <gtest/gtest.h>

#include "server/hand/kinematics.h"

namespace graspd::client::report {
namespace {

// Poses compose exact rigid transforms of metre-sized numbers: round-off is ~1e-15 m.
constexpr double kPoseTolerance_m = 1e-9;

hand::HandState ClosedState() {
  hand::HandState state;
  state.spread = 0.4;
  state.proximal = {1.1, 0.9, 1.2};
  state.distal = {0.35, 0.3, 0.4};
  return state;
}

Eigen::Isometry3d SomePalmPose() {
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X_WH.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  return X_WH;
}

// At the encoder zero, with the palm at the origin, every body frame is where the physics
// puts it at home.
TEST(HandScene, HomePosesAreTheArticulationsBodyFrames) {
  const HandScene scene = HandScene::ForPreset("");
  const sim::HandArticulation articulation =
      sim::HandArticulation::FromModel(hand::BarrettHandModel::Builtin());
  const LinkPoses X_HB = scene.BodyPoses(Eigen::Isometry3d::Identity(), hand::HandState{});
  for (std::size_t i = 0; i < X_HB.size(); ++i) {
    EXPECT_TRUE(X_HB[i].isApprox(articulation.links()[i].X_HB, kPoseTolerance_m))
        << sim::HandLinkName(articulation.links()[i].link);
  }
}

// The fingertip (from the CGA point kinematics, not the link motors) stays at one place in
// the distal link's body frame whatever the joint angles: the distal pose moves with it.
TEST(HandScene, FingertipIsFixedInTheDistalBodyFrame) {
  const HandScene scene = HandScene::ForPreset("bh8_282");
  const hand::BarrettHandModel model = hand::BarrettHandModel::Builtin("bh8_282");
  const std::array<std::pair<hand::Finger, sim::HandLink>, 3> distal = {
      std::pair{hand::Finger::kF1, sim::HandLink::kF1Distal},
      std::pair{hand::Finger::kF2, sim::HandLink::kF2Distal},
      std::pair{hand::Finger::kF3, sim::HandLink::kF3Distal}};
  for (const auto& [finger, link] : distal) {
    Eigen::Vector3d p_BT[2];
    const hand::HandState states[2] = {hand::HandState{}, ClosedState()};
    for (int k = 0; k < 2; ++k) {
      hand::HandKinematics kinematics;
      hand::ComputeHandKinematics(model, states[k], kinematics);
      const Eigen::Isometry3d X_HB =
          scene.BodyPoses(Eigen::Isometry3d::Identity(), states[k])[static_cast<std::size_t>(link)];
      p_BT[k] = X_HB.inverse() * kinematics[finger].fingertip.Euclidean();
    }
    EXPECT_LT((p_BT[0] - p_BT[1]).norm(), kPoseTolerance_m) << hand::FingerName(finger);
  }
}

// A palm pose moves every link rigidly with it.
TEST(HandScene, PalmPoseComposes) {
  const HandScene scene = HandScene::ForPreset("");
  const Eigen::Isometry3d X_WH = SomePalmPose();
  const LinkPoses X_HB = scene.BodyPoses(Eigen::Isometry3d::Identity(), ClosedState());
  const LinkPoses X_WB = scene.BodyPoses(X_WH, ClosedState());
  for (std::size_t i = 0; i < X_WB.size(); ++i) {
    EXPECT_TRUE(X_WB[i].isApprox(X_WH * X_HB[i], kPoseTolerance_m)) << i;
  }
}

// Nine links, named, each with a box; the palm alone has its base cylinder.
TEST(HandScene, ShapesListEveryLink) {
  const nlohmann::json shapes = HandScene::ForPreset("").ShapesJson();
  ASSERT_EQ(shapes["links"].size(), static_cast<std::size_t>(sim::kHandLinkCount));
  EXPECT_EQ(shapes["preset"], "bh8_282");
  EXPECT_EQ(shapes["links"][0]["name"], "palm");
  EXPECT_TRUE(shapes["links"][0].contains("cylinder"));
  for (std::size_t i = 1; i < shapes["links"].size(); ++i) {
    EXPECT_FALSE(shapes["links"][i].contains("cylinder")) << i;
    EXPECT_FALSE(shapes["links"][i]["boxes"].empty()) << i;
  }
}

// An unknown preset is refused with its name.
TEST(HandScene, UnknownPresetThrows) {
  try {
    HandScene::ForPreset("bh9000");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("bh9000"), std::string::npos) << error.what();
  }
}

// Poses go out as [x, y, z, qx, qy, qz, qw] with w >= 0, rounded to 1e-6.
TEST(HandScene, PoseJsonIsThreeJsOrderWithPositiveW) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(-0.5, 0.5, 0.5, 0.5).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.1234567, 0.0, -2.0);
  const nlohmann::json pose = PoseJson(X);
  ASSERT_EQ(pose.size(), 7u);
  EXPECT_DOUBLE_EQ(pose[0].get<double>(), 0.123457);
  EXPECT_DOUBLE_EQ(pose[2].get<double>(), -2.0);
  EXPECT_GE(pose[6].get<double>(), 0.0);
  const Eigen::Quaterniond q(pose[6].get<double>(), pose[3].get<double>(), pose[4].get<double>(),
                             pose[5].get<double>());
  EXPECT_TRUE(q.toRotationMatrix().isApprox(X.linear(), 1e-5));
}

}  // namespace
}  // namespace graspd::client::report
