// graspd/server/service/servo_service.cpp: the Servo stream's reactor.
#include "server/service/servo_service.h"

#include <atomic>
#include <functional>
#include <memory>

#include "server/common/strings.h"
#include "server/service/logging.h"
#include "server/service/servo_stream.h"
#include "server/service/status_conversion.h"

namespace graspd::service {
namespace {

class ServoReactor final : public grpc::ServerBidiReactor<v1::ServoRequest, v1::ServoResponse> {
 public:
  ServoReactor(grpc::CallbackServerContext* context, ServoContext servo_context, WorkerPool& pool,
               grpc::Status auth)
      : context_(context), servo_context_(std::move(servo_context)), pool_(pool) {
    if (!auth.ok()) {
      Finish(auth);
      return;
    }
    StartRead(&request_);
  }

  void OnReadDone(bool ok) override {
    if (!ok) {
      // The client half-closed (or the call is gone): the end, if a setup was made.
      if (cancelled_ || context_->IsCancelled()) return Finish(Cancelled());
      if (!set_up_) {
        return Finish(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                                   "the stream closed before a setup was sent"));
      }
      return Submit([this] {
        response_.Clear();
        *response_.mutable_end() = stream_->End();
        ending_ = true;
        StartWrite(&response_);
      });
    }
    if (!set_up_) {
      if (!request_.has_setup()) {
        return Finish(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                                   "the first message of a Servo stream must be a setup"));
      }
      if (absl::Status s = ServoStream::CheckSetup(request_.setup(), servo_context_); !s.ok()) {
        return Finish(ToGrpc(s));
      }
      return Submit([this] {
        stream_ = std::make_shared<ServoStream>();
        absl::Status s = stream_->Setup(request_.setup(), servo_context_, &cancelled_);
        if (!s.ok()) return Finish(ToGrpc(s));
        set_up_ = true;
        StartRead(&request_);
      });
    }
    if (request_.has_setup()) {
      return Finish(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                                 "a Servo stream takes one setup, first; this is a second one"));
    }
    Submit([this] {
      response_.Clear();
      *response_.mutable_frame() = stream_->Frame(request_.frame());
      StartWrite(&response_);
    });
  }

  void OnWriteDone(bool ok) override {
    if (!ok) return Finish(grpc::Status(grpc::StatusCode::CANCELLED, "the client stopped reading"));
    if (ending_) return Finish(grpc::Status::OK);
    StartRead(&request_);
  }

  void OnCancel() override { cancelled_ = true; }
  void OnDone() override { delete this; }

 private:
  static grpc::Status Cancelled() { return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled"); }

  // Runs `work` on the pool; it must end by starting a read or write or finishing the call.
  void Submit(std::function<void()> work) {
    const bool queued = pool_.TrySubmit([this, work = std::move(work)] {
      if (cancelled_ || context_->IsCancelled()) return Finish(Cancelled());
      try {
        work();
      } catch (const std::exception& e) {
        Log(LogLevel::kError, "servo job threw", {{"what", std::string(e.what())}});
        Finish(grpc::Status(grpc::StatusCode::INTERNAL, Cat("internal error: ", e.what())));
      } catch (...) {
        Finish(grpc::Status(grpc::StatusCode::INTERNAL, "internal error"));
      }
    });
    if (!queued) {
      Finish(grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                          Cat("the work queue is full (", pool_.queue_capacity(),
                              " waiting); retry later or on another server")));
    }
  }

  grpc::CallbackServerContext* context_;
  ServoContext servo_context_;
  WorkerPool& pool_;
  v1::ServoRequest request_;
  v1::ServoResponse response_;
  std::shared_ptr<ServoStream> stream_;
  std::atomic<bool> cancelled_{false};
  bool set_up_ = false;
  bool ending_ = false;
};

}  // namespace

ServoServiceImpl::ServoServiceImpl(const ServerConfig& config,
                                   const plugin::PluginRegistry& registry, const HandModels& hands,
                                   ObjectStore& objects, WorkerPool& pool)
    : config_(config),
      registry_(registry),
      hands_(hands),
      objects_(objects),
      pool_(pool),
      token_check_(config.auth_token) {}

grpc::ServerBidiReactor<v1::ServoRequest, v1::ServoResponse>* ServoServiceImpl::Servo(
    grpc::CallbackServerContext* context) {
  ObjectLimits limits;
  limits.max_mesh_bytes = std::min<std::int64_t>(config_.max_message_bytes, 64ll << 20);
  limits.max_mesh_triangles = config_.max_mesh_triangles;
  return new ServoReactor(context, ServoContext{registry_, hands_, objects_, limits}, pool_,
                          token_check_.Check(*context));
}

}  // namespace graspd::service
