// graspd/server/service/hand_models.h: the hand models a server offers, one per built-in preset,
// built once at start and shared read-only by every call.
#pragma once

#include <map>
#include <string>

#include "absl/status/statusor.h"
#include "server/hand/barrett_hand_model.h"

namespace graspd::service {

class HandModels {
 public:
  HandModels();  // every built-in preset
  // "" means the default preset. NotFound naming the presets there are.
  absl::StatusOr<const hand::BarrettHandModel*> Find(const std::string& preset) const;

 private:
  std::map<std::string, hand::BarrettHandModel, std::less<>> models_;
};

}  // namespace graspd::service
