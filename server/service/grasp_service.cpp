// graspd/server/service/grasp_service.cpp
#include "server/service/grasp_service.h"

#include "server/common/strings.h"
#include "server/service/logging.h"
#include "server/service/plugin_conversion.h"

namespace graspd::service {
namespace {

grpc::ServerUnaryReactor* FinishNow(grpc::CallbackServerContext* context, grpc::Status status) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(std::move(status));
  return reactor;
}

// A stream that ends at once with `status` (for refusals before any work starts).
class FailedWriteReactor final : public grpc::ServerWriteReactor<v1::EvaluateGraspsEvent> {
 public:
  explicit FailedWriteReactor(grpc::Status status) { Finish(std::move(status)); }
  void OnDone() override { delete this; }
};

grpc::Status NotYet(const char* rpc, const char* part) {
  return grpc::Status(grpc::StatusCode::UNIMPLEMENTED,
                      Cat(rpc, " is not available in this build yet: it needs ", part));
}

}  // namespace

GraspServiceImpl::GraspServiceImpl(const ServerConfig& config,
                                   const plugin::PluginRegistry& registry, WorkerPool& pool)
    : config_(config), registry_(registry), pool_(pool), token_check_(config.auth_token) {}

grpc::ServerUnaryReactor* GraspServiceImpl::ListPlugins(grpc::CallbackServerContext* context,
                                                        const v1::ListPluginsRequest*,
                                                        v1::ListPluginsResponse* response) {
  if (grpc::Status auth = token_check_.Check(*context); !auth.ok()) return FinishNow(context, auth);
  for (const plugin::PluginInfo& info : registry_.List()) {
    *response->add_plugins() = ToProto(info);
  }
  return FinishNow(context, grpc::Status::OK);
}

grpc::ServerUnaryReactor* GraspServiceImpl::UploadObject(grpc::CallbackServerContext* context,
                                                         const v1::UploadObjectRequest*,
                                                         v1::UploadObjectResponse*) {
  if (grpc::Status auth = token_check_.Check(*context); !auth.ok()) return FinishNow(context, auth);
  return FinishNow(context, NotYet("UploadObject", "the object models (server/geometry)"));
}

grpc::ServerUnaryReactor* GraspServiceImpl::PlanGrasps(grpc::CallbackServerContext* context,
                                                       const v1::PlanGraspsRequest*,
                                                       v1::PlanGraspsResponse*) {
  if (grpc::Status auth = token_check_.Check(*context); !auth.ok()) return FinishNow(context, auth);
  return FinishNow(context, NotYet("PlanGrasps", "the grasp-style plugins"));
}

grpc::ServerWriteReactor<v1::EvaluateGraspsEvent>* GraspServiceImpl::EvaluateGrasps(
    grpc::CallbackServerContext* context, const v1::EvaluateGraspsRequest*) {
  if (grpc::Status auth = token_check_.Check(*context); !auth.ok()) {
    return new FailedWriteReactor(auth);
  }
  return new FailedWriteReactor(NotYet("EvaluateGrasps", "the Bullet trials (server/sim)"));
}

grpc::ServerUnaryReactor* GraspServiceImpl::GetHandKinematics(grpc::CallbackServerContext* context,
                                                              const v1::GetHandKinematicsRequest*,
                                                              v1::GetHandKinematicsResponse*) {
  if (grpc::Status auth = token_check_.Check(*context); !auth.ok()) return FinishNow(context, auth);
  return FinishNow(context, NotYet("GetHandKinematics", "the hand model (server/hand)"));
}

}  // namespace graspd::service
