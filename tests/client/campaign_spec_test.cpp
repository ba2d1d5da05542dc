// Tests of client/campaign_spec.h and client/request_parts.h: reading campaign files, and the
// errors for bad ones (each must name the key and the line).
#include "client/campaign_spec.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/client/test_support.h"

namespace graspd::client {
namespace {

using testing::TempDir;

CampaignSpec ParseText(const std::string& text, const std::string& base_dir = "") {
  return ParseCampaign(YamlValue::Parse(text, "campaign.yaml"), base_dir);
}

// Expects parsing `text` to fail with a message containing every one of `needles`.
void ExpectError(const std::string& text, const std::vector<std::string>& needles,
                 const std::string& base_dir = "") {
  try {
    ParseText(text, base_dir);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const YamlError& e) {
    for (const std::string& needle : needles) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
          << "message: " << e.what() << "\nexpected to contain: " << needle;
    }
  }
}

constexpr const char* kMinimal = R"(campaign: t
objects: [{name: ball, sphere: {radius_m: 0.04}}]
styles: [graspd.style.three_point]
)";

// The shipped quickstart file parses into its 6 objects and 3 styles with one lift protocol.
TEST(CampaignSpec, ReadsTheQuickstartFile) {
  CampaignSpec spec =
      LoadCampaignFile(std::string(GRASPD_SOURCE_DIR) + "/examples/campaigns/quickstart.yaml");
  EXPECT_EQ(spec.name, "quickstart");
  ASSERT_EQ(spec.objects.size(), 6u);
  ASSERT_EQ(spec.styles.size(), 3u);
  EXPECT_EQ(spec.styles[0].selection.plugin(), "graspd.style.three_point");
  EXPECT_EQ(spec.styles[1].selection.plugin(), "graspd.style.base_plane");
  EXPECT_EQ(spec.styles[2].selection.plugin(), "graspd.style.parallel");
  EXPECT_EQ(spec.friction, std::vector<double>{0.8});
  EXPECT_TRUE(spec.protocol.protocol.has_lift());
  EXPECT_EQ(spec.protocol.protocol.lift().lift_height_m(), 0.1);
  EXPECT_EQ(spec.objects[5].spec.parametric().named().name(), "paper_table1_plane");
}

// Absent optional keys take documented defaults: one identity pose, mu 0.8, lift, physics.
TEST(CampaignSpec, DefaultsForOptionalKeys) {
  CampaignSpec spec = ParseText(kMinimal);
  EXPECT_EQ(spec.poses.count, 1);
  EXPECT_EQ(spec.friction, std::vector<double>{0.8});
  EXPECT_TRUE(spec.protocol.protocol.has_lift());
  EXPECT_EQ(spec.mode, v1::EVALUATION_MODE_PHYSICS);
  EXPECT_EQ(spec.seed, 0u);
}

// Every shape key fills the matching oneof of ObjectSpec.
TEST(CampaignSpec, ReadsEveryShapeKind) {
  TempDir dir;
  dir.Write("part.stl", "solid x\nendsolid x\n");
  CampaignSpec spec = ParseText(R"(campaign: shapes
objects:
  - {sphere: {radius_m: 0.04}, mass_kg: 0.2}
  - {box: {size_m: [0.01, 0.02, 0.03]}, density_kg_m3: 700}
  - {cylinder: {radius_m: 0.03, height_m: 0.1}}
  - {capsule: {radius_m: 0.02, length_m: 0.05}}
  - {name: donut, surface: {name: torus, parameters: {major_radius_m: 0.05}}}
  - {name: dome, expression: {x: "0.04*s", y: "0", z: "a*t", parameters: {a: 0.1}}}
  - {mesh: {file: part.stl, scale_to_m: 0.001}}
  - {object_id: "sha256:abc"}
styles: [s]
)",
                                dir.path().string());
  ASSERT_EQ(spec.objects.size(), 8u);
  EXPECT_EQ(spec.objects[0].spec.primitive().sphere().radius_m(), 0.04);
  EXPECT_EQ(spec.objects[0].spec.mass_kg(), 0.2);
  EXPECT_EQ(spec.objects[1].spec.primitive().box().size_m().z(), 0.03);
  EXPECT_EQ(spec.objects[1].spec.density_kg_m3(), 700.0);
  EXPECT_EQ(spec.objects[2].spec.primitive().cylinder().height_m(), 0.1);
  EXPECT_EQ(spec.objects[3].spec.primitive().capsule().length_m(), 0.05);
  EXPECT_EQ(spec.objects[4].spec.parametric().named().parameters().at("major_radius_m"), 0.05);
  EXPECT_EQ(spec.objects[5].spec.parametric().expression().z(), "a*t");
  EXPECT_EQ(spec.objects[6].spec.mesh().format(), v1::MESH_FORMAT_STL);
  EXPECT_EQ(spec.objects[6].spec.mesh().scale_to_m(), 0.001);
  EXPECT_EQ(spec.objects[6].spec.mesh().data(), "solid x\nendsolid x\n");
  EXPECT_EQ(spec.objects[7].spec.object_id(), "sha256:abc");
  // Names default to the shape (sphere, box, ...) or the mesh file's stem.
  EXPECT_EQ(spec.objects[0].name, "sphere");
  EXPECT_EQ(spec.objects[6].name, "part");
  EXPECT_EQ(spec.objects[6].spec.name(), "part");
}

