// graspd/server/service/servo_service.h: graspd.v1.ServoService on gRPC's callback API - the
// bidirectional Servo stream (proto/graspd/v1/servo_service.proto).
//
// One reactor per call, strictly one step at a time: a read, then its work on the WorkerPool
// (setup: planning and the world; frame: vision, control and physics; end: the lift check),
// then its write, then the next read. gRPC's threads only authenticate, read and write; no
// physics or vision runs on them. A full queue ends the call RESOURCE_EXHAUSTED. The work
// holds the stream's state by shared_ptr and the reactor is only touched by whoever holds the
// step, so a cancelled call never races a running job. No exception leaves a handler: a job
// that throws ends the call INTERNAL.
#pragma once

#include "graspd/v1/servo_service.grpc.pb.h"
#include "server/plugin/registry.h"
#include "server/service/auth.h"
#include "server/service/hand_models.h"
#include "server/service/object_store.h"
#include "server/service/server_config.h"
#include "server/service/worker_pool.h"

namespace graspd::service {

class ServoServiceImpl final : public graspd::v1::ServoService::CallbackService {
 public:
  ServoServiceImpl(const ServerConfig& config, const plugin::PluginRegistry& registry,
                   const HandModels& hands, ObjectStore& objects, WorkerPool& pool);

  grpc::ServerBidiReactor<v1::ServoRequest, v1::ServoResponse>* Servo(
      grpc::CallbackServerContext* context) override;

 private:
  const ServerConfig& config_;
  const plugin::PluginRegistry& registry_;
  const HandModels& hands_;
  ObjectStore& objects_;
  WorkerPool& pool_;
  TokenCheck token_check_;
};

}  // namespace graspd::service
