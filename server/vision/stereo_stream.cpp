// graspd/server/vision/stereo_stream.cpp: the recorded stream folder.
#include "server/vision/stereo_stream.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "server/common/strings.h"

namespace graspd::vision {
namespace {

constexpr int kMaxFrames = 1'000'000;  // six digits

absl::StatusOr<std::string> ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(Cat(path.string(), ": cannot open"));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

absl::Status WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) return absl::InternalError(Cat(path.string(), ": cannot write"));
  return absl::OkStatus();
}

absl::Status Prefix(const absl::Status& status, const std::filesystem::path& path) {
  return absl::Status(status.code(), Cat(path.string(), ": ", status.message()));
}

}  // namespace

std::string FrameFileName(int index) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.png", index);
  return name;
}

std::string FormatPoseJsonLine(const PoseRecord& record) {
  nlohmann::json line;
  line["frame"] = record.frame;
  line["t_s"] = record.t_s;
  nlohmann::json X = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c)
      X.push_back(record.X_W_O.matrix()(r, c));
  }
  line["X_W_O"] = X;
  return line.dump();
}

absl::StatusOr<PoseRecord> ParsePoseJsonLine(std::string_view text) {
  const nlohmann::json line = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (line.is_discarded() || !line.is_object()) {
    return absl::InvalidArgumentError("truth line: not a JSON object");
  }
  PoseRecord record;
  if (!line.contains("frame") || !line["frame"].is_number_integer()) {
    return absl::InvalidArgumentError("truth line frame: must be an integer");
  }
  record.frame = line["frame"].get<int>();
  if (line.contains("t_s")) {
    if (!line["t_s"].is_number())
      return absl::InvalidArgumentError("truth line t_s: must be a number");
    record.t_s = line["t_s"].get<double>();
  }
  if (!line.contains("X_W_O") || !line["X_W_O"].is_array() || line["X_W_O"].size() != 16) {
    return absl::InvalidArgumentError("truth line X_W_O: must be an array of 16 numbers");
  }
  Eigen::Matrix4d X;
  for (int k = 0; k < 16; ++k) {
    const nlohmann::json& v = line["X_W_O"][static_cast<std::size_t>(k)];
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      return absl::InvalidArgumentError(Cat("truth line X_W_O[", k, "]: must be a finite number"));
    }
    X(k / 4, k % 4) = v.get<double>();
  }
  if (X.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    return absl::InvalidArgumentError("truth line X_W_O: last row must be (0 0 0 1)");
  }
  const Eigen::Matrix3d R = X.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() >
          kRotationTolerance ||
      std::abs(R.determinant() - 1.0) > kRotationTolerance) {
    return absl::InvalidArgumentError(
        Cat("truth line X_W_O: rotation must be orthonormal within ", kRotationTolerance));
  }
  record.X_W_O.matrix() = X;
  return record;
}

absl::StatusOr<StereoStreamReader> StereoStreamReader::Open(const std::filesystem::path& dir) {
  StereoStreamReader reader;
  reader.dir_ = dir;
  absl::StatusOr<StereoCalibration> calibration =
      ReadStereoCalibrationFile(dir / "calibration.yaml");
  if (!calibration.ok()) return calibration.status();
  reader.calibration_ = *calibration;
  absl::StatusOr<std::string> object_text = ReadText(dir / "object.yaml");
  if (!object_text.ok()) return object_text.status();
  absl::StatusOr<ObjectDescription> object = ParseObjectYaml(*object_text);
  if (!object.ok()) return Prefix(object.status(), dir / "object.yaml");
  reader.object_ = *object;
  // Frames are numbered from 0 without gaps: count until the first missing left image, then
  // check that nothing lies beyond and that every left image has its right one.
  int count = 0;
  while (count < kMaxFrames && std::filesystem::exists(dir / "left" / FrameFileName(count)))
    ++count;
  for (const char* side : {"left", "right"}) {
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(dir / side, error)) {
      const std::string name = entry.path().filename().string();
      int index = -1;
      if (name.size() == 10 && name.ends_with(".png") &&
          std::sscanf(name.c_str(), "%6d", &index) == 1 && name == FrameFileName(index) &&
          index >= count) {
        return absl::InvalidArgumentError(Cat((dir / side / name).string(),
                                              ": frame numbers must run from 0 without gaps, but ",
                                              FrameFileName(count), " is missing from left/"));
      }
    }
    if (error)
      return absl::NotFoundError(Cat((dir / side).string(), ": cannot list: ", error.message()));
  }
  for (int i = 0; i < count; ++i) {
    if (!std::filesystem::exists(dir / "right" / FrameFileName(i))) {
      return absl::InvalidArgumentError(Cat((dir / "right" / FrameFileName(i)).string(),
                                            ": missing (left/", FrameFileName(i), " exists)"));
    }
  }
  reader.frame_count_ = count;
  if (std::filesystem::exists(dir / "truth.jsonl")) {
    std::ifstream in(dir / "truth.jsonl");
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      if (line.empty()) continue;
      absl::StatusOr<PoseRecord> record = ParsePoseJsonLine(line);
      if (!record.ok()) {
        return absl::InvalidArgumentError(
            Cat((dir / "truth.jsonl").string(), " line ", number, ": ", record.status().message()));
      }
      const int expected = static_cast<int>(reader.truth_.size());
      if (record->frame != expected) {
        return absl::InvalidArgumentError(Cat((dir / "truth.jsonl").string(), " line ", number,
                                              ": frame = ", record->frame, ": must be ", expected,
                                              " (one line per frame, in order)"));
      }
      reader.truth_.push_back(*record);
    }
  }
  return reader;
}