// A mesh is identified by its bytes, not where the file is: machines agree on the keys.
TEST(CampaignSpec, MeshCanonicalFormIsItsContent) {
  TempDir a, b;
  a.Write("m.stl", "solid same\nendsolid same\n");
  b.Write("m.stl", "solid same\nendsolid same\n");
  const std::string text = "campaign: t\nobjects: [{mesh: m.stl}]\nstyles: [s]\n";
  CampaignSpec from_a = ParseText(text, a.path().string());
  CampaignSpec from_b = ParseText(text, b.path().string());
  EXPECT_EQ(from_a.objects[0].canonical, from_b.objects[0].canonical);
  EXPECT_EQ(from_a.objects[0].canonical["mesh"]["sha256"].get<std::string>().size(), 64u);
  EXPECT_FALSE(from_a.objects[0].canonical.dump().find(a.path().string()) != std::string::npos);
}

// Option values are typed the way YAML reads them; quotes force text, a map forces a type.
TEST(CampaignSpec, TypesPluginOptions) {
  CampaignSpec spec = ParseText(R"(campaign: t
objects: [{sphere: {radius_m: 0.04}}]
styles:
  - plugin: p
    options: {i: 2, n: 2.5, f: true, t: paper, q: '2', forced: {number: 2}}
)");
  const auto& options = spec.styles[0].selection.options();
  EXPECT_EQ(options.at("i").integer(), 2);
  EXPECT_EQ(options.at("n").number(), 2.5);
  EXPECT_TRUE(options.at("f").flag());
  EXPECT_EQ(options.at("t").text(), "paper");
  EXPECT_EQ(options.at("q").text(), "2");
  EXPECT_EQ(options.at("forced").value_case(), v1::OptionValue::kNumber);
  EXPECT_EQ(options.at("forced").number(), 2.0);
}

// Each protocol kind reads its own parameters; thresholds and the step apply to all.
TEST(CampaignSpec, ReadsProtocols) {
  CampaignSpec shake = ParseText(std::string(kMinimal) + R"(protocol:
  shake: {lift: {lift_height_m: 0.05}, amplitude_m: 0.02, frequency_hz: 3}
  thresholds: {slip_distance_m: 0.005}
  time_step_s: 0.002
)");
  EXPECT_EQ(shake.protocol.protocol.shake().lift().lift_height_m(), 0.05);
  EXPECT_EQ(shake.protocol.protocol.shake().amplitude_m(), 0.02);
  EXPECT_EQ(shake.protocol.protocol.thresholds().slip_distance_m(), 0.005);
  EXPECT_EQ(shake.protocol.protocol.time_step_s(), 0.002);
  CampaignSpec tug = ParseText(std::string(kMinimal) + "protocol: {tug: {force_factor: 3}}\n");
  EXPECT_EQ(tug.protocol.protocol.tug().force_factor(), 3.0);
  CampaignSpec gravity = ParseText(std::string(kMinimal) + "protocol: gravity6\n");
  EXPECT_TRUE(gravity.protocol.protocol.has_gravity6());
}

struct BadFile {
  const char* what;
  std::string text;
  std::vector<std::string> needles;
};

