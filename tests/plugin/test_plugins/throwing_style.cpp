// A plugin whose Plan() throws (THROW_IN_PLAN) or whose constructor throws (THROW_IN_CREATE):
// the registry must turn both into errors and keep serving.
#include <stdexcept>

#include "server/plugin/sdk/plugin.h"

namespace {

class ThrowingStyle final : public graspd::plugin::GraspStyle {
 public:
  ThrowingStyle() {
#ifdef THROW_IN_CREATE
    throw std::runtime_error("constructor exploded");
#endif
  }
  graspd::plugin::StyleResult Plan(const graspd::plugin::StyleRequest&) const override {
    throw std::runtime_error("plan exploded");
  }
};

}  // namespace

GRASPD_GRASP_STYLE_PLUGIN(ThrowingStyle, PLUGIN_NAME, "1.0.0", "throws", graspd::plugin::kNoOptions)
