#include "tests/client/fake_grasp_service.h"

#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/server_builder.h>

#include <chrono>
#include <thread>

namespace graspd::client::testing {

v1::Outcome FakeOutcome(uint64_t seed, int index) {
  return (seed + static_cast<uint64_t>(index)) % 3 == 0 ? v1::OUTCOME_SLIPPED : v1::OUTCOME_HELD;
}

grpc::Status FakeGraspService::CheckToken(grpc::ServerContext* context) {
  auto found = context->client_metadata().find("authorization");
  std::string authorization;
  if (found != context->client_metadata().end()) {
    authorization.assign(found->second.data(), found->second.size());
  }
  {
    std::lock_guard lock(mutex_);
    last_authorization_ = authorization;
  }
  if (!behaviour_.required_token.empty() &&
      authorization != "Bearer " + behaviour_.required_token) {
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "a bearer token is required");
  }
  if (behaviour_.always_unavailable) {
    return grpc::Status(grpc::StatusCode::UNAVAILABLE, "fake replica is shutting down");
  }
  return grpc::Status::OK;
}

grpc::Status FakeGraspService::ListPlugins(grpc::ServerContext* context,
                                           const v1::ListPluginsRequest*,
                                           v1::ListPluginsResponse* response) {
  if (grpc::Status status = CheckToken(context); !status.ok()) return status;
  for (const char* name :
       {"graspd.style.three_point", "graspd.style.base_plane", "graspd.style.parallel"}) {
    v1::PluginDescription* plugin = response->add_plugins();
    plugin->set_name(name);
    plugin->set_version("0.0.1-fake");
    plugin->set_summary("fake style for client tests");
    plugin->set_kind(v1::PLUGIN_KIND_GRASP_STYLE);
    v1::OptionDescription* option = plugin->add_options();
    option->set_name("clearance_m");
    option->set_type("number");
    option->set_unit("m");
    option->mutable_default_value()->set_number(0.01);
    option->set_max(0.1);
  }
  return grpc::Status::OK;
}

grpc::Status FakeGraspService::UploadObject(grpc::ServerContext* context,
                                            const v1::UploadObjectRequest* request,
                                            v1::UploadObjectResponse* response) {
  if (grpc::Status status = CheckToken(context); !status.ok()) return status;
  if (request->object().has_mesh() && request->object().mesh().data().empty()) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "object.mesh.data: empty");
  }
  response->mutable_summary()->set_object_id("sha256:fake" +
                                             std::to_string(request->object().ByteSizeLong()));
  response->mutable_summary()->set_kind(request->object().has_mesh()         ? "mesh"
                                        : request->object().has_parametric() ? "parametric"
                                                                             : "primitive");
  return grpc::Status::OK;
}

std::vector<v1::StylePlan> FakeGraspService::Plan(
    const v1::ObjectSpec& object,
    const google::protobuf::RepeatedPtrField<v1::StyleSelection>& styles) const {
  std::vector<v1::StylePlan> plans;
  for (const v1::StyleSelection& style : styles) {
    v1::StylePlan plan;
    plan.set_plugin(style.plugin());
    if (behaviour_.empty_plan_objects.count(object.name())) {
      plan.set_reason_if_empty("fake: no antipodal pair on this object");
      plans.push_back(plan);
      continue;
    }
    int count = style.max_candidates() > 0 ? style.max_candidates() : behaviour_.default_candidates;
    for (int i = 0; i < count; ++i) {
      v1::GraspCandidate* candidate = plan.add_candidates();
      candidate->set_style(style.plugin());
      candidate->set_index(i);
      candidate->set_reachable(true);
      candidate->set_score(1.0 - 0.1 * i);
      v1::Metric* metric = candidate->add_metrics();
      metric->set_name("epsilon_l1");
      metric->set_value(0.1 + 0.01 * i);
    }
    plans.push_back(plan);
  }
  return plans;
}

grpc::Status FakeGraspService::PlanGrasps(grpc::ServerContext* context,
                                          const v1::PlanGraspsRequest* request,
                                          v1::PlanGraspsResponse* response) {
  if (grpc::Status status = CheckToken(context); !status.ok()) return status;
  if (request->styles_size() == 0) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "styles: at least one");
  }
  response->mutable_object()->set_object_id("sha256:fake");
  for (v1::StylePlan& plan : Plan(request->object(), request->styles())) {
    *response->add_plans() = std::move(plan);
  }
  return grpc::Status::OK;
}

