// graspd/server/service/grasp_service.cpp
#include "server/service/grasp_service.h"

#include <chrono>
#include <map>
#include <optional>

#include "server/common/strings.h"
#include "server/service/candidate_conversion.h"
#include "server/service/evaluate_reactor.h"
#include "server/service/hand_conversion.h"
#include "server/service/kinematic_evaluation.h"
#include "server/service/logging.h"
#include "server/service/planning.h"
#include "server/service/plugin_conversion.h"
#include "server/service/status_conversion.h"

namespace graspd::service {
namespace {

grpc::ServerUnaryReactor* FinishNow(grpc::CallbackServerContext* context, grpc::Status status) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(std::move(status));
  return reactor;
}

// A unary call whose cancellation (by the client, or by its deadline: gRPC cancels the call
// when it passes) sets a flag the job hands to plugins, which poll it (grasp_style.h).
class CancellableUnaryReactor final : public grpc::ServerUnaryReactor {
 public:
  const std::atomic<bool>* cancelled_flag() const { return &cancelled_; }
  void OnCancel() override { cancelled_ = true; }
  void OnDone() override { delete this; }

 private:
  std::atomic<bool> cancelled_{false};
};

// A stream that ends at once with `status` (for refusals before any work starts).
class FailedWriteReactor final : public grpc::ServerWriteReactor<v1::EvaluateGraspsEvent> {
 public:
  explicit FailedWriteReactor(grpc::Status status) { Finish(std::move(status)); }
  void OnDone() override { delete this; }
};

}  // namespace

GraspServiceImpl::GraspServiceImpl(const ServerConfig& config,
                                   const plugin::PluginRegistry& registry, const HandModels& hands,
                                   ObjectStore& objects, WorkerPool& pool)
    : config_(config),
      registry_(registry),
      hands_(hands),
      objects_(objects),
      pool_(pool),
      token_check_(config.auth_token) {}

grpc::ServerUnaryReactor* GraspServiceImpl::ListPlugins(grpc::CallbackServerContext* context,
                                                        const v1::ListPluginsRequest*,
                                                        v1::ListPluginsResponse* response) {
  if (grpc::Status auth = token_check_.Check(*context); !auth.ok()) return FinishNow(context, auth);
  for (const plugin::PluginInfo& info : registry_.List()) {
    *response->add_plugins() = ToProto(info);
  }
  return FinishNow(context, grpc::Status::OK);
}

ObjectLimits GraspServiceImpl::object_limits() const {
  ObjectLimits limits;
  limits.max_mesh_bytes = std::min<std::int64_t>(config_.max_message_bytes, 64ll << 20);
  limits.max_mesh_triangles = config_.max_mesh_triangles;
  return limits;
}

grpc::ServerUnaryReactor* GraspServiceImpl::RunOnPool(grpc::CallbackServerContext* context,
                                                      PoolWork work) {
  auto* reactor = new CancellableUnaryReactor;
  if (context->deadline() <= std::chrono::system_clock::now()) {
    reactor->Finish(grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                                 "the deadline passed before the work could start"));
    return reactor;
  }
  // The reactor lives until the job finishes it (gRPC calls OnDone only after Finish).
  const bool queued = pool_.TrySubmit([context, reactor, work = std::move(work)] {
    grpc::Status status;
    try {
      status = context->IsCancelled()
                   ? grpc::Status(grpc::StatusCode::CANCELLED, "cancelled before it started")
                   : work(reactor->cancelled_flag());
    } catch (const std::exception& e) {
      Log(LogLevel::kError, "handler threw", {{"what", std::string(e.what())}});
      status = grpc::Status(grpc::StatusCode::INTERNAL, Cat("internal error: ", e.what()));
    } catch (...) {
      status = grpc::Status(grpc::StatusCode::INTERNAL, "internal error");
    }
    reactor->Finish(status);
  });
  if (!queued) {
    reactor->Finish(
        grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                     Cat("the work queue is full (", pool_.queue_capacity(), " waiting, ",
                         pool_.workers(), " running); retry later or on another server")));
  }
  return reactor;
}

