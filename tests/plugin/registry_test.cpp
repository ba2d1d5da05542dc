// Tests of the plugin registry with real shared libraries: good plugins load and run, each
// malformed one is refused with a message naming its file and the rule, and plugins that throw
// are contained.
#include "server/plugin/registry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>

namespace graspd::plugin {
namespace {

const std::filesystem::path kGood = GOOD_PLUGIN_DIR;
const std::filesystem::path kBad = BAD_PLUGIN_DIR;

// Stand-ins for the object and hand: the test plugins never look at them.
const geometry::ObjectModel* FakeObject() {
  static int dummy;
  return reinterpret_cast<const geometry::ObjectModel*>(&dummy);
}
const hand::BarrettHandModel* FakeHand() {
  static int dummy;
  return reinterpret_cast<const hand::BarrettHandModel*>(&dummy);
}

std::map<std::string, std::string> ErrorsByFile(const std::vector<LoadError>& errors) {
  std::map<std::string, std::string> out;
  for (const LoadError& e : errors)
    out[e.path.filename().string()] = e.message;
  return out;
}

// Every plugin in the good directory loads, with its descriptor's name, version and kind.
TEST(PluginRegistry, LoadsGoodPlugins) {
  PluginRegistry registry;
  const std::vector<LoadError> errors = registry.LoadDirectory(kGood);
  EXPECT_TRUE(errors.empty()) << errors.front().message;
  const std::vector<PluginInfo> plugins = registry.List();
  ASSERT_EQ(plugins.size(), 4u);
  const absl::StatusOr<PluginInfo> style = registry.Find("graspd.test.good_style");
  ASSERT_TRUE(style.ok()) << style.status();
  EXPECT_EQ(style->version, "1.2.3");
  EXPECT_EQ(style->kind, GraspdPluginKind::kGraspStyle);
  EXPECT_EQ(style->options.size(), 3u);
  EXPECT_EQ(registry.Find("graspd.test.good_controller")->kind, GraspdPluginKind::kController);
}

// Each malformed plugin is refused with a message that names the file and the broken rule; the
// first of two plugins with the same name loads and the second is refused.
TEST(PluginRegistry, RefusesMalformedPluginsNamingTheFile) {
  PluginRegistry registry;
  const auto errors = ErrorsByFile(registry.LoadDirectory(kBad));
  const std::map<std::string, std::string> expected_reason = {
      {"test_bad_wrong_abi.so", "ABI version"},
      {"test_bad_wrong_size.so", "descriptor size"},
      {"test_bad_wrong_fingerprint.so", "fingerprint"},
      {"test_bad_bad_name.so", "not dotted lower case"},
      {"test_bad_bad_option_default.so", "outside"},
      {"test_bad_no_factory.so", "lacks the factory"},
      {"test_bad_duplicate_b.so", "already taken by"},
      {"test_bad_no_entry_point.so", "does not export graspd_plugin_descriptor"},
      {"not_elf.so", "cannot be opened"},
  };
  for (const auto& [file, reason] : expected_reason) {
    auto it = errors.find(file);
    ASSERT_NE(it, errors.end()) << file << " was not refused";
    EXPECT_NE(it->second.find(reason), std::string::npos) << file << ": " << it->second;
    EXPECT_NE(it->second.find(file), std::string::npos) << "message must name the file";
  }
  EXPECT_EQ(errors.size(), expected_reason.size());
  const std::vector<PluginInfo> loaded = registry.List();
  ASSERT_EQ(loaded.size(), 1u);
  EXPECT_EQ(loaded[0].name, "graspd.test.duplicate");
  EXPECT_EQ(loaded[0].path.filename(), "test_bad_duplicate_a.so");
}

// A directory that does not exist is one clear refusal, not a crash.
TEST(PluginRegistry, MissingDirectoryIsReported) {
  PluginRegistry registry;
  const std::vector<LoadError> errors = registry.LoadDirectory("/nonexistent/graspd/plugins");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].message.find("does not exist"), std::string::npos);
}

// An unknown name is NotFound and lists what is loaded; a style is not a controller.
TEST(PluginRegistry, UnknownAndWrongKindNames) {
  PluginRegistry registry;
  registry.LoadDirectory(kGood);
  const auto missing = registry.CreateGraspStyle("graspd.style.nope");
  ASSERT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_NE(missing.status().message().find("graspd.test.good_style"), std::string::npos);
  EXPECT_EQ(registry.CreateController("graspd.test.good_style").status().code(),
            absl::StatusCode::kFailedPrecondition);
}

