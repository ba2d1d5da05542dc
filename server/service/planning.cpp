// graspd/server/service/planning.cpp
#include "server/service/planning.h"

#include <chrono>
#include <cmath>

#include "server/common/strings.h"
#include "server/service/candidate_conversion.h"
#include "server/service/plugin_conversion.h"

namespace graspd::service {

absl::StatusOr<std::vector<PreparedStyle>> PrepareStyles(
    const google::protobuf::RepeatedPtrField<v1::StyleSelection>& selections,
    const plugin::PluginRegistry& registry) {
  if (selections.empty() || selections.size() > 16) {
    return absl::InvalidArgumentError(
        Cat("styles: ", selections.size(), " given, need between 1 and 16"));
  }
  std::vector<PreparedStyle> out;
  for (int i = 0; i < selections.size(); ++i) {
    const v1::StyleSelection& s = selections[i];
    const std::string field = Cat("styles[", i, "]");
    absl::StatusOr<plugin::StyleHandle> handle = registry.CreateGraspStyle(s.plugin());
    if (!handle.ok()) {
      return absl::Status(handle.status().code(),
                          Cat(field, ".plugin: ", handle.status().message()));
    }
    absl::StatusOr<std::map<std::string, plugin::OptionValue>> given =
        FromProto(s.options(), field + ".options");
    if (!given.ok()) return given.status();
    absl::StatusOr<plugin::OptionValues> options = handle->ValidateOptions(*given);
    if (!options.ok()) {
      return absl::InvalidArgumentError(Cat(field, ".options: ", options.status().message()));
    }
    if (s.max_candidates() < 0 || s.max_candidates() > 64) {
      return absl::InvalidArgumentError(
          Cat(field, ".max_candidates = ", s.max_candidates(), ": must lie in [0, 64] (0: 4)"));
    }
    out.push_back({*std::move(handle), *std::move(options),
                   s.max_candidates() == 0 ? 4 : s.max_candidates()});
  }
  return out;
}

absl::StatusOr<double> CheckFriction(double mu, double default_mu, const std::string& field) {
  if (mu == 0.0) return default_mu;
  if (!std::isfinite(mu) || mu < 0.0 || mu > 5.0) {
    return absl::InvalidArgumentError(Cat(field, " = ", mu, ": must lie in (0, 5] (0: default)"));
  }
  return mu;
}

absl::Status CheckObjectShape(const v1::ObjectSpec& spec, const std::string& field) {
  if (spec.shape_case() == v1::ObjectSpec::SHAPE_NOT_SET) {
    return absl::InvalidArgumentError(
        Cat(field, ": no shape set (primitive, parametric, mesh or object_id)"));
  }
  if (spec.shape_case() == v1::ObjectSpec::kObjectId && spec.object_id().rfind("sha256:", 0) != 0) {
    return absl::InvalidArgumentError(Cat(field, ".object_id = '", spec.object_id().substr(0, 80),
                                          "': not an id from UploadObject (sha256:...)"));
  }
  return CheckObjectName(spec, field);
}

absl::StatusOr<std::shared_ptr<const BuiltObject>> ResolveObject(const v1::ObjectSpec& spec,
                                                                 ObjectStore& store,
                                                                 const ObjectLimits& limits,
                                                                 const std::string& field) {
  if (spec.shape_case() == v1::ObjectSpec::kObjectId) {
    std::shared_ptr<const BuiltObject> stored = store.Get(spec.object_id());
    if (!stored) {
      return absl::NotFoundError(Cat(field, ".object_id '", spec.object_id().substr(0, 80),
                                     "' is not on this server (upload it again)"));
    }
    return stored;
  }
  absl::StatusOr<BuiltObject> built = BuildObject(spec, limits, field);
  if (!built.ok()) return built.status();
  return std::make_shared<const BuiltObject>(*std::move(built));
}

absl::StatusOr<StyleRun> RunStyle(const PreparedStyle& style, const BuiltObject& object,
                                  const hand::BarrettHandModel& hand, double friction,
                                  std::uint64_t seed, const std::atomic<bool>* cancelled) {
  plugin::StyleRequest request;
  request.object = object.model.get();
  request.hand = &hand;
  request.options = style.options;
  request.friction_coefficient = friction;
  request.seed = seed;
  request.max_candidates = style.max_candidates;
  request.cancelled = cancelled;
  const auto start = std::chrono::steady_clock::now();
  absl::StatusOr<plugin::StyleResult> result = style.handle.Plan(request);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!result.ok()) return result.status();
  v1::StylePlan plan;
  plan.set_plugin(style.handle.info().name);
  const int count =
      std::min<int>(style.max_candidates, static_cast<int>(result->candidates.size()));
  for (int i = 0; i < count; ++i) {
    *plan.add_candidates() =
        ToProto(result->candidates[static_cast<std::size_t>(i)], style.handle.info().name, i);
  }
  if (plan.candidates().empty()) {
    plan.set_reason_if_empty(result->reason_if_empty.empty() ? "the style found no grasp"
                                                             : result->reason_if_empty);
  }
  plan.set_planning_time_s(seconds);
  result->candidates.resize(static_cast<std::size_t>(count));
  return StyleRun{std::move(plan), std::move(result->candidates)};
}

}  // namespace graspd::service
