// Plugins with one thing wrong each, selected by a definition, for the refusal tests:
//   WRONG_ABI, WRONG_SIZE, WRONG_FINGERPRINT, BAD_NAME, BAD_OPTION_DEFAULT, NO_FACTORY.
#include <array>

#include "server/plugin/sdk/plugin.h"

namespace {

class Style final : public graspd::plugin::GraspStyle {
 public:
  graspd::plugin::StyleResult Plan(const graspd::plugin::StyleRequest&) const override {
    return {};
  }
};

[[maybe_unused]] graspd::plugin::GraspStyle* Create() {
  return new Style();
}
void Destroy(graspd::plugin::GraspStyle* s) {
  delete s;
}

constexpr std::array<graspd::plugin::OptionSpec, 1> kOptions = {{
#ifdef BAD_OPTION_DEFAULT
    {"width_m", graspd::plugin::OptionType::kDouble, "m", "too wide by default", 5.0, nullptr, 0.0,
     1.0},
#else
    {"width_m", graspd::plugin::OptionType::kDouble, "m", "fine", 0.5, nullptr, 0.0, 1.0},
#endif
}};

#ifdef WRONG_ABI
constexpr std::uint32_t kAbi = kGraspdPluginAbiVersion + 1;
#else
constexpr std::uint32_t kAbi = kGraspdPluginAbiVersion;
#endif
#ifdef WRONG_SIZE
constexpr std::uint32_t kSize = sizeof(GraspdPluginDescriptor) - 8;
#else
constexpr std::uint32_t kSize = sizeof(GraspdPluginDescriptor);
#endif
#ifdef WRONG_FINGERPRINT
constexpr std::uint64_t kFingerprint = graspd::plugin::SdkFingerprint() ^ 1u;
#else
constexpr std::uint64_t kFingerprint = graspd::plugin::SdkFingerprint();
#endif

const GraspdPluginDescriptor kDescriptor = {kAbi,
                                            kSize,
                                            kFingerprint,
                                            PLUGIN_NAME,
                                            "1.0.0",
                                            "malformed on purpose",
                                            GraspdPluginKind::kGraspStyle,
                                            kOptions.data(),
                                            static_cast<std::uint32_t>(kOptions.size()),
#ifdef NO_FACTORY
                                            nullptr,
#else
                                            &Create,
#endif
                                            &Destroy,
                                            nullptr,
                                            nullptr};

}  // namespace

GRASPD_PLUGIN_EXPORT const GraspdPluginDescriptor* graspd_plugin_descriptor() {
  return &kDescriptor;
}
