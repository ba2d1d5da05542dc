// graspd/server/service/evaluate_reactor.h: the server-streaming call of EvaluateGrasps.
//
// The job (on the worker pool) pushes events; the reactor writes them one at a time in order
// (gRPC allows one write in flight) and finishes the call when the job is done and every event
// is written. State shared with the job lives in a shared_ptr, so a job that outlives the call
// (client gone, deadline) writes into nothing and never touches a deleted reactor.
//
// Back-pressure: the queue of events not yet written is bounded (EvaluateStreamLimits). A job
// that finds it over the bound waits in Push until a write completes, so a client that reads
// slowly slows the job down instead of growing the server's memory; one that reads nothing for
// max_stall ends the call RESOURCE_EXHAUSTED (the job stops, the queue is dropped).
#pragma once

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>

#include "graspd/v1/grasp_service.pb.h"

namespace graspd::service {

struct EvaluateStreamLimits {
  // The queue may exceed these by one event (an event is never split or refused for its size:
  // the message limit bounds it).
  std::size_t max_queued_bytes = std::size_t{16} << 20;
  std::size_t max_queued_events = 256;
  std::chrono::milliseconds max_stall = std::chrono::seconds(120);
};

class EvaluateStream {
 public:
  explicit EvaluateStream(EvaluateStreamLimits limits = {}) : limits_(limits) {}

  // Queues an event and, while the queue is over its bound, waits for the client to read.
  // False once the call is over (the job should stop).
  bool Push(v1::EvaluateGraspsEvent event);
  // The job is done: the call ends with `status` after the queued events.
  void Close(grpc::Status status);
  bool cancelled() const { return cancelled_.load(); }
  const std::atomic<bool>* cancelled_flag() const { return &cancelled_; }
  // Events queued and not yet handed to gRPC, and their serialised size.
  std::size_t queued_events() const;
  std::size_t queued_bytes() const;

 private:
  friend class EvaluateReactor;
  struct Queued {
    v1::EvaluateGraspsEvent event;
    std::size_t bytes = 0;
  };
  bool OverLocked() const { return reactor_ == nullptr || closed_ || cancelled_; }
  bool FullLocked() const;
  // Waits while the queue is full; false when the call ended or the client stalled.
  bool WaitForRoomLocked(std::unique_lock<std::mutex>& lock);
  void DropQueueLocked();

  const EvaluateStreamLimits limits_;
  mutable std::mutex mutex_;
  std::condition_variable room_;              // a write completed or the call ended
  class EvaluateReactor* reactor_ = nullptr;  // null once the call is over
  std::deque<Queued> queue_;
  std::size_t queued_bytes_ = 0;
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
