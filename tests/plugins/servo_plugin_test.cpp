// graspd/tests/plugins/servo_plugin_test.cpp: graspd.controller.cga_servo loaded through the
// registry from the build's plugin directory, as graspd loads it.
#include <gtest/gtest.h>

#include <vector>

#include "server/hand/barrett_hand_model.h"
#include "server/plugin/registry.h"

#ifndef GRASPD_PLUGIN_DIR
#error "built with GRASPD_PLUGIN_DIR (tests/plugins/CMakeLists.txt)"
#endif

namespace graspd {
namespace {

constexpr const char* kName = "graspd.controller.cga_servo";

const plugin::PluginRegistry& Registry() {
  static const auto* registry = [] {
    auto* r = new plugin::PluginRegistry();
    for (const plugin::LoadError& e : r->LoadDirectory(GRASPD_PLUGIN_DIR)) {
      ADD_FAILURE() << "plugin refused: " << e.path << ": " << e.message;
    }
    return r;
  }();
  return *registry;
}

const hand::BarrettHandModel& Hand() {
  static const hand::BarrettHandModel model = hand::BarrettHandModel::Builtin("bh8_282");
  return model;
}

// The registry knows the plugin as a controller with its ten typed options.
TEST(ServoPlugin, LoadsAsAController) {
  absl::StatusOr<plugin::PluginInfo> info = Registry().Find(kName);
  ASSERT_TRUE(info.ok()) << info.status();
  EXPECT_EQ(info->kind, GraspdPluginKind::kController);
  EXPECT_EQ(info->options.size(), 10u);
  EXPECT_EQ(Registry().CreateGraspStyle(kName).status().code(),
            absl::StatusCode::kFailedPrecondition);
}

// An option outside its range is refused with a message naming it.
TEST(ServoPlugin, RefusesAnOptionOutOfRange) {
  absl::StatusOr<plugin::ControllerHandle> c = Registry().CreateController(kName);
  ASSERT_TRUE(c.ok()) << c.status();
  const auto bad = c->ValidateOptions({{"length_scale_m", -1.0}});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("length_scale_m"), std::string::npos);
}

// A step through the handle chooses the nearer target and moves toward its angles; Reset
// forgets the choice so a new stream starts afresh.
TEST(ServoPlugin, StepsThroughTheHandle) {
  absl::StatusOr<plugin::ControllerHandle> c = Registry().CreateController(kName);
  ASSERT_TRUE(c.ok()) << c.status();
  absl::StatusOr<plugin::OptionValues> options = c->ValidateOptions({{"switch_hysteresis", 100.0}});
  ASSERT_TRUE(options.ok()) << options.status();
  std::vector<plugin::ControllerTarget> targets(2);
  targets[0].M_HO = cga::Motor::Translation({0.0, 0.0, 0.12});
  targets[1].M_HO = cga::Motor::Translation({0.0, 0.05, 0.12});
  targets[1].joints.proximal_rad = {1.0, 1.0, 1.0};
  targets[1].joints.distal_rad = {1.0 / 3, 1.0 / 3, 1.0 / 3};
  plugin::ControlInput in;
  in.hand = &Hand();
  in.M_HO_estimated = targets[1].M_HO;
  in.targets = targets;
  in.dt_s = 1.0 / 60.0;
  in.options = *options;
  absl::StatusOr<plugin::ControlOutput> out = c->Step(in);
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ(out->chosen_target, 1);
  EXPECT_NEAR(out->pose_error, 0.0, 1e-9);
  EXPECT_GT(out->joint_velocity_rad_s.proximal_rad[2], 0.0);
  // With the huge hysteresis the choice sticks even at the other target's pose...
  in.M_HO_estimated = targets[0].M_HO;
  EXPECT_EQ(c->Step(in)->chosen_target, 1);
  // ...until Reset.
  ASSERT_TRUE(c->Reset().ok());
  EXPECT_EQ(c->Step(in)->chosen_target, 0);
}

// A caller's bug inside the plugin (no targets) becomes a status at the boundary, not a crash.
TEST(ServoPlugin, NoTargetsIsAStatus) {
  absl::StatusOr<plugin::ControllerHandle> c = Registry().CreateController(kName);
  ASSERT_TRUE(c.ok()) << c.status();
  plugin::ControlInput in;
  in.hand = &Hand();
  in.dt_s = 0.01;
  in.options = *c->ValidateOptions({});
  EXPECT_FALSE(c->Step(in).ok());
}

}  // namespace
}  // namespace graspd
