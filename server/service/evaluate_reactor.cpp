// graspd/server/service/evaluate_reactor.cpp
#include "server/service/evaluate_reactor.h"

#include "server/common/strings.h"

namespace graspd::service {

bool EvaluateStream::Push(v1::EvaluateGraspsEvent event) {
  std::unique_lock lock(mutex_);
  if (OverLocked()) return false;
  const std::size_t bytes = event.ByteSizeLong();
  queue_.push_back({std::move(event), bytes});
  queued_bytes_ += bytes;
  reactor_->PumpLocked();
  return WaitForRoomLocked(lock);
}

bool EvaluateStream::FullLocked() const {
  return queued_bytes_ > limits_.max_queued_bytes || queue_.size() > limits_.max_queued_events;
}

bool EvaluateStream::WaitForRoomLocked(std::unique_lock<std::mutex>& lock) {
  while (!OverLocked() && FullLocked()) {
    // Each completed write wakes this; a client that completes none for max_stall is given up
    // on, so that it cannot hold a worker (and the queue's memory) for ever.
    if (room_.wait_for(lock, limits_.max_stall) == std::cv_status::timeout && !OverLocked() &&
        FullLocked()) {
      closed_ = true;
      status_ = grpc::Status(
          grpc::StatusCode::RESOURCE_EXHAUSTED,
          Cat("the client read no event for ", limits_.max_stall.count() / 1000.0, " s while ",
              queued_bytes_, " bytes in ", queue_.size(), " events waited; evaluation stopped"));
      cancelled_ = true;
      DropQueueLocked();
      return false;
    }
  }
  return !OverLocked();
}

void EvaluateStream::DropQueueLocked() {
  queue_.clear();
  queued_bytes_ = 0;
  room_.notify_all();
}

void EvaluateStream::Close(grpc::Status status) {
  std::lock_guard lock(mutex_);
  if (closed_) return;
  closed_ = true;
  status_ = std::move(status);
  if (reactor_ != nullptr) reactor_->PumpLocked();
}

std::size_t EvaluateStream::queued_events() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

std::size_t EvaluateStream::queued_bytes() const {
  std::lock_guard lock(mutex_);
  return queued_bytes_;
}

EvaluateReactor::EvaluateReactor(std::shared_ptr<EvaluateStream> stream)
    : stream_(std::move(stream)) {
  std::lock_guard lock(stream_->mutex_);
  stream_->reactor_ = this;
}

void EvaluateReactor::PumpLocked() {
  if (finished_ || stream_->writing_) return;
  if (!stream_->queue_.empty()) {
    in_flight_ = std::move(stream_->queue_.front().event);
    stream_->queued_bytes_ -= stream_->queue_.front().bytes;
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
  stream_->room_.notify_all();
  if (!ok) {
    // The client is gone: stop the job, drop what is queued, end the call.
    stream_->cancelled_ = true;
    stream_->DropQueueLocked();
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
  stream_->DropQueueLocked();
  if (!finished_ && !stream_->writing_) {
    finished_ = true;
    Finish(grpc::Status(grpc::StatusCode::CANCELLED, "cancelled"));
  }
}

void EvaluateReactor::OnDone() {
  {
    std::lock_guard lock(stream_->mutex_);
    stream_->reactor_ = nullptr;
    stream_->room_.notify_all();
  }
  delete this;
}

}  // namespace graspd::service