// Each bad file is refused with a message that names the problem, the key path and the line.
TEST(CampaignSpec, RefusesBadFilesNamingKeyAndLine) {
  const std::string objects = "objects: [{sphere: {radius_m: 0.04}}]\n";
  const std::string styles = "styles: [s]\n";
  const std::vector<BadFile> cases = {
      {"misspelt key",
       "campaign: t\n" + objects + "frction: 0.5\n" + styles,
       {"campaign.yaml:3:1", "unknown key 'frction'", "expected one of"}},
      {"text for a number",
       "campaign: t\nobjects:\n  - sphere:\n      radius_m: big\n" + styles,
       {"campaign.yaml:4:17", "objects[0].sphere.radius_m", "expected a number, got 'big'"}},
      {"no name", objects + styles, {"missing key 'campaign'"}},
      {"no objects", "campaign: t\n" + styles, {"missing key 'objects'"}},
      {"empty objects", "campaign: t\nobjects: []\n" + styles, {"at least one object"}},
      {"no styles", "campaign: t\n" + objects, {"missing key 'styles'"}},
      {"empty styles", "campaign: t\n" + objects + "styles: []\n", {"expected at least one style"}},
      {"two shapes",
       "campaign: t\nobjects: [{sphere: {radius_m: 0.04}, box: {size_m: [1, 1, 1]}}]\n" + styles,
       {"objects[0]", "give one shape"}},
      {"no shape", "campaign: t\nobjects: [{name: x}]\n" + styles, {"missing the shape"}},
      {"same name twice",
       "campaign: t\nobjects:\n  - {name: a, sphere: {radius_m: 0.04}}\n  - {name: a, sphere: "
       "{radius_m: 0.05}}\n" +
           styles,
       {"campaign.yaml:4", "two objects are named 'a'"}},
      {"missing size",
       "campaign: t\nobjects: [{cylinder: {radius_m: 0.03}}]\n" + styles,
       {"objects[0].cylinder", "missing key 'height_m'"}},
      {"negative size",
       "campaign: t\nobjects: [{sphere: {radius_m: -1}}]\n" + styles,
       {"objects[0].sphere.radius_m", "must be positive"}},
      {"box with two edges",
       "campaign: t\nobjects: [{box: {size_m: [1, 2]}}]\n" + styles,
       {"objects[0].box.size_m", "expected [x, y, z]"}},
      {"mass and density",
       "campaign: t\nobjects: [{sphere: {radius_m: 0.04}, mass_kg: 1, density_kg_m3: 2}]\n" +
           styles,
       {"mass_kg or density_kg_m3"}},
      {"missing mesh file",
       "campaign: t\nobjects: [{mesh: nowhere.stl}]\n" + styles,
       {"objects[0].mesh", "cannot read mesh file"}},
      {"unknown mesh format",
       "campaign: t\nobjects: [{mesh: {file: a.stl, format: xyz}}]\n" + styles,
       {"objects[0].mesh.format", "unknown mesh format 'xyz'"}},
      {"bad mode",
       "campaign: t\nmode: fast\n" + objects + styles,
       {"campaign.yaml:2:7", "mode", "unknown mode 'fast'"}},
      {"negative friction",
       "campaign: t\n" + objects + styles + "friction: [0.5, -1]\n",
       {"friction", "must be positive"}},
      {"friction twice",
       "campaign: t\n" + objects + styles + "friction: [0.5, 0.5]\n",
       {"friction 0.5 is listed twice"}},
      {"style twice",
       "campaign: t\n" + objects + "styles: [s, s]\n",
       {"styles[1]", "listed twice"}},
      {"max_candidates out of range",
       "campaign: t\n" + objects + "styles: [{plugin: s, max_candidates: 0}]\n",
       {"styles[0].max_candidates", "[1, 64]"}},
      {"option with two types",
       "campaign: t\n" + objects + "styles: [{plugin: s, options: {a: {number: 1, text: x}}}]\n",
       {"styles[0].options.a", "exactly one of"}},
      {"pose range reversed",
       "campaign: t\n" + objects + styles + "poses: {count: 2, x_m: [1, 0]}\n",
       {"poses.x_m", "low 1 is above high 0"}},
      {"pose count zero",
       "campaign: t\n" + objects + styles + "poses: {count: 0}\n",
       {"poses.count", "must be in [1, 100000]"}},
      {"unknown protocol",
       "campaign: t\n" + objects + styles + "protocol: wobble\n",
       {"unknown protocol 'wobble'"}},
      {"two protocols",
       "campaign: t\n" + objects + styles + "protocol: {lift: {}, tug: {}}\n",
       {"give one protocol"}},
      {"unknown protocol parameter",
       "campaign: t\n" + objects + styles + "protocol: {lift: {height: 1}}\n",
       {"protocol.lift.height", "unknown key 'height'"}},
      {"key given twice",
       "campaign: t\ncampaign: u\n" + objects + styles,
       {"campaign.yaml:2:1", "given twice"}},
      {"not YAML", "campaign: [t\n", {"campaign.yaml:"}},
      {"not a mapping", "- a\n- b\n", {"campaign.yaml", "a campaign file is a mapping"}},
      {"non-finite number",
       "campaign: t\nobjects: [{sphere: {radius_m: .inf}}]\n" + styles,
       {"expected a number, got '.inf'"}},
      {"option given twice",
       "campaign: t\n" + objects + "styles:\n  - {plugin: s, options: {a: 1, b: 2, a: 3}}\n",
       {"campaign.yaml:4:", "styles[0].options.a", "given twice (first at line 4"}},
      {"surface parameter given twice",
       "campaign: t\nobjects:\n  - surface: {name: torus, parameters: {r: 0.05,\n      r: "
       "0.07}}\n" +
           styles,
       {"campaign.yaml:4:7", "objects[0].surface.parameters.r", "given twice (first at line 3"}},
      {"expression parameter given twice",
       "campaign: t\nobjects: [{expression: {x: s, y: t, z: a, parameters: {a: 1, a: 2}}}]\n" +
           styles,
       {"objects[0].expression.parameters.a", "given twice"}},
      {"typed option given twice",
       "campaign: t\n" + objects + "styles: [{plugin: s, options: {a: {number: 1, number: 2}}}]\n",
       {"styles[0].options.a.number", "given twice"}},
      {"a list as a key",
       "campaign: t\n" + objects + styles + "? [a, b]\n: 1\n",
       {"campaign.yaml:4:3", "keys must be text, found a list"}},
      {"a mapping for a protocol number",
       "campaign: t\n" + objects + styles + "protocol: {lift: {hold_s: {number: 5}}}\n",
       {"campaign.yaml:4:", "protocol.lift.hold_s", "expected a number, got a mapping"}},
      {"an unknown key for a protocol number",
       "campaign: t\n" + objects + styles + "protocol: {lift: {hold_s: {bogus: 5}}}\n",
       {"protocol.lift.hold_s", "expected a number, got a mapping"}},
      {"a mapping for a shake number",
       "campaign: t\n" + objects + styles + "protocol: {shake: {amplitude_m: {a: 1}}}\n",
       {"protocol.shake.amplitude_m", "expected a number, got a mapping"}},
      {"a list for a threshold",
       "campaign: t\n" + objects + styles + "protocol: {thresholds: {slip_distance_m: [1]}}\n",
       {"protocol.thresholds.slip_distance_m", "expected a number, got a list"}},
      {"an unknown shake key",
       "campaign: t\n" + objects + styles + "protocol: {shake: {bogus: 5}}\n",
       {"protocol.shake.bogus", "unknown key 'bogus'"}},
      {"Latin-1 object name",
       "campaign: t\nobjects: [{name: caf\xe9, sphere: {radius_m: 0.04}}]\n" + styles,
       {"campaign.yaml:2:18", "objects[0].name", "not valid UTF-8 (byte 0xE9 at offset 3)"}},
      {"Latin-1 campaign name",
       "campaign: caf\xe9\n" + objects + styles,
       {"campaign.yaml:1:11", "campaign: the text is not valid UTF-8"}},
      {"Latin-1 option name",
       "campaign: t\n" + objects + "styles: [{plugin: s, options: {caf\xe9: 1}}]\n",
       {"styles[0].options.caf", "not valid UTF-8"}},
      {"an overlong UTF-8 form",
       "campaign: \"\xc0\xaf\"\n" + objects + styles,
       {"campaign: the text is not valid UTF-8 (byte 0xC0 at offset 0)"}},
      {"too many work items",
       "campaign: t\n" + objects + styles +
           "poses: {count: 100000}\nfriction: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1]\n",
       {"campaign.yaml:1:1", "1 objects x 100000 poses x 1 styles x 10 friction values",
        "= 1000000 work items; the limit is 100000"}},
      {"one label for two styles",
       "campaign: t\n" + objects +
           "styles: [{plugin: a, label: x}, {plugin: b, max_candidates: 2, label: x}]\n",
       {"styles[1]", "styles[0] has the same label 'x'"}},
      {"an empty label",
       "campaign: t\n" + objects + "styles: [{plugin: a, label: ''}]\n",
       {"styles[0].label", "the label is empty"}},
  };
  for (const BadFile& bad : cases) {
    SCOPED_TRACE(bad.what);
    ExpectError(bad.text, bad.needles);
  }
}

