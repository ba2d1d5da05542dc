// graspd/client/grasp_client.h: graspctl's calls to graspd.v1.GraspService.
//
// A thin layer over the generated stub that applies CallOptions (deadline, bearer token) to
// every call and reads EvaluateGrasps' server stream into a callback. It works with any server
// implementing GraspService (tests use an in-process fake). Thread-safe: gRPC stubs are.
#pragma once

#include <grpcpp/channel.h>
#include <grpcpp/client_context.h>

#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include "client/channel.h"
#include "graspd/v1/grasp_service.grpc.pb.h"

namespace graspd::client {

namespace v1 = ::graspd::v1;

// Lets one thread cancel the calls other threads have in flight (Ctrl-C during a campaign).
class CallCanceller {
 public:
  // A context added after CancelAll() is cancelled at once.
  void Add(grpc::ClientContext* context);
  void Remove(grpc::ClientContext* context);
  void CancelAll();
  bool cancelled() const;

 private:
  mutable std::mutex mutex_;
  std::set<grpc::ClientContext*> active_;
  bool cancelled_ = false;
};

class GraspClient {
 public:
  GraspClient(std::shared_ptr<grpc::Channel> channel, CallOptions call);

  grpc::Status ListPlugins(v1::ListPluginsResponse* response) const;
  grpc::Status UploadObject(const v1::UploadObjectRequest& request,
                            v1::UploadObjectResponse* response) const;
  grpc::Status PlanGrasps(const v1::PlanGraspsRequest& request,
                          v1::PlanGraspsResponse* response) const;
  grpc::Status GetHandKinematics(const v1::GetHandKinematicsRequest& request,
                                 v1::GetHandKinematicsResponse* response) const;

  // Calls `on_event` for each event in order; if it returns false the call is cancelled (the
  // returned status is then CANCELLED). `peer` receives the server's address as gRPC saw it.
  using EventHandler = std::function<bool(const v1::EvaluateGraspsEvent&)>;
  grpc::Status EvaluateGrasps(const v1::EvaluateGraspsRequest& request,
                              const EventHandler& on_event, CallCanceller* canceller = nullptr,
                              std::string* peer = nullptr) const;

  const std::shared_ptr<grpc::Channel>& channel() const { return channel_; }
  const CallOptions& call_options() const { return call_; }

 private:
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::GraspService::Stub> stub_;
  CallOptions call_;
};

}  // namespace graspd::client
