#include "client/grasp_client.h"

namespace graspd::client {

void CallCanceller::Add(grpc::ClientContext* context) {
  std::lock_guard lock(mutex_);
  active_.insert(context);
  if (cancelled_) context->TryCancel();
}

void CallCanceller::Remove(grpc::ClientContext* context) {
  std::lock_guard lock(mutex_);
  active_.erase(context);
}

void CallCanceller::CancelAll() {
  std::lock_guard lock(mutex_);
  cancelled_ = true;
  for (grpc::ClientContext* context : active_)
    context->TryCancel();
}

bool CallCanceller::cancelled() const {
  std::lock_guard lock(mutex_);
  return cancelled_;
}

GraspClient::GraspClient(std::shared_ptr<grpc::Channel> channel, CallOptions call)
    : channel_(std::move(channel)), stub_(v1::GraspService::NewStub(channel_)), call_(call) {}

grpc::Status GraspClient::ListPlugins(v1::ListPluginsResponse* response) const {
  grpc::ClientContext context;
  call_.Apply(&context);
  return stub_->ListPlugins(&context, v1::ListPluginsRequest(), response);
}

grpc::Status GraspClient::UploadObject(const v1::UploadObjectRequest& request,
                                       v1::UploadObjectResponse* response) const {
  grpc::ClientContext context;
  call_.Apply(&context);
  return stub_->UploadObject(&context, request, response);
}

grpc::Status GraspClient::PlanGrasps(const v1::PlanGraspsRequest& request,
                                     v1::PlanGraspsResponse* response) const {
  grpc::ClientContext context;
  call_.Apply(&context);
  return stub_->PlanGrasps(&context, request, response);
}

grpc::Status GraspClient::GetHandKinematics(const v1::GetHandKinematicsRequest& request,
                                            v1::GetHandKinematicsResponse* response) const {
  grpc::ClientContext context;
  call_.Apply(&context);
  return stub_->GetHandKinematics(&context, request, response);
}

grpc::Status GraspClient::EvaluateGrasps(const v1::EvaluateGraspsRequest& request,
                                         const EventHandler& on_event, CallCanceller* canceller,
                                         std::string* peer) const {
  grpc::ClientContext context;
  call_.Apply(&context);
  if (canceller) canceller->Add(&context);
  std::unique_ptr<grpc::ClientReader<v1::EvaluateGraspsEvent>> reader =
      stub_->EvaluateGrasps(&context, request);
  v1::EvaluateGraspsEvent event;
  while (reader->Read(&event)) {
    if (!on_event(event)) {
      context.TryCancel();
      // Drain so Finish() does not wait on messages still in flight.
      while (reader->Read(&event)) {
      }
      break;
    }
  }
  grpc::Status status = reader->Finish();
  if (peer) *peer = context.peer();
  if (canceller) canceller->Remove(&context);
  return status;
}

}  // namespace graspd::client