// Valid UTF-8 names pass the check that refuses Latin-1 ones.
TEST(CampaignSpec, ReadsUtf8Names) {
  CampaignSpec spec = ParseText(
      "campaign: caf\xc3\xa9\nobjects: [{name: \xe2\x88\x85-\xf0\x9f\x8d\xb5, sphere: {radius_m: "
      "0.04}}]\nstyles: [s]\n");
  EXPECT_EQ(spec.name, "caf\xc3\xa9");
  EXPECT_EQ(spec.objects[0].name, "\xe2\x88\x85-\xf0\x9f\x8d\xb5");
}

// The largest campaign allowed expands; one item more is refused (the limit is the product).
TEST(CampaignSpec, CapsTheWorkList) {
  const std::string head = "campaign: t\nobjects: [{sphere: {radius_m: 0.04}}]\nstyles: [a, b]\n";
  EXPECT_NO_THROW(ParseText(head + "poses: {count: 50000}\n"));
  EXPECT_THROW(ParseText(head + "poses: {count: 50000}\nfriction: [0.5, 0.8]\n"), YamlError);
}

// Every style entry gets a distinct label: the plugin's name when it is listed once, the name
// and settings when it is listed more than once, or the entry's own label: key. Labels are
// presentation: they change no work item.
TEST(CampaignSpec, LabelsEveryStyleEntryApart) {
  CampaignSpec spec = ParseText(R"(campaign: t
objects: [{sphere: {radius_m: 0.04}}]
styles:
  - graspd.style.parallel
  - graspd.style.three_point
  - {plugin: graspd.style.three_point, max_candidates: 3}
  - {plugin: graspd.style.three_point, max_candidates: 3, options: {w: 0.5, t: x}}
  - {plugin: graspd.style.base_plane, label: palm}
)");
  ASSERT_EQ(spec.styles.size(), 5u);
  EXPECT_EQ(spec.styles[0].label, "graspd.style.parallel");
  EXPECT_EQ(spec.styles[1].label, "graspd.style.three_point");
  EXPECT_EQ(spec.styles[2].label, "graspd.style.three_point[max_candidates=3]");
  EXPECT_EQ(spec.styles[3].label, "graspd.style.three_point[max_candidates=3,t='x',w=0.5]");
  EXPECT_EQ(spec.styles[4].label, "palm");
  EXPECT_EQ(spec.styles[4].selection.plugin(), "graspd.style.base_plane");
  EXPECT_FALSE(spec.styles[4].canonical.contains("label"));
}

