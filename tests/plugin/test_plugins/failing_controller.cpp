// A controller plugin that fails on purpose, for the Servo stream's tests: its first Step throws,
// its second chooses a target that does not exist, and from the third on it holds target 0.
#include <stdexcept>

#include "server/plugin/sdk/plugin.h"

namespace {

class FailingController final : public graspd::plugin::Controller {
 public:
  void Reset() override { steps_ = 0; }
  graspd::plugin::ControlOutput Step(const graspd::plugin::ControlInput& input) override {
    ++steps_;
    if (steps_ == 1) throw std::runtime_error("the test controller lost its sensor");
    graspd::plugin::ControlOutput out;
    out.chosen_target = steps_ == 2 ? static_cast<int>(input.targets.size()) + 5 : 0;
    out.joints_desired = input.targets[0].joints;
    out.pose_error = 1.0;
    return out;
  }

 private:
  int steps_ = 0;
};

}  // namespace

GRASPD_CONTROLLER_PLUGIN(FailingController, "graspd.test.failing_controller", "0.1.0",
                         "test controller that fails on its first two steps",
                         graspd::plugin::kNoOptions)
