// A well-formed controller plugin for the registry tests: counts its steps, Reset() clears.
#include "server/plugin/sdk/plugin.h"

namespace {

class GoodController final : public graspd::plugin::Controller {
 public:
  void Reset() override { steps_ = 0; }
  graspd::plugin::ControlOutput Step(const graspd::plugin::ControlInput& input) override {
    graspd::plugin::ControlOutput out;
    out.chosen_target = 0;
    out.joints_desired = input.targets[0].joints;
    out.pose_error = static_cast<double>(++steps_);
    return out;
  }

 private:
  int steps_ = 0;
};

}  // namespace

GRASPD_CONTROLLER_PLUGIN(GoodController, "graspd.test.good_controller", "0.1.0", "test controller",
                         graspd::plugin::kNoOptions)