// Options are located in the file, so a check against the server can point at them.
TEST(CampaignSpec, LocatesStylesAndOptions) {
  CampaignSpec spec = ParseText(std::string(R"(campaign: t
objects: [{sphere: {radius_m: 0.04}}]
styles:
  - {plugin: p, options: {width: 2}}
)"));
  EXPECT_EQ(spec.styles[0].location, "campaign.yaml:4:5: styles[0]");
  EXPECT_EQ(spec.styles[0].option_locations.at("width"),
            "campaign.yaml:4:34: styles[0].options.width");
}

// A campaign read through a relative path records its absolute path (for the report, which may
// run in another folder) and keeps the path as given for messages.
TEST(CampaignSpec, RecordsTheAbsolutePathOfTheFile) {
  TempDir dir;
  const std::string absolute = dir.Write("c.yaml", kMinimal);
  const std::string relative =
      std::filesystem::relative(absolute, std::filesystem::current_path()).string();
  ASSERT_FALSE(std::filesystem::path(relative).is_absolute());
  CampaignSpec spec = LoadCampaignFile(relative);
  EXPECT_EQ(spec.source_path, relative);
  EXPECT_EQ(spec.absolute_source_path, std::filesystem::path(absolute).lexically_normal().string());
}

// LoadCampaignFile names a missing file.
TEST(CampaignSpec, MissingFileIsNamed) {
  try {
    LoadCampaignFile("/nonexistent/c.yaml");
    ADD_FAILURE() << "no error";
  } catch (const YamlError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/c.yaml: cannot open"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace graspd::client
