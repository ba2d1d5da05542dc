// graspd/plugins/servo/cga_servo_controller.cpp: the controller plugin around servo_law.h.
#include "plugins/servo/cga_servo_controller.h"

namespace graspd::servo {

ServoParameters ParametersFromOptions(const plugin::OptionValues& options) {
  ServoParameters p;
  p.length_scale_m = options.Double("length_scale_m");
  p.angle_scale_rad = options.Double("angle_scale_rad");
  p.switch_hysteresis = options.Double("switch_hysteresis");
  p.squeeze_rad = options.Double("squeeze_rad");
  p.blend_spread = options.Bool("blend_spread");
  p.max_spread_speed_rad_s = options.Double("max_spread_speed_rad_s");
  p.max_proximal_speed_rad_s = options.Double("max_proximal_speed_rad_s");
  p.max_distal_speed_rad_s = options.Double("max_distal_speed_rad_s");
  p.joint_limit_margin_rad = options.Double("joint_limit_margin_rad");
  p.dls_damping_m = options.Double("dls_damping_m");
  return p;
}

namespace {

class CgaServoController final : public plugin::Controller {
 public:
  void Reset() override { chosen_ = -1; }
  plugin::ControlOutput Step(const plugin::ControlInput& input) override {
    // The registry fills every declared option; a bare ControlInput (no options) gets the
    // defaults, so the plugin also runs for callers that validate nothing.
    const ServoParameters p =
        input.options.values().empty() ? ServoParameters{} : ParametersFromOptions(input.options);
    plugin::ControlOutput out = ServoStep(input, chosen_, p);
    chosen_ = out.chosen_target;
    return out;
  }

 private:
  int chosen_ = -1;
};

}  // namespace
}  // namespace graspd::servo

GRASPD_CONTROLLER_PLUGIN(graspd::servo::CgaServoController, "graspd.controller.cga_servo", "1.0.0",
                         "visual servo of sec. 9: nearest style target, eq. 59, eq. 40 velocities",
                         graspd::servo::kServoOptions)
