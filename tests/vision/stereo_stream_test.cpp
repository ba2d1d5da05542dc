// Tests of server/vision/stereo_stream.h and object_description.h: the recorded stream folder
// of formats/stereo-stream.md, written and read back.
#include "server/vision/stereo_stream.h"

#include <gtest/gtest.h>

#include <fstream>

#include "server/vision/synthetic_renderer.h"
#include "tests/vision/synthetic_sequence.h"

namespace graspd::vision {
namespace {

namespace ts = test_scenes;

std::filesystem::path FreshDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("graspd_vision_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

// Three frames with truth written by the writer read back identically, in the documented files.
TEST(StereoStreamTest, WriteThenReadRoundTrip) {
  const std::filesystem::path dir = FreshDir("round_trip");
  const StereoCalibration rig = ts::TestRig();
  ObjectDescription object;
  object.type = ObjectType::kCylinder;
  object.radius_m = 0.035;
  object.height_m = 0.12;
  object.colour_bgr = Eigen::Vector3d(40, 60, 200);
  auto writer = StereoStreamWriter::Create(dir, rig, object);
  ASSERT_TRUE(writer.ok()) << writer.status();
  const auto model = *BuildObjectModel(object);
  const SyntheticStereoRenderer renderer(rig, {.supersampling = 2, .noise_stddev = 1.0});
  const std::vector<Eigen::Isometry3d> truth = ts::PoseSequence(3, 4);
  std::vector<StereoImages> written;
  for (int k = 0; k < 3; ++k) {
    written.push_back(renderer.Render({model, truth[static_cast<std::size_t>(k)], {}}, k));
    ASSERT_TRUE(writer
                    ->Append(written.back().left, written.back().right,
                             PoseRecord{k, 0.1 * k, truth[static_cast<std::size_t>(k)]})
                    .ok());
  }
  for (const char* file :
       {"calibration.yaml", "object.yaml", "left/000002.png", "right/000000.png", "truth.jsonl"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / file)) << file;
  }
  const absl::StatusOr<StereoStreamReader> reader = StereoStreamReader::Open(dir);
  ASSERT_TRUE(reader.ok()) << reader.status();
  EXPECT_EQ(reader->frame_count(), 3);
  EXPECT_EQ(reader->calibration().X_W_Cl.matrix(), rig.X_W_Cl.matrix());
  EXPECT_EQ(reader->object().type, ObjectType::kCylinder);
  EXPECT_EQ(reader->object().radius_m, 0.035);
  EXPECT_EQ(*reader->object().colour_bgr, Eigen::Vector3d(40, 60, 200));
  ASSERT_EQ(reader->truth().size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const absl::StatusOr<StereoFrame> frame = reader->ReadFrame(k);
    ASSERT_TRUE(frame.ok()) << frame.status();
    EXPECT_EQ(frame->left.data, written[static_cast<std::size_t>(k)].left.data);
    EXPECT_EQ(frame->right.data, written[static_cast<std::size_t>(k)].right.data);
    EXPECT_EQ(reader->truth()[static_cast<std::size_t>(k)].X_W_O.matrix(),
              truth[static_cast<std::size_t>(k)].matrix());
    EXPECT_EQ(reader->truth()[static_cast<std::size_t>(k)].t_s, 0.1 * k);
  }
  EXPECT_FALSE(reader->ReadFrame(3).ok());
  EXPECT_TRUE(reader->BuildModel().ok());
  std::filesystem::remove_all(dir);
}

// A gap in the numbering is refused at Open, naming the missing frame.
TEST(StereoStreamTest, GapInFramesIsAnError) {
  const std::filesystem::path dir = FreshDir("gap");
  auto writer = *StereoStreamWriter::Create(dir, ts::TestRig(), ObjectDescription{});
  const Image image = MakeImage(640, 480, 1, 128);
  ASSERT_TRUE(writer.Append(image, image).ok());
  ASSERT_TRUE(writer.Append(image, image).ok());
  std::filesystem::rename(dir / "left" / "000001.png", dir / "left" / "000005.png");
  const auto reader = StereoStreamReader::Open(dir);
  ASSERT_FALSE(reader.ok());
  EXPECT_NE(reader.status().message().find("000001.png is missing"), std::string_view::npos)
      << reader.status();
  std::filesystem::remove_all(dir);
}

// The writer refuses an image whose size differs from the calibration.
TEST(StereoStreamTest, WriterChecksImageSize) {
  const std::filesystem::path dir = FreshDir("size");
  auto writer = *StereoStreamWriter::Create(dir, ts::TestRig(), ObjectDescription{});
  const Image small = MakeImage(320, 240, 3);
  const absl::Status status = writer.Append(small, small);
  EXPECT_NE(status.message().find("left image size 320x240"), std::string_view::npos) << status;
  std::filesystem::remove_all(dir);
}

// A truth line parses back to the same numbers; malformed lines are refused by rule.
TEST(StereoStreamTest, PoseJsonLineRoundTripAndErrors) {
  const PoseRecord record{7, 0.25, ts::PoseSequence(1, 9)[0]};
  const std::string line = FormatPoseJsonLine(record);
  const absl::StatusOr<PoseRecord> parsed = ParsePoseJsonLine(line);
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_EQ(parsed->frame, 7);
  EXPECT_EQ(parsed->X_W_O.matrix(), record.X_W_O.matrix());
  EXPECT_FALSE(ParsePoseJsonLine("{\"frame\": 0, \"X_W_O\": [1, 2]}").ok());
  EXPECT_FALSE(ParsePoseJsonLine("not json").ok());
  const auto scaled =
      ParsePoseJsonLine("{\"frame\": 0, \"X_W_O\": [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}");
  ASSERT_FALSE(scaled.ok());
  EXPECT_NE(scaled.status().message().find("orthonormal"), std::string_view::npos);
}

// object.yaml round trips for each type; bad values are refused by field.
TEST(ObjectDescriptionTest, YamlRoundTripAndValidation) {
  ObjectDescription box;
  box.type = ObjectType::kBox;
  box.size_m = Eigen::Vector3d(0.05, 0.07, 0.2);
  const auto parsed = ParseObjectYaml(*FormatObjectYaml(box));
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_EQ(parsed->type, ObjectType::kBox);
  EXPECT_EQ(parsed->size_m, box.size_m);
  ObjectDescription mesh;
  mesh.type = ObjectType::kMesh;
  mesh.file = "bottle.stl";
  mesh.scale = 0.001;
  const auto mesh_parsed = ParseObjectYaml(*FormatObjectYaml(mesh));
  ASSERT_TRUE(mesh_parsed.ok());
  EXPECT_EQ(mesh_parsed->file, "bottle.stl");
  EXPECT_EQ(mesh_parsed->scale, 0.001);
  ObjectDescription bad;
  bad.radius_m = -1.0;
  EXPECT_NE(ValidateObjectDescription(bad).message().find("radius_m = -1"), std::string_view::npos);
  const auto unknown = ParseObjectYaml("%YAML:1.0\n---\ntype: torus\n");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("torus"), std::string_view::npos);
  EXPECT_EQ(SymmetryOf(ObjectType::kDisk), ObjectSymmetry::kAxialZ);
  EXPECT_EQ(SymmetryOf(*ts::Cylinder()), ObjectSymmetry::kAxialZ);
  EXPECT_EQ(SymmetryOf(*BuildObjectModel(box).value()), ObjectSymmetry::kNone);
}

// A mesh object is loaded relative to the stream folder and scaled to metres.
TEST(ObjectDescriptionTest, BuildsScaledMeshRelativeToTheFolder) {
  ObjectDescription mesh;
  mesh.type = ObjectType::kMesh;
  mesh.file = "mustard_bottle/nontextured.stl";
  mesh.scale = 0.5;
  const auto model = BuildObjectModel(mesh, ::graspd::testing::DatasetsDir() / "ycb");
  ASSERT_TRUE(model.ok()) << model.status();
  const geometry::Aabb& box = (*model)->bounding_box();
  EXPECT_NEAR((box.max_O - box.min_O).z(), 0.5 * 0.191, 2e-3);  // README extent, halved
  mesh.file = "no_such_file.stl";
  EXPECT_FALSE(BuildObjectModel(mesh, "/nonexistent").ok());
}

}  // namespace
}  // namespace graspd::vision
