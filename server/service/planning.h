// graspd/server/service/planning.h: the steps of PlanGrasps and EvaluateGrasps that do not
// depend on gRPC: resolving the object, checking the style selections, running the styles.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "graspd/v1/grasp_service.pb.h"
#include "server/hand/barrett_hand_model.h"
#include "server/plugin/registry.h"
#include "server/service/object_conversion.h"
#include "server/service/object_store.h"

namespace graspd::service {

struct PreparedStyle {
  plugin::StyleHandle handle;
  plugin::OptionValues options;
  int max_candidates = 4;
};

// Checks every selection (1..16 of them): a known grasp-style plugin (NotFound otherwise),
// valid options (InvalidArgument naming styles[i].options), max_candidates in [0, 64].
absl::StatusOr<std::vector<PreparedStyle>> PrepareStyles(
    const google::protobuf::RepeatedPtrField<v1::StyleSelection>& selections,
    const plugin::PluginRegistry& registry);

// 0 means `default_mu`; otherwise (0, 5]. InvalidArgument naming `field`.
absl::StatusOr<double> CheckFriction(double mu, double default_mu, const std::string& field);

// Cheap structural checks of an object spec that can run on a gRPC thread: a shape is set, an
// object_id looks like one, the name is not too long (CheckObjectName).
absl::Status CheckObjectShape(const v1::ObjectSpec& spec, const std::string& field);

// An object_id from the store (NotFound if evicted or unknown), or the inline spec built.
absl::StatusOr<std::shared_ptr<const BuiltObject>> ResolveObject(const v1::ObjectSpec& spec,
                                                                 ObjectStore& store,
                                                                 const ObjectLimits& limits,
                                                                 const std::string& field);

struct StyleRun {
  v1::StylePlan plan;
  std::vector<plugin::GraspCandidate> candidates;  // the same candidates, for simulation
};

// Runs one style; a plugin failure is Internal naming the plugin.
absl::StatusOr<StyleRun> RunStyle(const PreparedStyle& style, const BuiltObject& object,
                                  const hand::BarrettHandModel& hand, double friction,
                                  std::uint64_t seed, const std::atomic<bool>* cancelled);

}  // namespace graspd::service