grpc::ServerUnaryReactor* GraspServiceImpl::UploadObject(grpc::CallbackServerContext* context,
                                                         const v1::UploadObjectRequest* request,
                                                         v1::UploadObjectResponse* response) {
  if (grpc::Status auth = token_check_.Check(*context); !auth.ok()) return FinishNow(context, auth);
  if (absl::Status s = CheckObjectShape(request->object(), "object"); !s.ok()) {
    return FinishNow(context, ToGrpc(s));
  }
  if (request->object().has_object_id()) {
    return FinishNow(context, grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                                           "object: upload the object itself, not an object_id"));
  }
  return RunOnPool(context, [this, request, response](const std::atomic<bool>*) -> grpc::Status {
    const std::string id = ContentAddress(request->object());
    std::shared_ptr<const BuiltObject> object = objects_.Get(id);
    bool cached = object != nullptr;
    if (!object) {
      absl::StatusOr<BuiltObject> built = BuildObject(request->object(), object_limits(), "object");
      if (!built.ok()) return ToGrpc(built.status());
      object = std::make_shared<const BuiltObject>(*std::move(built));
      cached = objects_.Put(id, object);
    }
    *response->mutable_summary() = Summarise(*object, id);
    response->set_already_cached(cached);
    return grpc::Status::OK;
  });
}

grpc::ServerUnaryReactor* GraspServiceImpl::PlanGrasps(grpc::CallbackServerContext* context,
                                                       const v1::PlanGraspsRequest* request,
                                                       v1::PlanGraspsResponse* response) {
  if (grpc::Status auth = token_check_.Check(*context); !auth.ok()) return FinishNow(context, auth);
  if (absl::Status s = CheckObjectShape(request->object(), "object"); !s.ok()) {
    return FinishNow(context, ToGrpc(s));
  }
  absl::StatusOr<const hand::BarrettHandModel*> hand = hands_.Find(request->hand_preset());
  if (!hand.ok()) return FinishNow(context, ToGrpc(hand.status()));
  absl::StatusOr<double> friction =
      CheckFriction(request->friction_coefficient(), 0.5, "friction_coefficient");
  if (!friction.ok()) return FinishNow(context, ToGrpc(friction.status()));
  absl::StatusOr<std::vector<PreparedStyle>> styles = PrepareStyles(request->styles(), registry_);
  if (!styles.ok()) return FinishNow(context, ToGrpc(styles.status()));
  auto prepared = std::make_shared<std::vector<PreparedStyle>>(*std::move(styles));
  return RunOnPool(context, [this, context, request, response, prepared, model = *hand,
                             mu = *friction](const std::atomic<bool>* cancelled) {
    return RunPlanning(*context, *request, *model, *prepared, mu, cancelled, *response);
  });
}

grpc::Status GraspServiceImpl::RunPlanning(const grpc::CallbackServerContext& context,
                                           const v1::PlanGraspsRequest& request,
                                           const hand::BarrettHandModel& model,
                                           const std::vector<PreparedStyle>& styles,
                                           double friction, const std::atomic<bool>* cancelled,
                                           v1::PlanGraspsResponse& response) {
  // A style that saw the flag returns early with what it had: the call ends CANCELLED or
  // DEADLINE_EXCEEDED, never OK with a cut-short plan.
  auto stopped = [&]() -> std::optional<grpc::Status> {
    if (context.deadline() <= std::chrono::system_clock::now()) {
      return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED, "deadline passed while planning");
    }
    if (cancelled->load() || context.IsCancelled()) {
      return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled");
    }
    return std::nullopt;
  };
  absl::StatusOr<std::shared_ptr<const BuiltObject>> object =
      ResolveObject(request.object(), objects_, object_limits(), "object");
  if (!object.ok()) return ToGrpc(object.status());
  const std::string id = request.object().has_object_id() ? request.object().object_id()
                                                          : ContentAddress(request.object());
  *response.mutable_object() = Summarise(**object, id);
  for (std::size_t i = 0; i < styles.size(); ++i) {
    if (auto s = stopped()) return *s;
    absl::StatusOr<StyleRun> run =
        RunStyle(styles[i], **object, model, friction, request.seed() + 7919 * i, cancelled);
    if (!run.ok()) return ToGrpc(run.status());
    *response.add_plans() = std::move(run->plan);
  }
  if (auto s = stopped()) return *s;
  return grpc::Status::OK;
}