grpc::Status FakeGraspService::EvaluateGrasps(grpc::ServerContext* context,
                                              const v1::EvaluateGraspsRequest* request,
                                              grpc::ServerWriter<v1::EvaluateGraspsEvent>* writer) {
  ++evaluate_calls_;
  if (grpc::Status status = CheckToken(context); !status.ok()) return status;
  const uint64_t seed = request->seed();
  bool break_this_call = false;
  {
    std::lock_guard lock(mutex_);
    last_request_ = *request;
    int call = ++calls_by_seed_[seed];
    if (call <= behaviour_.unavailable_first_calls_per_seed) {
      return grpc::Status(grpc::StatusCode::UNAVAILABLE, "fake: try again");
    }
    if (behaviour_.break_stream_after_outcomes >= 0 && broken_once_.insert(seed).second) {
      break_this_call = true;
    }
  }
  if (behaviour_.invalid_objects.count(request->object().name())) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        "object.parametric.named.name: unknown surface (fake)");
  }
  std::vector<v1::StylePlan> plans = Plan(request->object(), request->styles());
  int total = 0;
  for (const v1::StylePlan& plan : plans)
    total += plan.candidates_size();
  v1::EvaluateGraspsEvent event;
  event.mutable_progress()->set_stage("planning");
  event.mutable_progress()->set_candidates_total(total);
  writer->Write(event);
  for (const v1::StylePlan& plan : plans) {
    event.Clear();
    *event.mutable_plan() = plan;
    writer->Write(event);
  }
  int sent = 0;
  int held = 0;
  for (const v1::StylePlan& plan : plans) {
    for (const v1::GraspCandidate& candidate : plan.candidates()) {
      if (break_this_call && sent == behaviour_.break_stream_after_outcomes) {
        return grpc::Status(grpc::StatusCode::UNAVAILABLE, "fake: stream broken");
      }
      if (context->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled");
      if (behaviour_.delay_ms_per_candidate > 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(behaviour_.delay_ms_per_candidate));
      }
      event.Clear();
      v1::CandidateOutcome* outcome = event.mutable_outcome();
      *outcome->mutable_candidate() = candidate;
      v1::TrialResult* trial = outcome->mutable_trial();
      trial->set_outcome(FakeOutcome(seed, candidate.index()));
      trial->set_reason(trial->outcome() == v1::OUTCOME_HELD ? "held through the lift"
                                                             : "slipped, 12 mm");
      trial->set_slip_distance_m(trial->outcome() == v1::OUTCOME_HELD ? 0.001 : 0.012);
      trial->set_wall_s(0.01);
      v1::Metric* metric = trial->add_metrics();
      metric->set_name("epsilon_l1");
      metric->set_value(0.2);
      if (request->trajectory_rate_hz() > 0.0) {
        v1::TrajectorySample* sample = trial->mutable_trajectory()->add_samples();
        sample->set_t_s(0.0);
        sample->set_contact_count(3);
      }
      held += trial->outcome() == v1::OUTCOME_HELD;
      writer->Write(event);
      ++sent;
      event.Clear();
      event.mutable_progress()->set_stage("simulating");
      event.mutable_progress()->set_candidates_total(total);
      event.mutable_progress()->set_candidates_done(sent);
      writer->Write(event);
    }
  }
  event.Clear();
  event.mutable_done()->set_candidates(total);
  event.mutable_done()->set_held(held);
  event.mutable_done()->set_wall_s(0.01 * total);
  writer->Write(event);
  std::lock_guard lock(mutex_);
  ++completed_by_seed_[seed];
  return grpc::Status::OK;
}

grpc::Status FakeGraspService::GetHandKinematics(grpc::ServerContext* context,
                                                 const v1::GetHandKinematicsRequest* request,
                                                 v1::GetHandKinematicsResponse* response) {
  if (grpc::Status status = CheckToken(context); !status.ok()) return status;
  if (request->joints().proximal_rad_size() != 3) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "joints.proximal_rad: 3 values");
  }
  response->set_frame("fake palm frame H");
  for (int finger = 1; finger <= 3; ++finger)
    response->add_fingers()->set_finger(finger);
  return grpc::Status::OK;
}

std::map<uint64_t, int> FakeGraspService::completed_by_seed() const {
  std::lock_guard lock(mutex_);
  return completed_by_seed_;
}

v1::EvaluateGraspsRequest FakeGraspService::last_request() const {
  std::lock_guard lock(mutex_);
  return last_request_;
}

std::string FakeGraspService::last_authorization() const {
  std::lock_guard lock(mutex_);
  return last_authorization_;
}

FakeServer::FakeServer(FakeBehaviour behaviour,
                       std::shared_ptr<grpc::ServerCredentials> credentials)
    : service_(std::move(behaviour)) {
  grpc::EnableDefaultHealthCheckService(true);
  grpc::ServerBuilder builder;
  builder.AddListeningPort("127.0.0.1:0",
                           credentials ? credentials : grpc::InsecureServerCredentials(), &port_);
  builder.RegisterService(&service_);
  server_ = builder.BuildAndStart();
  address_ = "127.0.0.1:" + std::to_string(port_);
  SetServing(true);
}

FakeServer::~FakeServer() {
  Shutdown();
}

void FakeServer::SetServing(bool serving) {
  if (server_ && server_->GetHealthCheckService()) {
    server_->GetHealthCheckService()->SetServingStatus(serving);
  }
}

void FakeServer::Shutdown() {
  if (!server_) return;
  SetServing(false);
  server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
  server_->Wait();
  server_.reset();
}

}  // namespace graspd::client::testing
