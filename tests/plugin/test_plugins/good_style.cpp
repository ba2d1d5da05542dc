// A well-formed grasp-style plugin for the registry tests: one candidate whose score is its
// `scale` option, so tests can see the validated options reach the plugin.
#include <array>
#include <chrono>
#include <thread>

#include "server/plugin/sdk/plugin.h"

namespace {

constexpr std::array<graspd::plugin::OptionSpec, 3> kOptions = {{
    {"scale", graspd::plugin::OptionType::kDouble, "1", "score to report", 1.0, nullptr, 0.0, 10.0},
    {"count", graspd::plugin::OptionType::kInteger, "1", "candidates to return", 1, nullptr, 0, 5},
    // Lets service tests hold a worker busy for a known time (returns early when cancelled).
    {"delay_s", graspd::plugin::OptionType::kDouble, "s", "time to spend planning", 0.0, nullptr,
     0.0, 5.0},
}};

class GoodStyle final : public graspd::plugin::GraspStyle {
 public:
  graspd::plugin::StyleResult Plan(const graspd::plugin::StyleRequest& request) const override {
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::duration<double>(request.options.Double("delay_s"));
    while (std::chrono::steady_clock::now() < until &&
           !(request.cancelled != nullptr && request.cancelled->load())) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    graspd::plugin::StyleResult result;
    for (std::int64_t i = 0; i < request.options.Integer("count"); ++i) {
      graspd::plugin::GraspCandidate c;
      c.score = request.options.Double("scale");
      c.note = "seed " + std::to_string(request.seed);
      result.candidates.push_back(c);
    }
    if (result.candidates.empty()) result.reason_if_empty = "count is 0";
    return result;
  }
};

}  // namespace

GRASPD_GRASP_STYLE_PLUGIN(GoodStyle, "graspd.test.good_style", "1.2.3", "test style", kOptions)