// Options are validated and defaulted before they reach the plugin.
TEST(PluginRegistry, StyleRunsWithValidatedOptions) {
  PluginRegistry registry;
  registry.LoadDirectory(kGood);
  absl::StatusOr<StyleHandle> style = registry.CreateGraspStyle("graspd.test.good_style");
  ASSERT_TRUE(style.ok()) << style.status();
  StyleRequest request;
  request.object = FakeObject();
  request.hand = FakeHand();
  request.seed = 7;
  absl::StatusOr<OptionValues> options = style->ValidateOptions({{"scale", 2.5}});
  ASSERT_TRUE(options.ok()) << options.status();
  request.options = *options;
  absl::StatusOr<StyleResult> result = style->Plan(request);
  ASSERT_TRUE(result.ok()) << result.status();
  ASSERT_EQ(result->candidates.size(), 1u);  // count defaulted to 1
  EXPECT_DOUBLE_EQ(result->candidates[0].score, 2.5);
  EXPECT_EQ(result->candidates[0].note, "seed 7");
  const auto bad = style->ValidateOptions({{"scale", 11.0}});
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
}

// An exception in Plan or in the factory becomes an Internal error; the registry keeps working.
TEST(PluginRegistry, ThrowingPluginsAreContained) {
  PluginRegistry registry;
  registry.LoadDirectory(kGood);
  const auto create = registry.CreateGraspStyle("graspd.test.throws_in_create");
  ASSERT_EQ(create.status().code(), absl::StatusCode::kInternal);
  EXPECT_NE(create.status().message().find("constructor exploded"), std::string::npos);
  absl::StatusOr<StyleHandle> style = registry.CreateGraspStyle("graspd.test.throws_in_plan");
  ASSERT_TRUE(style.ok());
  StyleRequest request;
  request.object = FakeObject();
  request.hand = FakeHand();
  const auto planned = style->Plan(request);
  ASSERT_EQ(planned.status().code(), absl::StatusCode::kInternal);
  EXPECT_NE(planned.status().message().find("plan exploded"), std::string::npos);
  EXPECT_NE(planned.status().message().find("graspd.test.throws_in_plan"), std::string::npos);
  // Still serving: the good style plans after the failures.
  absl::StatusOr<StyleHandle> good = registry.CreateGraspStyle("graspd.test.good_style");
  ASSERT_TRUE(good.ok());
  request.options = *good->ValidateOptions({});
  EXPECT_TRUE(good->Plan(request).ok());
}

// A controller keeps its state between steps and Reset clears it.
TEST(PluginRegistry, ControllerStepsAndResets) {
  PluginRegistry registry;
  registry.LoadDirectory(kGood);
  absl::StatusOr<ControllerHandle> controller =
      registry.CreateController("graspd.test.good_controller");
  ASSERT_TRUE(controller.ok()) << controller.status();
  const ControllerTarget target{"graspd.test.good_style", cga::Motor(), {}};
  ControlInput input;
  input.hand = FakeHand();
  input.targets = std::span<const ControllerTarget>(&target, 1);
  EXPECT_DOUBLE_EQ(controller->Step(input)->pose_error, 1.0);
  EXPECT_DOUBLE_EQ(controller->Step(input)->pose_error, 2.0);
  ASSERT_TRUE(controller->Reset().ok());
  EXPECT_DOUBLE_EQ(controller->Step(input)->pose_error, 1.0);
  input.targets = {};
  EXPECT_EQ(controller->Step(input).status().code(), absl::StatusCode::kInvalidArgument);
}

// An instance keeps its library loaded after the registry that made it is gone.
TEST(PluginRegistry, InstancesOutliveTheRegistry) {
  std::optional<StyleHandle> style;
  {
    PluginRegistry registry;
    registry.LoadDirectory(kGood);
    style.emplace(*registry.CreateGraspStyle("graspd.test.good_style"));
  }
  StyleRequest request;
  request.object = FakeObject();
  request.hand = FakeHand();
  request.options = *style->ValidateOptions({{"count", 3}});
  absl::StatusOr<StyleResult> result = style->Plan(request);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result->candidates.size(), 3u);
}

// Names must be dotted lower case.
TEST(PluginRegistry, PluginNameRule) {
  for (const char* good : {"graspd.style.three_point", "a.b", "lab.x9_y"})
    EXPECT_TRUE(IsValidPluginName(good)) << good;
  for (const char* bad :
       {"", "graspd", "Graspd.style", "graspd..style", ".a.b", "a.b.", "a.9b", "a.b-c", "a b.c"})
    EXPECT_FALSE(IsValidPluginName(bad)) << bad;
}

}  // namespace
}  // namespace graspd::plugin
