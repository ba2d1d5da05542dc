// graspd/server/plugin/registry.h: loads plugins from a directory and hands out instances.
//
// Plugins come from the configured directory only; clients name a plugin, never a path. Each
// .so is opened with dlopen(RTLD_NOW | RTLD_LOCAL) (all symbols resolved up front, none leaked
// into other plugins) and refused, with a message naming the file, when its entry point is
// missing, its ABI version, descriptor size or SDK fingerprint differ from graspd's, its name is
// not dotted lower case or is already taken, its kind is unknown or its factory missing, or its
// option specs are malformed. A refused plugin does not stop the others from loading.
//
// Instances keep their library loaded (shared ownership), so unloading the registry while a
// request still runs is safe. Every call into plugin code is wrapped: an exception becomes an
// Internal status naming the plugin, and the caller carries on. (A plugin that crashes the
// process cannot be contained in-process; run untrusted plugins in separate servers.)
//
// Thread safety: all const members may be called concurrently; Load* take an exclusive lock.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <shared_mutex>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "server/plugin/sdk/controller.h"
#include "server/plugin/sdk/grasp_style.h"
#include "server/plugin/sdk/options.h"
#include "server/plugin/sdk/plugin_abi.h"

namespace graspd::plugin {

class LoadedLibrary;

struct PluginInfo {
  std::string name;
  std::string version;
  std::string summary;
  GraspdPluginKind kind = GraspdPluginKind::kGraspStyle;
  std::filesystem::path path;
  std::span<const OptionSpec> options;  // lives in the library, which `library` keeps loaded
  std::shared_ptr<const LoadedLibrary> library;
  const GraspdPluginDescriptor* descriptor = nullptr;
};

struct LoadError {
  std::filesystem::path path;
  std::string message;
};

// An instance of a grasp style. Movable, not copyable.
class StyleHandle {
 public:
  const PluginInfo& info() const { return info_; }
  // Validates the options against this plugin's specs (InvalidArgument on a bad one).
  absl::StatusOr<OptionValues> ValidateOptions(
      const std::map<std::string, OptionValue>& given) const;
  // Runs the plugin. An exception inside it is returned as Internal.
  absl::StatusOr<StyleResult> Plan(const StyleRequest& request) const;

 private:
  friend class PluginRegistry;
  struct Deleter {
    void (*destroy)(GraspStyle*);
    void operator()(GraspStyle* style) const;
  };
  StyleHandle(PluginInfo info, std::unique_ptr<GraspStyle, Deleter> style)
      : info_(std::move(info)), style_(std::move(style)) {}
  PluginInfo info_;  // declared first: destroyed last, after the instance
  std::unique_ptr<GraspStyle, Deleter> style_;
};

// An instance of a controller. One stream at a time.
class ControllerHandle {
 public:
  const PluginInfo& info() const { return info_; }
  absl::StatusOr<OptionValues> ValidateOptions(
      const std::map<std::string, OptionValue>& given) const;
  absl::Status Reset();
  absl::StatusOr<ControlOutput> Step(const ControlInput& input);

 private:
  friend class PluginRegistry;
  struct Deleter {
    void (*destroy)(Controller*);
    void operator()(Controller* controller) const;
  };
  ControllerHandle(PluginInfo info, std::unique_ptr<Controller, Deleter> controller)
      : info_(std::move(info)), controller_(std::move(controller)) {}
  PluginInfo info_;
  std::unique_ptr<Controller, Deleter> controller_;
};

class PluginRegistry {
 public:
  PluginRegistry() = default;
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  // Loads every *.so in `directory`, in file-name order. Returns the refusals; a missing or
  // unreadable directory is one refusal naming it.
  std::vector<LoadError> LoadDirectory(const std::filesystem::path& directory);
  // Loads one file. InvalidArgument / AlreadyExists / FailedPrecondition with the reason.
  absl::Status Load(const std::filesystem::path& file);

  std::vector<PluginInfo> List() const;
  // NotFound naming the plugins that are loaded.
  absl::StatusOr<PluginInfo> Find(std::string_view name) const;
  // NotFound for an unknown name, FailedPrecondition for a plugin of another kind, Internal if
  // its factory throws or returns null.
  absl::StatusOr<StyleHandle> CreateGraspStyle(std::string_view name) const;
  absl::StatusOr<ControllerHandle> CreateController(std::string_view name) const;

 private:
  mutable std::shared_mutex mutex_;
  std::map<std::string, PluginInfo, std::less<>> plugins_;
};

// Whether `name` is a dotted lower-case plugin name: "graspd.style.three_point".
bool IsValidPluginName(std::string_view name);

}  // namespace graspd::plugin