grpc::ServerWriteReactor<v1::EvaluateGraspsEvent>* GraspServiceImpl::EvaluateGrasps(
    grpc::CallbackServerContext* context, const v1::EvaluateGraspsRequest* request) {
  if (grpc::Status auth = token_check_.Check(*context); !auth.ok()) {
    return new FailedWriteReactor(auth);
  }
  if (absl::Status s = CheckObjectShape(request->object(), "object"); !s.ok()) {
    return new FailedWriteReactor(ToGrpc(s));
  }
  absl::StatusOr<const hand::BarrettHandModel*> hand = hands_.Find(request->hand_preset());
  if (!hand.ok()) return new FailedWriteReactor(ToGrpc(hand.status()));
  absl::StatusOr<std::vector<PreparedStyle>> styles = PrepareStyles(request->styles(), registry_);
  if (!styles.ok()) return new FailedWriteReactor(ToGrpc(styles.status()));
  absl::StatusOr<EvaluationSettings> settings = PrepareEvaluation(*request);
  if (!settings.ok()) return new FailedWriteReactor(ToGrpc(settings.status()));
  if (context->deadline() <= std::chrono::system_clock::now()) {
    return new FailedWriteReactor(grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                                               "the deadline passed before the work could start"));
  }

  auto stream = std::make_shared<EvaluateStream>();
  auto* reactor = new EvaluateReactor(stream);
  auto prepared = std::make_shared<std::vector<PreparedStyle>>(*std::move(styles));
  const bool queued = pool_.TrySubmit([this, context, request, stream, prepared, model = *hand,
                                       evaluation = *std::move(settings)] {
    try {
      stream->Close(RunEvaluation(*context, *request, *model, *prepared, evaluation, *stream));
    } catch (const std::exception& e) {
      Log(LogLevel::kError, "evaluation threw", {{"what", std::string(e.what())}});
      stream->Close(grpc::Status(grpc::StatusCode::INTERNAL, Cat("internal error: ", e.what())));
    }
  });
  if (!queued) {
    stream->Close(grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                               Cat("the work queue is full (", pool_.queue_capacity(),
                                   " waiting); retry later or on another server")));
  }
  return reactor;
}

