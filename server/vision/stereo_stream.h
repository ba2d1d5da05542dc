// graspd/server/vision/stereo_stream.h: a recorded stereo stream folder, read and written
// exactly as /work/shared/formats/stereo-stream.md lays it out:
//   DIR/calibration.yaml   stereo_calibration.h
//   DIR/object.yaml        object_description.h
//   DIR/left/000000.png    8-bit grey or BGR, numbered from 0 without gaps (6 digits)
//   DIR/right/000000.png   same numbers
//   DIR/truth.jsonl        optional: {"frame": 0, "t_s": 0.0, "X_W_O": [16 numbers]} per line,
//                          X_W_O row-major 4x4 (metres), in frame order
// Estimates are reported in the same line form (FormatPoseJsonLine) so that the two files
// compare line by line (pose_error.h).
// Errors: absl::Status naming the file, the value and the rule; a missing right image for a
// left one, a gap in the numbering or a truth line out of order is InvalidArgument at Open.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "server/vision/image.h"
#include "server/vision/object_description.h"
#include "server/vision/pose_estimator.h"
#include "server/vision/stereo_calibration.h"

namespace graspd::vision {

struct PoseRecord {
  int frame = 0;
  double t_s = 0.0;
  Eigen::Isometry3d X_W_O = Eigen::Isometry3d::Identity();
};

// One truth.jsonl line (no newline) and back. Parse checks the keys, 16 finite numbers, a
// last row (0 0 0 1) and an orthonormal rotation (kRotationTolerance).
std::string FormatPoseJsonLine(const PoseRecord& record);
absl::StatusOr<PoseRecord> ParsePoseJsonLine(std::string_view line);

// The frame file name: 6-digit zero-padded index and ".png" ("000042.png").
std::string FrameFileName(int index);

class StereoStreamReader {
 public:
  // Reads calibration.yaml, object.yaml, counts the frames and reads truth.jsonl if present.
  static absl::StatusOr<StereoStreamReader> Open(const std::filesystem::path& dir);

  const std::filesystem::path& dir() const { return dir_; }
  const StereoCalibration& calibration() const { return calibration_; }
  const ObjectDescription& object() const { return object_; }
  int frame_count() const { return frame_count_; }
  const std::vector<PoseRecord>& truth() const { return truth_; }  // empty if no truth.jsonl

  // The two images of frame `index` (not masks). InvalidArgument for an index outside
  // [0, frame_count), or an undecodable image (the file is named).
  absl::StatusOr<StereoFrame> ReadFrame(int index) const;
  // BuildObjectModel(object(), dir()).
  absl::StatusOr<std::shared_ptr<const geometry::ObjectModel>> BuildModel() const;

 private:
  std::filesystem::path dir_;
  StereoCalibration calibration_;
  ObjectDescription object_;
  int frame_count_ = 0;
  std::vector<PoseRecord> truth_;
};

class StereoStreamWriter {
 public:
  // Creates dir (and left/, right/) if needed, writes calibration.yaml and object.yaml.
  // FailedPrecondition if dir already holds frames; InvalidArgument if either does not validate.
  static absl::StatusOr<StereoStreamWriter> Create(const std::filesystem::path& dir,
                                                   const StereoCalibration& calibration,
                                                   const ObjectDescription& object);

  // Writes left/NNNNNN.png and right/NNNNNN.png for the next index and, when given, a truth
  // line (its frame number must be that index). InvalidArgument if an image is invalid or its
  // size differs from the calibration's.
  absl::Status Append(const Image& left, const Image& right,
                      const std::optional<PoseRecord>& truth = std::nullopt);
  int frame_count() const { return frame_count_; }

 private:
  StereoStreamWriter(std::filesystem::path dir, const StereoCalibration& calibration);
  std::filesystem::path dir_;
  StereoCalibration calibration_;
  int frame_count_ = 0;
};

}  // namespace graspd::vision
