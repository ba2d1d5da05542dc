// graspd/server/plugin/registry.cpp: the dlopen loader and the exception-proof call wrappers.
#include "server/plugin/registry.h"

#include <dlfcn.h>

#include <algorithm>
#include <exception>
#include <mutex>
#include <system_error>

#include "server/common/strings.h"
#include "server/plugin/sdk/plugin.h"

namespace graspd::plugin {

using graspd::Cat;

class LoadedLibrary {
 public:
  LoadedLibrary(void* handle, std::filesystem::path path)
      : handle_(handle), path_(std::move(path)) {}
  LoadedLibrary(const LoadedLibrary&) = delete;
  LoadedLibrary& operator=(const LoadedLibrary&) = delete;
  ~LoadedLibrary() {
    if (handle_ != nullptr) dlclose(handle_);
  }
  void* handle() const { return handle_; }

 private:
  void* handle_;
  std::filesystem::path path_;
};

namespace {

std::string CurrentExceptionText() {
  try {
    throw;
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "an exception that is not a std::exception";
  }
}

absl::Status Refuse(const std::filesystem::path& file, std::string_view why) {
  return absl::InvalidArgumentError(Cat("plugin ", file.string(), " refused: ", why));
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names)
    out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

bool IsValidPluginName(std::string_view name) {
  if (name.empty() || name.size() > 128) return false;
  bool segment_start = true;
  int dots = 0;
  for (char c : name) {
    if (c == '.') {
      if (segment_start) return false;
      segment_start = true;
      ++dots;
      continue;
    }
    const bool lower = c >= 'a' && c <= 'z';
    const bool rest = (c >= '0' && c <= '9') || c == '_';
    if (segment_start ? !lower : !(lower || rest)) return false;
    segment_start = false;
  }
  return !segment_start && dots >= 1;
}

absl::Status PluginRegistry::Load(const std::filesystem::path& file) {
  dlerror();
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* error = dlerror();
    return Refuse(file, Cat("cannot be opened: ", error ? error : "unknown dlopen error"));
  }
  auto library = std::make_shared<const LoadedLibrary>(handle, file);
  using EntryPoint = const GraspdPluginDescriptor* (*)();
  void* symbol = dlsym(handle, kGraspdPluginEntryPoint);
  if (symbol == nullptr) {
    return Refuse(
        file, Cat("it does not export ", kGraspdPluginEntryPoint, "() (is it a graspd plugin?)"));
  }
  const GraspdPluginDescriptor* d = nullptr;
  try {
    d = reinterpret_cast<EntryPoint>(symbol)();
  } catch (...) {
    return Refuse(file, Cat(kGraspdPluginEntryPoint, "() threw: ", CurrentExceptionText()));
  }
  if (d == nullptr) return Refuse(file, Cat(kGraspdPluginEntryPoint, "() returned null"));
  if (d->abi_version != kGraspdPluginAbiVersion) {
    return Refuse(file, Cat("plugin ABI version ", d->abi_version, ", graspd expects ",
                            kGraspdPluginAbiVersion, " (rebuild it against this SDK)"));
  }
  if (d->descriptor_size != sizeof(GraspdPluginDescriptor)) {
    return Refuse(file, Cat("descriptor size ", d->descriptor_size, ", graspd expects ",
                            sizeof(GraspdPluginDescriptor)));
  }
  if (d->sdk_fingerprint != SdkFingerprint()) {
    return Refuse(file,
                  "built against a different graspd SDK layout or C++ ABI (fingerprint "
                  "mismatch; rebuild it against this SDK)");
  }
  if (d->name == nullptr || !IsValidPluginName(d->name)) {
    return Refuse(file, Cat("name '", d->name ? d->name : "(null)",
                            "' is not dotted lower case (e.g. graspd.style.three_point)"));
  }
  if (d->version == nullptr || d->summary == nullptr) {
    return Refuse(file, Cat("plugin '", d->name, "' has no version or summary"));
  }
  const bool style = d->kind == GraspdPluginKind::kGraspStyle;
  const bool controller = d->kind == GraspdPluginKind::kController;
  if (!style && !controller) {
    return Refuse(
        file, Cat("plugin '", d->name, "' has unknown kind ", static_cast<std::uint32_t>(d->kind)));
  }
  if ((style && (d->create_grasp_style == nullptr || d->destroy_grasp_style == nullptr)) ||
      (controller && (d->create_controller == nullptr || d->destroy_controller == nullptr))) {
    return Refuse(file, Cat("plugin '", d->name, "' lacks the factory of its kind"));
  }
  if (d->option_count > 0 && d->options == nullptr) {
    return Refuse(file, Cat("plugin '", d->name, "' declares options but no specs"));
  }
  const std::span<const OptionSpec> options(d->options, d->option_count);
  if (absl::Status specs = CheckOptionSpecs(options); !specs.ok()) {
    return Refuse(file, Cat("plugin '", d->name, "': ", specs.message()));
  }

