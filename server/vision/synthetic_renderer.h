// graspd/server/vision/synthetic_renderer.h: stereo images of a simulated scene (an object,
// optionally the BH8 hand), for closed-loop tests, the Servo RPC's simulated camera and the
// pose estimator's accuracy tests.
//
// Model. Flat-shaded silhouettes: every pixel shows the background colour, the object
// colour or the hand colour, by a z-buffer over triangles. Each pixel is the mean of
// supersampling x supersampling samples on a regular sub-pixel grid (sample centres at
// (i + 0.5) / n - 0.5 for i = 0..n-1 around the pixel centre), so an edge pixel's level is
// its covered fraction up to 1 / n^2: edges are unbiased to well under 0.1 px for n >= 4.
// Then optional i.i.d. Gaussian noise (standard deviation noise_stddev grey levels, from
// `seed`, the same image for the same seed), rounded and clamped to 0..255.
// Projection: the calibration's pinhole + distortion model applied to the mesh vertices
// (stereo_calibration.h); straight edges between projected vertices, which is exact without
// distortion and within the curvature of one triangle edge with it.
// Frames: X_W_O object in world, X_W_H palm in world (the hand model's frame "W" is the palm,
// server/hand/barrett_hand_model.h), cameras from the calibration's X_W_Cl, X_W_Cr.
// Thread-safety: const after construction; Render may run concurrently.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "server/geometry/mesh.h"
#include "server/geometry/object_model.h"
#include "server/hand/barrett_hand_model.h"
#include "server/hand/hand_state.h"
#include "server/vision/image.h"
#include "server/vision/stereo_calibration.h"

namespace graspd::vision {

struct StereoImages {
  Image left;
  Image right;
};

struct RenderOptions {
  int supersampling = 4;      // samples per pixel side, in [1, 16]
  double noise_stddev = 0.0;  // grey levels
  int channels = 3;           // 3 BGR or 1 grey
  Eigen::Vector3d background_bgr{200.0, 200.0, 200.0};
  Eigen::Vector3d object_bgr{40.0, 60.0, 200.0};
  Eigen::Vector3d hand_bgr{90.0, 90.0, 90.0};
};

// The hand in the scene: the palm pose in W and a joint state (kinematics.h); the finger links
// are drawn as 12 mm-radius cylinders along the segments knuckle - J2 - J3 - distal end
// (server/hand/kinematics.h), the palm as a cylinder of the model's palm radius, 80 mm deep
// below the palm face. A silhouette stand-in, not the BH8's shape.
struct HandPose {
  std::shared_ptr<const hand::BarrettHandModel> model;
  hand::HandState state;
  Eigen::Isometry3d X_W_H = Eigen::Isometry3d::Identity();
};

struct Scene {
  std::shared_ptr<const geometry::ObjectModel> object;  // may be null: background (and hand) only
  Eigen::Isometry3d X_W_O = Eigen::Isometry3d::Identity();
  std::optional<HandPose> hand;
};

class SyntheticStereoRenderer {
 public:
  // @throws std::invalid_argument if the calibration does not validate or the options are out
  //         of range (supersampling, channels, colours in [0, 255], noise finite >= 0).
  SyntheticStereoRenderer(const StereoCalibration& calibration, const RenderOptions& options = {});

  const StereoCalibration& calibration() const { return calibration_; }
  const RenderOptions& options() const { return options_; }

  // Both views; the right image's noise uses seed + 1 so the two are independent.
  StereoImages Render(const Scene& scene, std::uint64_t seed = 0) const;
  // One view from a camera with the given intrinsics at X_W_C.
  Image RenderView(const CameraIntrinsics& camera, const Eigen::Isometry3d& X_W_C,
                   const Scene& scene, std::uint64_t seed = 0) const;
  // The exact coverage mask (0..255, no noise) of the object alone in one view, ignoring the
  // hand: for tests of segmentation and of the estimator on client masks.
  Image RenderObjectMask(const CameraIntrinsics& camera, const Eigen::Isometry3d& X_W_C,
                         const Scene& scene) const;

 private:
  StereoCalibration calibration_;
  RenderOptions options_;
  geometry::TriangleMesh link_mesh_;  // unit capsule for finger links
  geometry::TriangleMesh palm_mesh_;
};

}  // namespace graspd::vision
