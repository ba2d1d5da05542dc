// Tests of server/vision/pose_estimator.h on synthetic stereo sequences (640 x 480, 0.12 m
// baseline, 0.45-0.75 m away, 1 grey level of Gaussian pixel noise, 4 x 4 supersampling),
// against the paper's figures (sec. 6: at most 0.4 degrees and 5 mm) and tighter means.
// For the disk and the cylinder the turn about the axis is unobservable: their orientation
// error is the angle between the true and estimated axes (sign-free), said in each test.
#include "server/vision/pose_estimator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "server/vision/pose_error.h"
#include "server/vision/synthetic_renderer.h"
#include "tests/vision/synthetic_sequence.h"

namespace graspd::vision {
namespace {

namespace ts = test_scenes;

constexpr double kDeg = M_PI / 180.0;
constexpr double kMaxOrientationError_rad = 0.4 * kDeg;  // the paper's maximum (Fig. 8)
constexpr double kMeanOrientationError_rad = 0.2 * kDeg;
constexpr double kMaxPositionError_m = 5e-3;  // the paper's maximum
constexpr double kMeanPositionError_m = 1e-3;
constexpr double kNoise_grey = 1.0;
constexpr int kFrames = 30;

struct Errors {
  double max_rotation = 0.0, mean_rotation = 0.0, max_position = 0.0, mean_position = 0.0;
  int failed = 0;
};

StereoFrame FrameOf(const StereoImages& images) {
  StereoFrame frame;
  frame.left = images.left;
  frame.right = images.right;
  return frame;
}

Errors Accumulate(const std::vector<double>& rotation, const std::vector<double>& position,
                  int failed) {
  Errors e;
  e.failed = failed;
  for (std::size_t i = 0; i < rotation.size(); ++i) {
    e.max_rotation = std::max(e.max_rotation, rotation[i]);
    e.max_position = std::max(e.max_position, position[i]);
    e.mean_rotation += rotation[i] / static_cast<double>(rotation.size());
    e.mean_position += position[i] / static_cast<double>(position.size());
  }
  std::printf("orientation max %.3f mean %.3f deg, position max %.3f mean %.3f mm, %d failed\n",
              e.max_rotation / kDeg, e.mean_rotation / kDeg, e.max_position * 1e3,
              e.mean_position * 1e3, failed);
  return e;
}

// Tracks a seeded sequence: frame 0 from the truth moved 20 mm and turned 10 degrees, then
// each frame from the previous estimate.
Errors TrackSequence(const std::shared_ptr<const geometry::ObjectModel>& model,
                     std::uint64_t seed) {
  const StereoCalibration rig = ts::TestRig();
  const SyntheticStereoRenderer renderer(rig, {.supersampling = 4, .noise_stddev = kNoise_grey});
  auto estimator = StereoPoseEstimator::Create(rig, model);
  EXPECT_TRUE(estimator.ok()) << estimator.status();
  const std::vector<Eigen::Isometry3d> truth = ts::PoseSequence(kFrames, seed);
  std::vector<double> rotation, position;
  int failed = 0;
  Eigen::Isometry3d prior = ts::Perturb(truth[0], 0.02, 10.0 * kDeg, seed);
  for (int k = 0; k < kFrames; ++k) {
    const StereoImages images = renderer.Render({model, truth[static_cast<std::size_t>(k)], {}},
                                                seed * 1000 + static_cast<std::uint64_t>(k));
    const PoseEstimate estimate = (*estimator)->Estimate(FrameOf(images), prior);
    if (!estimate.ok()) {
      ++failed;
      std::printf("frame %d: %s: %s\n", k, std::string(PoseStatusName(estimate.status)).c_str(),
                  estimate.message.c_str());
    }
    rotation.push_back(ObservableOrientationError(
        estimate.X_W_O, truth[static_cast<std::size_t>(k)], (*estimator)->symmetry()));
    position.push_back(PositionError(estimate.X_W_O, truth[static_cast<std::size_t>(k)]));
    prior = estimate.X_W_O;
  }
  return Accumulate(rotation, position, failed);
}

void ExpectWithinPaperBounds(const Errors& e) {
  EXPECT_EQ(e.failed, 0);
  EXPECT_LE(e.max_rotation, kMaxOrientationError_rad);
  EXPECT_LE(e.mean_rotation, kMeanOrientationError_rad);
  EXPECT_LE(e.max_position, kMaxPositionError_m);
  EXPECT_LE(e.mean_position, kMeanPositionError_m);
}

// The disk of Fig. 8, tracked over 30 frames (axis-direction error: its turn is unobservable).
TEST(PoseEstimatorTest, TracksDiskWithinPaperBounds) {
  ExpectWithinPaperBounds(TrackSequence(ts::Disk(), 11));
}

// The recipient-sized cylinder of Fig. 9 (axis-direction error, sign-free).
TEST(PoseEstimatorTest, TracksCylinderWithinPaperBounds) {
  ExpectWithinPaperBounds(TrackSequence(ts::Cylinder(), 12));
}

// The YCB mustard bottle, no symmetry: the full orientation error.
TEST(PoseEstimatorTest, TracksMustardBottleWithinPaperBounds) {
  ExpectWithinPaperBounds(TrackSequence(ts::MustardBottle(), 13));
}

// From the truth moved 20 mm and turned 10 degrees, each of eight frames converges to within
// the paper's maximum errors (the cylinder: axis error; the bottle: full orientation).
TEST(PoseEstimatorTest, RecoversFrom20mmAnd10DegreeInitialError) {
  for (const auto& model : {ts::Cylinder(), ts::MustardBottle()}) {
    const StereoCalibration rig = ts::TestRig();
    const SyntheticStereoRenderer renderer(rig, {.supersampling = 4, .noise_stddev = kNoise_grey});
    auto estimator = *StereoPoseEstimator::Create(rig, model);
    const std::vector<Eigen::Isometry3d> truth = ts::PoseSequence(8, 21);
    for (std::size_t k = 0; k < truth.size(); ++k) {
      const StereoImages images = renderer.Render({model, truth[k], {}}, 500 + k);
      const Eigen::Isometry3d prior = ts::Perturb(truth[k], 0.02, 10.0 * kDeg, 900 + k);
      const PoseEstimate estimate = estimator->Estimate(FrameOf(images), prior);
      EXPECT_TRUE(estimate.ok()) << estimate.message;
      EXPECT_LE(ObservableOrientationError(estimate.X_W_O, truth[k], estimator->symmetry()),
                kMaxOrientationError_rad);
      EXPECT_LE(PositionError(estimate.X_W_O, truth[k]), kMaxPositionError_m);
    }
  }
}

// With no prior the coarse start (triangulated blobs, orientation hypotheses) finds the pose.
TEST(PoseEstimatorTest, CoarseStartFindsThePoseWithoutPrior) {
  for (const auto& model : {ts::Disk(), ts::Cylinder(), ts::MustardBottle()}) {
    const StereoCalibration rig = ts::TestRig();
    const SyntheticStereoRenderer renderer(rig, {.supersampling = 4, .noise_stddev = kNoise_grey});
    auto estimator = *StereoPoseEstimator::Create(rig, model);
    const std::vector<Eigen::Isometry3d> truth = ts::PoseSequence(3, 31);
    for (std::size_t k = 0; k < truth.size(); ++k) {
      const StereoImages images = renderer.Render({model, truth[k], {}}, 700 + k);
      const PoseEstimate estimate = estimator->Estimate(FrameOf(images));
      EXPECT_TRUE(estimate.ok()) << estimate.message;
      EXPECT_TRUE(estimate.coarse_start);
      EXPECT_LE(ObservableOrientationError(estimate.X_W_O, truth[k], estimator->symmetry()),
                kMaxOrientationError_rad);
      EXPECT_LE(PositionError(estimate.X_W_O, truth[k]), kMaxPositionError_m);
    }
  }
}

// Track() starts by itself and then follows the sequence from its own last pose.
TEST(PoseEstimatorTest, TrackFollowsFromItsLastPose) {
  const auto model = ts::Cylinder();
  const StereoCalibration rig = ts::TestRig();
  const SyntheticStereoRenderer renderer(rig, {.supersampling = 4, .noise_stddev = kNoise_grey});
  auto estimator = *StereoPoseEstimator::Create(rig, model);
  // The first 6 frames of a 30-frame sequence (about 5 mm and 1.5 degrees apart).
  std::vector<Eigen::Isometry3d> truth = ts::PoseSequence(kFrames, 41);
  truth.resize(6);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const PoseEstimate estimate =
        estimator->Track(FrameOf(renderer.Render({model, truth[k], {}}, k)));
    ASSERT_TRUE(estimate.ok()) << "frame " << k << ": " << estimate.message << " axis error "
                               << AxisError(estimate.X_W_O, truth[k]) / kDeg << " deg";
    EXPECT_EQ(estimate.coarse_start, k == 0);
    EXPECT_LE(PositionError(estimate.X_W_O, truth[k]), kMaxPositionError_m);
  }
  ASSERT_TRUE(estimator->tracked_X_W_O().has_value());
  estimator->ResetTracking();
  EXPECT_FALSE(estimator->tracked_X_W_O().has_value());
}

// Client masks (are_masks) go straight to the fit.
TEST(PoseEstimatorTest, EstimatesFromClientMasks) {
  const auto model = ts::Disk();
  const StereoCalibration rig = ts::TestRig();
  const SyntheticStereoRenderer renderer(rig);
  auto estimator = *StereoPoseEstimator::Create(rig, model);
  const Eigen::Isometry3d truth = ts::PoseSequence(1, 51)[0];
  const Scene scene{model, truth, {}};
  StereoFrame frame;
  frame.left = renderer.RenderObjectMask(rig.left, rig.X_W_Cl, scene);
  frame.right = renderer.RenderObjectMask(rig.right, rig.X_W_Cr(), scene);
  frame.are_masks = true;
  const PoseEstimate estimate = estimator->Estimate(frame, ts::Perturb(truth, 0.01, 5.0 * kDeg, 3));
  ASSERT_TRUE(estimate.ok()) << estimate.message;
  EXPECT_LE(AxisError(estimate.X_W_O, truth), kMaxOrientationError_rad);
  EXPECT_LE(PositionError(estimate.X_W_O, truth), kMaxPositionError_m);
}

class BadFrameTest : public ::testing::Test {
 protected:
  void SetUp() override {
    estimator_ = *StereoPoseEstimator::Create(rig_, model_);
    good_ = FrameOf(SyntheticStereoRenderer(rig_).Render({model_, truth_, {}}));
  }
  const std::shared_ptr<const geometry::ObjectModel> model_ = ts::Cylinder();
  const StereoCalibration rig_ = ts::TestRig();
  const Eigen::Isometry3d truth_ = ts::PoseSequence(1, 61)[0];
  std::unique_ptr<StereoPoseEstimator> estimator_;
  StereoFrame good_;
};

// An image of the wrong size is kInvalidInput naming the image and both sizes.
TEST_F(BadFrameTest, WrongSizeIsInvalidInput) {
  StereoFrame frame = good_;
  frame.right = MakeImage(320, 240, 3, 200);
  const PoseEstimate estimate = estimator_->Estimate(frame, truth_);
  EXPECT_EQ(estimate.status, PoseStatus::kInvalidInput);
  EXPECT_NE(estimate.message.find("right image size 320x240"), std::string::npos)
      << estimate.message;
  EXPECT_NE(estimate.message.find("640x480"), std::string::npos);
}

// An image that failed to decode (left empty by the caller) is kInvalidInput.
TEST_F(BadFrameTest, UndecodedImageIsInvalidInput) {
  StereoFrame frame = good_;
  const absl::StatusOr<Image> decoded = DecodeImage("\x89PNG garbage");
  ASSERT_FALSE(decoded.ok());
  frame.left = Image{};
  const PoseEstimate estimate = estimator_->Estimate(frame);
  EXPECT_EQ(estimate.status, PoseStatus::kInvalidInput);
  EXPECT_NE(estimate.message.find("left image"), std::string::npos) << estimate.message;
}

// A calibration sent with the frame that breaks an invariant is kInvalidInput, named.
TEST_F(BadFrameTest, InconsistentCalibrationIsInvalidInput) {
  StereoFrame frame = good_;
  frame.calibration = rig_;
  frame.calibration->right.K(1, 1) = 0.0;
  const PoseEstimate estimate = estimator_->Estimate(frame, truth_);
  EXPECT_EQ(estimate.status, PoseStatus::kInvalidInput);
  EXPECT_NE(estimate.message.find("K_right fy = 0"), std::string::npos) << estimate.message;
  frame.calibration = rig_;
  frame.calibration->left.width = 320;  // sizes no longer match the images or each other
  EXPECT_EQ(estimator_->Estimate(frame, truth_).status, PoseStatus::kInvalidInput);
}

// A prior that places the object outside the images is kOutOfView.
TEST_F(BadFrameTest, PriorOutOfViewIsOutOfView) {
  Eigen::Isometry3d away = truth_;
  away.translation() += rig_.X_W_Cl.linear() * Eigen::Vector3d(2.0, 0.0, 0.0);
  const PoseEstimate estimate = estimator_->Estimate(good_, away);
  EXPECT_EQ(estimate.status, PoseStatus::kOutOfView);
  Eigen::Isometry3d behind = truth_;
  behind.translation() = rig_.X_W_Cl * Eigen::Vector3d(0.0, 0.0, -0.5);
  EXPECT_EQ(estimator_->Estimate(good_, behind).status, PoseStatus::kOutOfView);
}

// Images without the object are kNoObjectFound (coarse start) or not kOk (from a prior).
TEST_F(BadFrameTest, EmptyImagesFindNoObject) {
  StereoFrame empty;
  empty.left = MakeImage(640, 480, 3, 200);
  empty.right = empty.left;
  const PoseEstimate coarse = estimator_->Estimate(empty);
  EXPECT_EQ(coarse.status, PoseStatus::kNoObjectFound);
  EXPECT_NE(coarse.message.find("left image"), std::string::npos) << coarse.message;
  const PoseEstimate tracked = estimator_->Estimate(empty, truth_);
  EXPECT_FALSE(tracked.ok());
  EXPECT_EQ(tracked.status, PoseStatus::kDidNotConverge);
}

// A non-rigid prior is refused, not used.
TEST_F(BadFrameTest, NonRigidPriorIsInvalidInput) {
  Eigen::Isometry3d bad = truth_;
  bad.linear() *= 2.0;
  EXPECT_EQ(estimator_->Estimate(good_, bad).status, PoseStatus::kInvalidInput);
}

// Create refuses a null model and bad options with the option's name.
TEST(PoseEstimatorTest, CreateValidatesItsInputs) {
  EXPECT_FALSE(StereoPoseEstimator::Create(ts::TestRig(), nullptr).ok());
  PoseEstimatorOptions options;
  options.huber_px = -1.0;
  const auto bad = StereoPoseEstimator::Create(ts::TestRig(), ts::Disk(), options);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("huber_px = -1"), std::string_view::npos);
}