grpc::Status GraspServiceImpl::RunEvaluation(const grpc::CallbackServerContext& context,
                                             const v1::EvaluateGraspsRequest& request,
                                             const hand::BarrettHandModel& model,
                                             const std::vector<PreparedStyle>& styles,
                                             const EvaluationSettings& settings,
                                             EvaluateStream& stream) {
  const auto start = std::chrono::steady_clock::now();
  auto progress = [&stream](int total, int done, const char* stage) {
    v1::EvaluateGraspsEvent event;
    event.mutable_progress()->set_candidates_total(total);
    event.mutable_progress()->set_candidates_done(done);
    event.mutable_progress()->set_stage(stage);
    stream.Push(std::move(event));
  };
  auto stopped = [&]() -> std::optional<grpc::Status> {
    if (stream.cancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled");
    if (context.deadline() <= std::chrono::system_clock::now()) {
      return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED, "deadline passed while evaluating");
    }
    return std::nullopt;
  };

  absl::StatusOr<std::shared_ptr<const BuiltObject>> object =
      ResolveObject(request.object(), objects_, object_limits(), "object");
  if (!object.ok()) return ToGrpc(object.status());
  // An open surface with no faithful solid (the paper's Table 1 particle and plane) is planned
  // but not simulated: each candidate's outcome says so.
  // Kinematic mode closes the fingers with FCL instead (kinematic_evaluation.h): no Bullet.
  // An open surface with a faithful solid (sim::SimulationSolid) is simulated as its hull.
  const sim::SolidSupport solid = sim::SimulationSolid(*(*object)->model);
  const bool simulate = solid.simulable && !settings.kinematic;
  std::shared_ptr<const sim::SimObject> sim_object;
  if (simulate) {
    try {
      sim::SimObjectOptions options;
      // An open surface has no mass of its own: its hull's at water density (1000 kg/m^3).
      options.mass_kg = (*object)->mass_kg > 0.0 ? (*object)->mass_kg : 1000.0 * solid.volume_m3;
      sim_object = sim::SimObject::Create((*object)->model, options);
    } catch (const std::invalid_argument& e) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, Cat("object: ", e.what()));
    }
  }
  std::shared_ptr<const sim::SimHand> sim_hand = simulate ? sim_hands_.Get(model) : nullptr;

  progress(0, 0, "planning");
  std::vector<std::pair<std::string, plugin::GraspCandidate>> candidates;
  for (std::size_t i = 0; i < styles.size(); ++i) {
    if (auto s = stopped()) return *s;
    absl::StatusOr<StyleRun> run = RunStyle(styles[i], **object, model, settings.friction,
                                            request.seed() + 7919 * i, stream.cancelled_flag());
    if (!run.ok()) return ToGrpc(run.status());
    for (auto& c : run->candidates)
      candidates.emplace_back(styles[i].handle.info().name, c);
    v1::EvaluateGraspsEvent event;
    *event.mutable_plan() = std::move(run->plan);
    stream.Push(std::move(event));
  }

  const int total = static_cast<int>(candidates.size());
  progress(total, 0, "simulating");
  int held = 0;
  std::map<std::string, int> index_in_style;
  for (int k = 0; k < total; ++k) {
    if (auto s = stopped()) return *s;
    const auto& [style, candidate] = candidates[static_cast<std::size_t>(k)];
    if (settings.kinematic) {
      absl::StatusOr<v1::TrialResult> closed =
          EvaluateKinematically((*object)->model, model, candidate, settings);
      if (!closed.ok()) return ToGrpc(closed.status());
      v1::EvaluateGraspsEvent event;
      *event.mutable_outcome()->mutable_candidate() =
          ToProto(candidate, style, index_in_style[style]++);
      *event.mutable_outcome()->mutable_trial() = *std::move(closed);
      stream.Push(std::move(event));
      progress(total, k + 1, "closing");
      continue;
    }
    if (!simulate) {
      v1::EvaluateGraspsEvent event;
      *event.mutable_outcome()->mutable_candidate() =
          ToProto(candidate, style, index_in_style[style]++);
      event.mutable_outcome()->mutable_trial()->set_outcome(v1::OUTCOME_NOT_SIMULATED);
      event.mutable_outcome()->mutable_trial()->set_reason(
          Cat("not simulated: ", solid.description));
      stream.Push(std::move(event));
      progress(total, k + 1, "simulating");
      continue;
    }
    sim::TrialRequest trial;
    trial.hand = sim_hand;
    trial.object = sim_object;
    trial.grasp = GraspPoseOf(candidate);
    trial.protocol = settings.protocol;
    trial.X_WO = settings.X_WO;
    trial.object_friction = settings.friction;
    trial.hand_friction = 1.0;  // so that the pair's product is the requested mu
    trial.solver.time_step_s = settings.time_step_s;
    trial.trajectory = settings.trajectory;
    trial.seed = request.seed() + static_cast<std::uint64_t>(k);
    trial.cancelled = stream.cancelled_flag();
    const auto trial_start = std::chrono::steady_clock::now();
    sim::TrialResult result;
    try {
      const TrialInFlight in_flight(metrics_);
      result = sim::RunTrial(trial);
    } catch (const std::invalid_argument& e) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, Cat("trial: ", e.what()));
    }
    if (result.outcome == sim::Outcome::kCancelled) {
      return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled during a trial");
    }
    if (result.outcome == sim::Outcome::kHeld) ++held;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - trial_start).count();
    v1::EvaluateGraspsEvent event;
    *event.mutable_outcome()->mutable_candidate() =
        ToProto(candidate, style, index_in_style[style]++);
    *event.mutable_outcome()->mutable_trial() = ToProto(result, wall);
    stream.Push(std::move(event));
    progress(total, k + 1, "simulating");
  }
  v1::EvaluateGraspsEvent done;
  done.mutable_done()->set_candidates(total);
  done.mutable_done()->set_held(held);
  done.mutable_done()->set_wall_s(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  stream.Push(std::move(done));
  return grpc::Status::OK;
}

// Forward kinematics costs well under a microsecond: it runs on the gRPC thread.
grpc::ServerUnaryReactor* GraspServiceImpl::GetHandKinematics(
    grpc::CallbackServerContext* context, const v1::GetHandKinematicsRequest* request,
    v1::GetHandKinematicsResponse* response) {
  if (grpc::Status auth = token_check_.Check(*context); !auth.ok()) return FinishNow(context, auth);
  absl::StatusOr<const hand::BarrettHandModel*> model = hands_.Find(request->hand_preset());
  if (!model.ok()) return FinishNow(context, ToGrpc(model.status()));
  absl::StatusOr<hand::HandState> state = FromProto(request->joints(), **model, "joints");
  if (!state.ok()) return FinishNow(context, ToGrpc(state.status()));
  *response = KinematicsToProto(**model, *state);
  return FinishNow(context, grpc::Status::OK);
}

}  // namespace graspd::service