absl::StatusOr<StereoFrame> StereoStreamReader::ReadFrame(int index) const {
  if (index < 0 || index >= frame_count_) {
    return absl::InvalidArgumentError(
        Cat("frame index ", index, ": must be in [0, ", frame_count_, ")"));
  }
  StereoFrame frame;
  absl::StatusOr<Image> left = ReadImageFile(dir_ / "left" / FrameFileName(index));
  if (!left.ok()) return left.status();
  absl::StatusOr<Image> right = ReadImageFile(dir_ / "right" / FrameFileName(index));
  if (!right.ok()) return right.status();
  frame.left = *std::move(left);
  frame.right = *std::move(right);
  return frame;
}

absl::StatusOr<std::shared_ptr<const geometry::ObjectModel>> StereoStreamReader::BuildModel()
    const {
  return BuildObjectModel(object_, dir_);
}

StereoStreamWriter::StereoStreamWriter(std::filesystem::path dir,
                                       const StereoCalibration& calibration)
    : dir_(std::move(dir)), calibration_(calibration) {}

absl::StatusOr<StereoStreamWriter> StereoStreamWriter::Create(const std::filesystem::path& dir,
                                                              const StereoCalibration& calibration,
                                                              const ObjectDescription& object) {
  if (absl::Status s = ValidateStereoCalibration(calibration); !s.ok()) return s;
  absl::StatusOr<std::string> object_text = FormatObjectYaml(object);
  if (!object_text.ok()) return object_text.status();
  if (std::filesystem::exists(dir / "left" / FrameFileName(0))) {
    return absl::FailedPreconditionError(
        Cat(dir.string(), ": already holds frames (left/000000.png); write to an empty folder"));
  }
  std::error_code error;
  std::filesystem::create_directories(dir / "left", error);
  std::filesystem::create_directories(dir / "right", error);
  if (error) return absl::InternalError(Cat(dir.string(), ": cannot create: ", error.message()));
  if (absl::Status s = WriteStereoCalibrationFile(dir / "calibration.yaml", calibration); !s.ok()) {
    return s;
  }
  if (absl::Status s = WriteText(dir / "object.yaml", *object_text); !s.ok()) return s;
  std::filesystem::remove(dir / "truth.jsonl", error);
  return StereoStreamWriter(dir, calibration);
}

absl::Status StereoStreamWriter::Append(const Image& left, const Image& right,
                                        const std::optional<PoseRecord>& truth) {
  for (const auto& [image, side] : {std::pair{&left, "left"}, {&right, "right"}}) {
    if (absl::Status s = ValidateImage(*image, Cat(side, " image")); !s.ok()) return s;
    if (image->width != calibration_.image_width() ||
        image->height != calibration_.image_height()) {
      return absl::InvalidArgumentError(Cat(
          side, " image size ", image->width, "x", image->height, ": must match the calibration's ",
          calibration_.image_width(), "x", calibration_.image_height()));
    }
  }
  if (truth && truth->frame != frame_count_) {
    return absl::InvalidArgumentError(
        Cat("truth frame = ", truth->frame, ": must be the next frame index ", frame_count_));
  }
  if (absl::Status s = WriteImageFile(dir_ / "left" / FrameFileName(frame_count_), left); !s.ok()) {
    return s;
  }
  if (absl::Status s = WriteImageFile(dir_ / "right" / FrameFileName(frame_count_), right);
      !s.ok()) {
    return s;
  }
  if (truth) {
    std::ofstream out(dir_ / "truth.jsonl", std::ios::app);
    out << FormatPoseJsonLine(*truth) << "\n";
    if (!out) return absl::InternalError(Cat((dir_ / "truth.jsonl").string(), ": cannot write"));
  }
  ++frame_count_;
  return absl::OkStatus();
}

}  // namespace graspd::vision
