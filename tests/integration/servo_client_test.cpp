// `graspctl servo DIR` against a real graspd: a stereo stream recorded with server/vision's
// writer (rendered frames of a box, with truth.jsonl) is streamed, and every frame's JSON line
// carries an estimate near the truth.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "client/local_server.h"
#include "server/vision/object_description.h"
#include "server/vision/stereo_stream.h"
#include "server/vision/synthetic_renderer.h"
#include "tests/integration/plugin_dirs.h"

namespace graspd {
namespace {

namespace fs = std::filesystem;

// The estimator's accuracy on clean 320 x 240 renderings is well under a millimetre; 5 mm
// leaves room for the coarse start of the first frame.
constexpr double kPositionTol_m = 0.005;
constexpr int kFrames = 4;

// Records kFrames rendered frames of a 5 x 7 x 9 cm box moving 1 cm per frame along x.
std::vector<vision::PoseRecord> RecordStream(const fs::path& dir) {
  Eigen::Isometry3d X_W_Cl = Eigen::Isometry3d::Identity();
  X_W_Cl.linear() << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // x_C = x_W, y_C = -z_W, z_C = y_W
  X_W_Cl.translation() = Eigen::Vector3d(-0.05, -0.5, 0.0);
  const vision::StereoCalibration rig = vision::MakeParallelStereoRig(320, 240, 300.0, 0.1, X_W_Cl);
  vision::ObjectDescription box;
  box.type = vision::ObjectType::kBox;
  box.size_m = Eigen::Vector3d(0.05, 0.07, 0.09);
  absl::StatusOr<vision::StereoStreamWriter> writer =
      vision::StereoStreamWriter::Create(dir, rig, box);
  EXPECT_TRUE(writer.ok()) << writer.status();
  const auto model = *vision::BuildObjectModel(box);
  vision::SyntheticStereoRenderer renderer(rig);
  std::vector<vision::PoseRecord> truth;
  for (int i = 0; i < kFrames; ++i) {
    vision::PoseRecord r;
    r.frame = i;
    r.t_s = i / 30.0;
    r.X_W_O.translation() = Eigen::Vector3d(0.01 * i, 0.0, 0.0);
    vision::Scene scene;
    scene.object = model;
    scene.X_W_O = r.X_W_O;
    const vision::StereoImages images = renderer.Render(scene, static_cast<std::uint64_t>(i));
    EXPECT_TRUE(writer->Append(images.left, images.right, r).ok());
    truth.push_back(r);
  }
  return truth;
}

// `graspctl --server ADDRESS servo ARGS`: its JSON lines, and its exit status in *status.
std::vector<nlohmann::json> RunServo(const std::string& address, const std::string& args,
                                     int* status) {
  const std::string command = std::string(GRASPCTL) + " --server " + address + " servo " + args;
  std::vector<nlohmann::json> lines;
  FILE* out = popen(command.c_str(), "r");
  if (out == nullptr) return lines;
  char buffer[1 << 16];
  while (std::fgets(buffer, sizeof(buffer), out) != nullptr)
    lines.push_back(nlohmann::json::parse(buffer));
  *status = pclose(out);
  return lines;
}

// One JSON line per frame, an estimate within kPositionTol_m of the truth, then the end line.
TEST(ServoClient, StreamsARecordedFolderAsJsonLines) {
  const fs::path dir =
      fs::temp_directory_path() / ("graspd_servo_stream_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::vector<vision::PoseRecord> truth = RecordStream(dir);
  client::LocalServerOptions options;
  options.binary = GRASPD_BINARY;
  options.extra_args = {"--plugin-dir", PLUGIN_DIR, "--workers", "2"};
  client::LocalServer server(options);
  int status = -1;
  const std::vector<nlohmann::json> lines =
      RunServo(server.address(), dir.string() + " --style graspd.style.base_plane", &status);
  EXPECT_EQ(status, 0);
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kFrames + 1));
  for (int i = 0; i < kFrames; ++i) {
    const nlohmann::json& j = lines[static_cast<std::size_t>(i)];
    EXPECT_EQ(j["frame"], i);
    ASSERT_EQ(j["status"], "FRAME_STATUS_OK") << j.dump();
    const std::vector<double> X = j["X_W_O"].get<std::vector<double>>();
    ASSERT_EQ(X.size(), 16u);
    const Eigen::Vector3d p(X[3], X[7], X[11]);
    EXPECT_LT((p - truth[static_cast<std::size_t>(i)].X_W_O.translation()).norm(), kPositionTol_m)
        << "frame " << i;
  }
  EXPECT_TRUE(lines.back().contains("end"));
  EXPECT_EQ(lines.back()["end"]["frames_ok"], kFrames);
  fs::remove_all(dir);
}

// A controller that fails on its first two steps (tests/plugin/test_plugins/
// failing_controller.cpp): those frames say FRAME_STATUS_CONTROL_FAILED and why, and still carry
// the estimate; the later ones are OK, and the end counts only those.
TEST(ServoClient, ControllerFailuresAreNotOk) {
  const fs::path dir =
      fs::temp_directory_path() / ("graspd_servo_failing_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::vector<vision::PoseRecord> truth = RecordStream(dir / "stream");
  client::LocalServerOptions options;
  options.binary = GRASPD_BINARY;
  options.extra_args = {
      "--plugin-dir",
      integration::PluginDirWith(dir / "plugins", PLUGIN_DIR, FAILING_CONTROLLER).string(),
      "--workers", "1"};
  client::LocalServer server(options);
  int status = -1;
  const std::vector<nlohmann::json> lines =
      RunServo(server.address(),
               (dir / "stream").string() +
                   " --style graspd.style.base_plane --controller graspd.test.failing_controller",
               &status);
  fs::remove_all(dir);
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kFrames + 1));
  for (int i = 0; i < kFrames; ++i) {
    const nlohmann::json& j = lines[static_cast<std::size_t>(i)];
    EXPECT_EQ(j["status"], i < 2 ? "FRAME_STATUS_CONTROL_FAILED" : "FRAME_STATUS_OK") << j.dump();
    EXPECT_TRUE(j.contains("X_W_O")) << j.dump();
    EXPECT_EQ(j.contains("chosen_style"), i >= 2) << j.dump();
  }
  EXPECT_NE(lines[0]["message"].get<std::string>().find("lost its sensor"), std::string::npos);
  EXPECT_NE(lines[1]["message"].get<std::string>().find("chose target"), std::string::npos);
  EXPECT_EQ(lines.back()["end"]["frames_ok"], kFrames - 2);
}

}  // namespace
}  // namespace graspd
