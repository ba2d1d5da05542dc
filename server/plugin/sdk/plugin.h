// graspd/server/plugin/sdk/plugin.h: what a plugin's source includes. It brings the plugin
// interfaces and defines the macros that export a plugin's entry point:
//
//   #include "server/plugin/sdk/plugin.h"
//   class MyStyle final : public graspd::plugin::GraspStyle { ... };
//   GRASPD_GRASP_STYLE_PLUGIN(MyStyle, "graspd.style.my_style", "1.0.0", "What it does",
//                             kMyOptions)
//
// Build it as a MODULE library and put the .so in graspd's plugin directory; nothing in the
// server changes. The descriptor carries the ABI version and an SDK fingerprint, so a plugin
// built against another graspd SDK is refused at load time instead of misbehaving.
#pragma once

#include <cstdint>
#include <iterator>

#include "server/plugin/sdk/controller.h"
#include "server/plugin/sdk/grasp_style.h"
#include "server/plugin/sdk/options.h"
#include "server/plugin/sdk/plugin_abi.h"

namespace graspd::plugin {

// Sizes of the interface types and the compiler's C++ ABI: a plugin built against another SDK
// layout is refused instead of crashing.
constexpr std::uint64_t SdkFingerprint() {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](std::uint64_t v) { h = (h ^ v) * 1099511628211ull; };
  mix(sizeof(PlannedContact));
  mix(sizeof(JointTargets));
  mix(sizeof(GraspCandidate));
  mix(sizeof(StyleRequest));
  mix(sizeof(StyleResult));
  mix(sizeof(OptionSpec));
  mix(sizeof(OptionValues));
  mix(sizeof(ControllerTarget));
  mix(sizeof(ControlInput));
  mix(sizeof(ControlOutput));
  mix(sizeof(cga::Motor));
  mix(sizeof(std::string));
  mix(__GXX_ABI_VERSION);
  return h;
}

}  // namespace graspd::plugin

// The descriptor and the exported entry point both plugin macros below share; not for direct
// use. The four factory arguments are the style and controller create/destroy functions, null
// for the kind the plugin is not.
#define GRASPD_DETAIL_PLUGIN_ENTRY(kind, name, version, summary, options, create_style,  \
                                   destroy_style, create_controller, destroy_controller) \
  namespace {                                                                            \
  const GraspdPluginDescriptor kGraspdDescriptor = {                                     \
      kGraspdPluginAbiVersion,                                                           \
      sizeof(GraspdPluginDescriptor),                                                    \
      ::graspd::plugin::SdkFingerprint(),                                                \
      name,                                                                              \
      version,                                                                           \
      summary,                                                                           \
      kind,                                                                              \
      std::size(options) == 0 ? nullptr : std::data(options),                            \
      static_cast<std::uint32_t>(std::size(options)),                                    \
      create_style,                                                                      \
      destroy_style,                                                                     \
      create_controller,                                                                 \
      destroy_controller};                                                               \
  }                                                                                      \
  GRASPD_PLUGIN_EXPORT const GraspdPluginDescriptor* graspd_plugin_descriptor() {        \
    return &kGraspdDescriptor;                                                           \
  }

// Defines the entry point of a grasp-style plugin.
//   GRASPD_GRASP_STYLE_PLUGIN(MyStyle, "graspd.style.my_style", "1.0.0", "one line", kMyOptions)
// where MyStyle derives from graspd::plugin::GraspStyle and is default-constructible, and
// kMyOptions is a static array of graspd::plugin::OptionSpec (or `kNoOptions`).
#define GRASPD_GRASP_STYLE_PLUGIN(Class, name, version, summary, options)                    \
  namespace {                                                                                \
  ::graspd::plugin::GraspStyle* GraspdCreateStyle() {                                        \
    return new Class();                                                                      \
  }                                                                                          \
  void GraspdDestroyStyle(::graspd::plugin::GraspStyle* style) {                             \
    delete style;                                                                            \
  }                                                                                          \
  }                                                                                          \
  GRASPD_DETAIL_PLUGIN_ENTRY(GraspdPluginKind::kGraspStyle, name, version, summary, options, \
                             &GraspdCreateStyle, &GraspdDestroyStyle, nullptr, nullptr)

// Defines the entry point of a controller plugin; see GRASPD_GRASP_STYLE_PLUGIN.
#define GRASPD_CONTROLLER_PLUGIN(Class, name, version, summary, options)                     \
  namespace {                                                                                \
  ::graspd::plugin::Controller* GraspdCreateController() {                                   \
    return new Class();                                                                      \
  }                                                                                          \
  void GraspdDestroyController(::graspd::plugin::Controller* c) {                            \
    delete c;                                                                                \
  }                                                                                          \
  }                                                                                          \
  GRASPD_DETAIL_PLUGIN_ENTRY(GraspdPluginKind::kController, name, version, summary, options, \
                             nullptr, nullptr, &GraspdCreateController, &GraspdDestroyController)
