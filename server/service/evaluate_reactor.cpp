// graspd/server/service/evaluate_reactor.cpp
#include "server/service/evaluate_reactor.h"

namespace graspd::service {

bool EvaluateStream::Push(v1::EvaluateGraspsEvent event) {
  std::lock_guard lock(mutex_);
  if (reactor_ == nullptr || closed_ || cancelled_) return false;
  queue_.push_back(std::move(event));
  reactor_->PumpLocked();
  return true;
}

void EvaluateStream::Close(grpc::Status status) {
  std::lock_guard lock(mutex_);
  if (closed_) return;
  closed_ = true;
  status_ = std::move(status);
  if (reactor_ != nullptr) reactor_->PumpLocked();
}

EvaluateReactor::EvaluateReactor(std::shared_ptr<EvaluateStream> stream)
    : stream_(std::move(stream)) {
  std::lock_guard lock(stream_->mutex_);
  stream_->reactor_ = this;
}

void EvaluateReactor::PumpLocked() {
  if (finished_ || stream_->writing_) return;
  if (!stream_->queue_.empty()) {
    in_flight_ = std::move(stream_->queue_.front());
    stream_->queue_.pop_front();
    stream_->writing_ = true;
    StartWrite(&in_flight_);
    return;
  }
  if (stream_->closed_) {
    finished_ = true;
    Finish(stream_->status_);
  }
}

void EvaluateReactor::OnWriteDone(bool ok) {
  std::lock_guard lock(stream_->mutex_);
  stream_->writing_ = false;
  if (!ok) {
    // The client is gone: stop the job, drop what is queued, end the call.
    stream_->cancelled_ = true;
    stream_->queue_.clear();
    if (!finished_) {
      finished_ = true;
      Finish(grpc::Status(grpc::StatusCode::CANCELLED, "the client stopped reading"));
    }
    return;
  }
  PumpLocked();
}

void EvaluateReactor::OnCancel() {
  std::lock_guard lock(stream_->mutex_);
  stream_->cancelled_ = true;
  stream_->queue_.clear();
  if (!finished_ && !stream_->writing_) {
    finished_ = true;
    Finish(grpc::Status(grpc::StatusCode::CANCELLED, "cancelled"));
  }
}

void EvaluateReactor::OnDone() {
  {
    std::lock_guard lock(stream_->mutex_);
    stream_->reactor_ = nullptr;
  }
  delete this;
}

}  // namespace graspd::service
