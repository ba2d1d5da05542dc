// graspd/server/plugin/sdk/plugin_abi.h: the one symbol a graspd plugin exports.
//
// A plugin is a shared library (.so) with a C-linkage function
//   const GraspdPluginDescriptor* graspd_plugin_descriptor(void);
// returning a static descriptor. graspd's loader (server/plugin/registry.h) opens the library
// with dlopen(RTLD_NOW | RTLD_LOCAL), calls the function and refuses the plugin, naming the
// file, unless: the ABI version and descriptor size are the ones it was built with, the SDK
// fingerprint (sizes of the interface types, compiler ABI) matches, the name is a new dotted
// lower-case name, and the factory for its kind is present.
//
// Plugin authors do not fill the descriptor by hand: see GRASPD_GRASP_STYLE_PLUGIN in
// grasp_style.h and GRASPD_CONTROLLER_PLUGIN in controller.h.
//
// Bump kGraspdPluginAbiVersion on any change to the SDK headers that changes a type's layout
// or a virtual function.
#pragma once

#include <cstdint>

namespace graspd::plugin {
class GraspStyle;
class Controller;
struct OptionSpec;
}  // namespace graspd::plugin

inline constexpr std::uint32_t kGraspdPluginAbiVersion = 1;
inline constexpr const char* kGraspdPluginEntryPoint = "graspd_plugin_descriptor";

enum class GraspdPluginKind : std::uint32_t { kGraspStyle = 1, kController = 2 };

extern "C" {

struct GraspdPluginDescriptor {
  std::uint32_t abi_version;      // kGraspdPluginAbiVersion as the plugin was built
  std::uint32_t descriptor_size;  // sizeof(GraspdPluginDescriptor) as the plugin was built
  std::uint64_t sdk_fingerprint;  // graspd::plugin::SdkFingerprint() as the plugin was built
  const char* name;               // dotted, e.g. "graspd.style.three_point"
  const char* version;            // the plugin's own version, e.g. "1.0.0"
  const char* summary;            // one line for ListPlugins
  GraspdPluginKind kind;
  const graspd::plugin::OptionSpec* options;  // the typed options it accepts
  std::uint32_t option_count;
  // Exactly the factory of `kind` is non-null. Objects are destroyed by the plugin's own
  // destroy function so that allocation and release happen in the same library.
  graspd::plugin::GraspStyle* (*create_grasp_style)();
  void (*destroy_grasp_style)(graspd::plugin::GraspStyle*);
  graspd::plugin::Controller* (*create_controller)();
  void (*destroy_controller)(graspd::plugin::Controller*);
};

}  // extern "C"

#define GRASPD_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))