// A rig with lens distortion (both cameras, radial and tangential) is handled in projection:
// a tracked cylinder stays within the paper's maximum errors (axis error).
TEST(PoseEstimatorTest, TracksThroughLensDistortion) {
  StereoCalibration rig = ts::TestRig();
  rig.left.distortion = {-0.05, 0.01, 0.0005, -0.0003, 0.0};
  rig.right.distortion = {-0.04, 0.008, -0.0002, 0.0004, 0.0};
  const auto model = ts::Cylinder();
  const SyntheticStereoRenderer renderer(rig, {.supersampling = 4, .noise_stddev = kNoise_grey});
  auto estimator = *StereoPoseEstimator::Create(rig, model);
  std::vector<Eigen::Isometry3d> truth = ts::PoseSequence(kFrames, 71);
  truth.resize(10);
  Eigen::Isometry3d prior = ts::Perturb(truth[0], 0.01, 5.0 * kDeg, 71);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const PoseEstimate estimate =
        estimator->Estimate(FrameOf(renderer.Render({model, truth[k], {}}, 300 + k)), prior);
    ASSERT_TRUE(estimate.ok()) << estimate.message;
    EXPECT_LE(AxisError(estimate.X_W_O, truth[k]), kMaxOrientationError_rad);
    EXPECT_LE(PositionError(estimate.X_W_O, truth[k]), kMaxPositionError_m);
    prior = estimate.X_W_O;
  }
}

