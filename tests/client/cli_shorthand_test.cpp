// Tests of client/cli_shorthand.h: compact flags for objects, styles and protocols.
#include "client/cli_shorthand.h"

#include <gtest/gtest.h>

#include "client/exit_codes.h"

namespace graspd::client {
namespace {

// "head:k=v,..." keeps commas inside lists and quotes.
TEST(CliShorthand, SplitsOutsideBracketsAndQuotes) {
  Shorthand parsed = ParseShorthand("box:size_m=[0.1,0.2,0.3],label='a,b'", "--primitive");
  EXPECT_EQ(parsed.head, "box");
  ASSERT_TRUE(parsed.fields["size_m"].IsSequence());
  EXPECT_EQ(parsed.fields["size_m"].size(), 3u);
  EXPECT_EQ(parsed.fields["label"].Scalar(), "a,b");
  EXPECT_EQ(ParseShorthand("sphere", "--primitive").fields.size(), 0u);
  EXPECT_THROW(ParseShorthand("sphere:radius_m", "--primitive"), CommandError);
  EXPECT_THROW(ParseShorthand(":a=1", "--primitive"), CommandError);
}

// Each object flag builds the same ObjectSpec a campaign file would.
TEST(CliShorthand, ObjectsFromFlags) {
  ObjectFlags sphere;
  sphere.primitive = "sphere:radius_m=0.04";
  sphere.mass_kg = 0.3;
  ObjectEntry entry = ObjectFromFlags(sphere, true);
  EXPECT_EQ(entry.spec.primitive().sphere().radius_m(), 0.04);
  EXPECT_EQ(entry.spec.mass_kg(), 0.3);

  ObjectFlags surface;
  surface.surface = "torus:major_radius_m=0.05,minor_radius_m=0.01";
  entry = ObjectFromFlags(surface, true);
  EXPECT_EQ(entry.spec.parametric().named().name(), "torus");
  EXPECT_EQ(entry.spec.parametric().named().parameters().at("minor_radius_m"), 0.01);

  ObjectFlags yaml;
  yaml.object_yaml = "{expression: {x: 's', y: 't', z: '0'}, name: sheet}";
  entry = ObjectFromFlags(yaml, true);
  EXPECT_EQ(entry.spec.parametric().expression().x(), "s");
  EXPECT_EQ(entry.name, "sheet");

  ObjectFlags by_id;
  by_id.object_id = "sha256:1";
  EXPECT_EQ(ObjectFromFlags(by_id, true).spec.object_id(), "sha256:1");
  EXPECT_THROW(ObjectFromFlags(by_id, false), CommandError);
}

// Zero or two objects are a usage error; a bad value is reported with the flag's name.
TEST(CliShorthand, RefusesBadObjectFlags) {
  EXPECT_THROW(ObjectFromFlags(ObjectFlags{}, true), CommandError);
  ObjectFlags two;
  two.primitive = "sphere:radius_m=0.04";
  two.surface = "torus";
  EXPECT_THROW(ObjectFromFlags(two, true), CommandError);
  ObjectFlags bad;
  bad.primitive = "sphere:radius_m=big";
  try {
    ObjectFromFlags(bad, true);
    ADD_FAILURE() << "no error";
  } catch (const YamlError& e) {
    EXPECT_EQ(std::string(e.what()), "--primitive: sphere.radius_m: expected a number, got 'big'");
  }
}

// --style takes max_candidates and typed options.
TEST(CliShorthand, StylesFromFlags) {
  StyleEntry style = StyleFromFlag(
      "graspd.style.parallel:max_candidates=3,clearance_m=0.01,"
      "mode=paper");
  EXPECT_EQ(style.selection.plugin(), "graspd.style.parallel");
  EXPECT_EQ(style.selection.max_candidates(), 3);
  EXPECT_EQ(style.selection.options().at("clearance_m").number(), 0.01);
  EXPECT_EQ(style.selection.options().at("mode").text(), "paper");
}

// A key given twice in a flag is an error, as in a campaign file, not "the last one wins".
TEST(CliShorthand, RefusesRepeatedKeys) {
  for (const char* text : {"graspd.style.parallel:clearance_m=0.01,clearance_m=0.02",
                           "graspd.style.parallel:max_candidates=1,max_candidates=2"}) {
    SCOPED_TRACE(text);
    try {
      StyleFromFlag(text);
      ADD_FAILURE() << "no error";
    } catch (const CommandError& e) {
      EXPECT_EQ(e.exit_code(), kExitUsage);
      EXPECT_NE(std::string(e.what()).find("is given twice"), std::string::npos) << e.what();
    }
  }
  ObjectFlags surface;
  surface.surface = "torus:major_radius_m=0.05,major_radius_m=0.07";
  EXPECT_THROW(ObjectFromFlags(surface, true), CommandError);
}

// --protocol, --thresholds and --time-step-s fill one TrialProtocol.
TEST(CliShorthand, ProtocolFromFlags) {
  ProtocolEntry shake = ProtocolFromFlags("shake:amplitude_m=0.02", "slip_distance_m=0.004", 0.002);
  EXPECT_EQ(shake.protocol.shake().amplitude_m(), 0.02);
  EXPECT_EQ(shake.protocol.thresholds().slip_distance_m(), 0.004);
  EXPECT_EQ(shake.protocol.time_step_s(), 0.002);
  EXPECT_TRUE(ProtocolFromFlags("", "", 0.0).protocol.has_lift());
  EXPECT_TRUE(ProtocolFromFlags("tug", "", 0.0).protocol.has_tug());
  EXPECT_THROW(ProtocolFromFlags("wobble", "", 0.0), YamlError);
}

}  // namespace
}  // namespace graspd::client
