// graspd/server/service/hand_models.cpp
#include "server/service/hand_models.h"

#include "server/common/strings.h"

namespace graspd::service {

HandModels::HandModels() {
  for (const std::string& preset : hand::BarrettHandModel::BuiltinPresets()) {
    models_.emplace(preset, hand::BarrettHandModel::Builtin(preset));
  }
}

absl::StatusOr<const hand::BarrettHandModel*> HandModels::Find(const std::string& preset) const {
  const std::string name =
      preset.empty() ? std::string(hand::BarrettHandModel::kDefaultPreset) : preset;
  if (auto it = models_.find(name); it != models_.end()) return &it->second;
  std::string known;
  for (const auto& [n, model] : models_)
    known += (known.empty() ? "" : ", ") + n;
  return absl::NotFoundError(
      Cat("hand_preset '", name.substr(0, 64), "' is not known (presets: ", known, ")"));
}

}  // namespace graspd::service