// The open hand between the camera and the cylinder hides part of its outline (the hand's
// colour segments as background); the fit still holds within the paper's maximum errors.
TEST(PoseEstimatorTest, HandOcclusionKeepsTheFitWithinBounds) {
  const StereoCalibration rig = ts::TestRig();
  const auto model = ts::Cylinder();
  const SyntheticStereoRenderer renderer(rig, {.supersampling = 4, .noise_stddev = kNoise_grey});
  auto estimator = *StereoPoseEstimator::Create(rig, model);
  std::vector<Eigen::Isometry3d> truth = ts::PoseSequence(kFrames, 81);
  truth.resize(8);
  HandPose hand;
  hand.model = std::make_shared<const hand::BarrettHandModel>(hand::BarrettHandModel::Builtin());
  Eigen::Isometry3d prior = ts::Perturb(truth[0], 0.005, 3.0 * kDeg, 81);
  int occluded_frames = 0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    // The palm 0.2 m in front of the object towards the camera, 7 cm above it in the image, facing
    // it.
    const Eigen::Vector3d p_W = truth[k].translation();
    const Eigen::Vector3d c_W = rig.X_W_Cl.translation();
    const Eigen::Vector3d toward = (p_W - c_W).normalized();
    hand.X_W_H.linear() =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), toward).toRotationMatrix();
    hand.X_W_H.translation() =
        p_W - 0.2 * toward - 0.07 * (rig.X_W_Cl.linear() * Eigen::Vector3d::UnitY());
    const Scene scene{model, truth[k], hand};
    const StereoImages images = renderer.Render(scene, 400 + k);
    const Image mask = renderer.RenderObjectMask(rig.left, rig.X_W_Cl, scene);
    int object_pixels = 0, visible = 0;
    for (int y = 0; y < mask.height; ++y) {
      for (int x = 0; x < mask.width; ++x) {
        object_pixels += mask.at(x, y) == 255;
        visible += mask.at(x, y) == 255 && images.left.at(x, y, 0) < 60;
      }
    }
    occluded_frames += visible < 0.95 * object_pixels;
    const PoseEstimate estimate = estimator->Estimate(FrameOf(images), prior);
    ASSERT_TRUE(estimate.ok()) << "frame " << k << ": " << estimate.message;
    EXPECT_LE(AxisError(estimate.X_W_O, truth[k]), kMaxOrientationError_rad) << "frame " << k;
    EXPECT_LE(PositionError(estimate.X_W_O, truth[k]), kMaxPositionError_m) << "frame " << k;
    prior = estimate.X_W_O;
  }
  EXPECT_GT(occluded_frames, 4);  // the test really occludes
}

}  // namespace
}  // namespace graspd::vision
