// graspd/server/service/grasp_service.h: graspd.v1.GraspService on gRPC's callback API.
//
// Handlers run on gRPC's threads only long enough to authenticate, validate and queue: planning
// and physics run on the WorkerPool. A full queue answers RESOURCE_EXHAUSTED at once. A job
// polls its JobControl, which the call's cancellation and deadline feed, and stops early.
// No exception leaves a handler: every job is wrapped and an escaped exception becomes INTERNAL.
#pragma once

#include <atomic>
#include <functional>
#include <memory>

#include "graspd/v1/grasp_service.grpc.pb.h"
#include "server/plugin/registry.h"
#include "server/service/auth.h"
#include "server/service/evaluate_reactor.h"
#include "server/service/evaluation.h"
#include "server/service/hand_models.h"
#include "server/service/metrics_service.h"
#include "server/service/object_store.h"
#include "server/service/planning.h"
#include "server/service/server_config.h"
#include "server/service/worker_pool.h"

namespace graspd::service {

class GraspServiceImpl final : public graspd::v1::GraspService::CallbackService {
 public:
  GraspServiceImpl(const ServerConfig& config, const plugin::PluginRegistry& registry,
                   const HandModels& hands, ObjectStore& objects, WorkerPool& pool);
  // Where trials in flight are counted (calls are counted by the server's interceptor); set
  // before serving, or never (no metrics).
  void set_metrics(ServiceMetrics* metrics) { metrics_ = metrics; }

  grpc::ServerUnaryReactor* ListPlugins(grpc::CallbackServerContext* context,
                                        const v1::ListPluginsRequest* request,
                                        v1::ListPluginsResponse* response) override;
  grpc::ServerUnaryReactor* UploadObject(grpc::CallbackServerContext* context,
                                         const v1::UploadObjectRequest* request,
                                         v1::UploadObjectResponse* response) override;
  grpc::ServerUnaryReactor* PlanGrasps(grpc::CallbackServerContext* context,
                                       const v1::PlanGraspsRequest* request,
                                       v1::PlanGraspsResponse* response) override;
  grpc::ServerWriteReactor<v1::EvaluateGraspsEvent>* EvaluateGrasps(
      grpc::CallbackServerContext* context, const v1::EvaluateGraspsRequest* request) override;
  grpc::ServerUnaryReactor* GetHandKinematics(grpc::CallbackServerContext* context,
                                              const v1::GetHandKinematicsRequest* request,
                                              v1::GetHandKinematicsResponse* response) override;

 private:
  // A job's work: returns the call's status; `cancelled` turns true when the call is
  // cancelled or its deadline passes (for plugins, which poll it).
  using PoolWork = std::function<grpc::Status(const std::atomic<bool>* cancelled)>;
  // Queues `work` on the pool and finishes the call with its status; RESOURCE_EXHAUSTED at
  // once when the queue is full.
  grpc::ServerUnaryReactor* RunOnPool(grpc::CallbackServerContext* context, PoolWork work);
  ObjectLimits object_limits() const;
  // Runs every style on the object (resolved or built here, on a worker).
  grpc::Status RunPlanning(const grpc::CallbackServerContext& context,
                           const v1::PlanGraspsRequest& request,
                           const hand::BarrettHandModel& model,
                           const std::vector<PreparedStyle>& styles, double friction,
                           const std::atomic<bool>* cancelled, v1::PlanGraspsResponse& response);
  // Plans with every style and runs a trial per candidate, pushing events; returns the status
  // the call ends with.
  grpc::Status RunEvaluation(const grpc::CallbackServerContext& context,
                             const v1::EvaluateGraspsRequest& request,
                             const hand::BarrettHandModel& model,
                             const std::vector<PreparedStyle>& styles,
                             const EvaluationSettings& settings, EvaluateStream& stream);

  const ServerConfig& config_;
  const plugin::PluginRegistry& registry_;
  const HandModels& hands_;
  ObjectStore& objects_;
  WorkerPool& pool_;
  TokenCheck token_check_;
  SimHands sim_hands_;
  ServiceMetrics* metrics_ = nullptr;
};

}  // namespace graspd::service
