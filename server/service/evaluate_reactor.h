// graspd/server/service/evaluate_reactor.h: the server-streaming call of EvaluateGrasps.
//
// The job (on the worker pool) pushes events; the reactor writes them one at a time in order
// (gRPC allows one write in flight) and finishes the call when the job is done and every event
// is written. State shared with the job lives in a shared_ptr, so a job that outlives the call
// (client gone, deadline) writes into nothing and never touches a deleted reactor.
#pragma once

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <deque>
#include <memory>
#include <mutex>

#include "graspd/v1/grasp_service.pb.h"

namespace graspd::service {

class EvaluateStream {
 public:
  // Queues an event; false once the call is over (the job should stop).
  bool Push(v1::EvaluateGraspsEvent event);
  // The job is done: the call ends with `status` after the queued events.
  void Close(grpc::Status status);
  bool cancelled() const { return cancelled_.load(); }
  const std::atomic<bool>* cancelled_flag() const { return &cancelled_; }

 private:
  friend class EvaluateReactor;
  std::mutex mutex_;
  class EvaluateReactor* reactor_ = nullptr;  // null once the call is over
  std::deque<v1::EvaluateGraspsEvent> queue_;
  bool writing_ = false;
  bool closed_ = false;
  grpc::Status status_;
  std::atomic<bool> cancelled_{false};
};

class EvaluateReactor final : public grpc::ServerWriteReactor<v1::EvaluateGraspsEvent> {
 public:
  explicit EvaluateReactor(std::shared_ptr<EvaluateStream> stream);
  std::shared_ptr<EvaluateStream> stream() const { return stream_; }

  void OnWriteDone(bool ok) override;
  void OnCancel() override;
  void OnDone() override;

 private:
  friend class EvaluateStream;
  // Starts the next write or the finish; the stream's mutex is held.
  void PumpLocked();
  std::shared_ptr<EvaluateStream> stream_;
  v1::EvaluateGraspsEvent in_flight_;
  bool finished_ = false;
};

}  // namespace graspd::service