  PluginInfo info{d->name, d->version, d->summary, d->kind, file, options, library, d};
  std::unique_lock lock(mutex_);
  if (auto it = plugins_.find(info.name); it != plugins_.end()) {
    return absl::AlreadyExistsError(Cat("plugin ", file.string(), " refused: name '", info.name,
                                        "' is already taken by ", it->second.path.string()));
  }
  plugins_.emplace(info.name, std::move(info));
  return absl::OkStatus();
}

std::vector<LoadError> PluginRegistry::LoadDirectory(const std::filesystem::path& directory) {
  std::vector<LoadError> errors;
  std::error_code ec;
  if (!std::filesystem::is_directory(directory, ec)) {
    errors.push_back({directory, "plugin directory does not exist or is not a directory"});
    return errors;
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(directory, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".so") files.push_back(entry.path());
  }
  if (ec) errors.push_back({directory, Cat("cannot list: ", ec.message())});
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    if (absl::Status status = Load(file); !status.ok()) {
      errors.push_back({file, std::string(status.message())});
    }
  }
  return errors;
}

std::vector<PluginInfo> PluginRegistry::List() const {
  std::shared_lock lock(mutex_);
  std::vector<PluginInfo> out;
  for (const auto& [name, info] : plugins_)
    out.push_back(info);
  return out;
}

absl::StatusOr<PluginInfo> PluginRegistry::Find(std::string_view name) const {
  std::shared_lock lock(mutex_);
  if (auto it = plugins_.find(name); it != plugins_.end()) return it->second;
  std::vector<std::string> names;
  for (const auto& [n, info] : plugins_)
    names.push_back(n);
  return absl::NotFoundError(Cat("no plugin named '", name.substr(0, 128),
                                 "' (loaded: ", names.empty() ? "none" : JoinNames(names), ")"));
}

absl::StatusOr<StyleHandle> PluginRegistry::CreateGraspStyle(std::string_view name) const {
  absl::StatusOr<PluginInfo> info = Find(name);
  if (!info.ok()) return info.status();
  if (info->kind != GraspdPluginKind::kGraspStyle) {
    return absl::FailedPreconditionError(Cat("plugin '", name, "' is not a grasp style"));
  }
  GraspStyle* style = nullptr;
  try {
    style = info->descriptor->create_grasp_style();
  } catch (...) {
    return absl::InternalError(
        Cat("plugin '", name, "': creating the style threw: ", CurrentExceptionText()));
  }
  if (style == nullptr) {
    return absl::InternalError(Cat("plugin '", name, "': factory returned null"));
  }
  StyleHandle::Deleter deleter{info->descriptor->destroy_grasp_style};
  return StyleHandle(*std::move(info),
                     std::unique_ptr<GraspStyle, StyleHandle::Deleter>(style, deleter));
}

absl::StatusOr<ControllerHandle> PluginRegistry::CreateController(std::string_view name) const {
  absl::StatusOr<PluginInfo> info = Find(name);
  if (!info.ok()) return info.status();
  if (info->kind != GraspdPluginKind::kController) {
    return absl::FailedPreconditionError(Cat("plugin '", name, "' is not a controller"));
  }
  Controller* controller = nullptr;
  try {
    controller = info->descriptor->create_controller();
  } catch (...) {
    return absl::InternalError(
        Cat("plugin '", name, "': creating the controller threw: ", CurrentExceptionText()));
  }
  if (controller == nullptr) {
    return absl::InternalError(Cat("plugin '", name, "': factory returned null"));
  }
  ControllerHandle::Deleter deleter{info->descriptor->destroy_controller};
  return ControllerHandle(*std::move(info), std::unique_ptr<Controller, ControllerHandle::Deleter>(
                                                controller, deleter));
}

void StyleHandle::Deleter::operator()(GraspStyle* style) const {
  try {
    destroy(style);
  } catch (...) {
    // A destructor that throws is a plugin bug; swallowing it keeps the server serving.
  }
}

void ControllerHandle::Deleter::operator()(Controller* controller) const {
  try {
    destroy(controller);
  } catch (...) {
  }
}

absl::StatusOr<OptionValues> StyleHandle::ValidateOptions(
    const std::map<std::string, OptionValue>& given) const {
  return plugin::ValidateOptions(info_.name, info_.options, given);
}

absl::StatusOr<OptionValues> ControllerHandle::ValidateOptions(
    const std::map<std::string, OptionValue>& given) const {
  return plugin::ValidateOptions(info_.name, info_.options, given);
}

absl::StatusOr<StyleResult> StyleHandle::Plan(const StyleRequest& request) const {
  if (request.object == nullptr || request.hand == nullptr) {
    return absl::InvalidArgumentError("StyleRequest needs an object and a hand model");
  }
  try {
    return style_->Plan(request);
  } catch (...) {
    return absl::InternalError(
        Cat("plugin '", info_.name, "' failed while planning: ", CurrentExceptionText()));
  }
}

absl::Status ControllerHandle::Reset() {
  try {
    controller_->Reset();
    return absl::OkStatus();
  } catch (...) {
    return absl::InternalError(
        Cat("plugin '", info_.name, "' failed in Reset: ", CurrentExceptionText()));
  }
}

absl::StatusOr<ControlOutput> ControllerHandle::Step(const ControlInput& input) {
  if (input.hand == nullptr || input.targets.empty()) {
    return absl::InvalidArgumentError("ControlInput needs a hand model and at least one target");
  }
  try {
    return controller_->Step(input);
  } catch (...) {
    return absl::InternalError(
        Cat("plugin '", info_.name, "' failed in Step: ", CurrentExceptionText()));
  }
}

}  // namespace graspd::plugin
