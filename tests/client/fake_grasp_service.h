// graspd/tests/client/fake_grasp_service.h: an in-process GraspService for client tests.
//
// Deterministic answers from the request alone (candidate count, outcomes from the seed), plus
// switchable faults a real server shows under load or shutdown: UNAVAILABLE for the first calls
// of each request, a stream broken after some outcomes, a replica that always refuses, a
// required bearer token, slow candidates. It also counts calls per request seed, which is how
// tests check that every work item was recorded exactly once. grpc.health.v1 is gRPC's default
// health service.
#pragma once

#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server.h>

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include "graspd/v1/grasp_service.grpc.pb.h"

namespace graspd::client::testing {

namespace v1 = ::graspd::v1;

struct FakeBehaviour {
  int default_candidates = 2;  // per style when max_candidates is 0
  int delay_ms_per_candidate = 0;
  int unavailable_first_calls_per_seed = 0;  // UNAVAILABLE before any event
  int break_stream_after_outcomes = -1;      // once per seed: UNAVAILABLE mid-stream
  bool always_unavailable = false;           // a replica that is shutting down
  std::string required_token;                // non-empty: UNAUTHENTICATED without it
  std::set<std::string> invalid_objects;     // object names answered INVALID_ARGUMENT
  std::set<std::string> empty_plan_objects;  // styles find nothing for these
};

// HELD unless (seed + index) % 3 == 0, then SLIPPED: tests recompute it independently.
v1::Outcome FakeOutcome(uint64_t seed, int index);

class FakeGraspService final : public v1::GraspService::Service {
 public:
  explicit FakeGraspService(FakeBehaviour behaviour) : behaviour_(std::move(behaviour)) {}

  grpc::Status ListPlugins(grpc::ServerContext* context, const v1::ListPluginsRequest* request,
                           v1::ListPluginsResponse* response) override;
  grpc::Status UploadObject(grpc::ServerContext* context, const v1::UploadObjectRequest* request,
                            v1::UploadObjectResponse* response) override;
  grpc::Status PlanGrasps(grpc::ServerContext* context, const v1::PlanGraspsRequest* request,
                          v1::PlanGraspsResponse* response) override;
  grpc::Status EvaluateGrasps(grpc::ServerContext* context,
                              const v1::EvaluateGraspsRequest* request,
                              grpc::ServerWriter<v1::EvaluateGraspsEvent>* writer) override;
  grpc::Status GetHandKinematics(grpc::ServerContext* context,
                                 const v1::GetHandKinematicsRequest* request,
                                 v1::GetHandKinematicsResponse* response) override;

  // EvaluateGrasps calls that sent `done`, per request seed.
  std::map<uint64_t, int> completed_by_seed() const;
  int evaluate_calls() const { return evaluate_calls_; }
  // The last EvaluateGrasps request seen (for field checks).
  v1::EvaluateGraspsRequest last_request() const;
  std::string last_authorization() const;

 private:
  grpc::Status CheckToken(grpc::ServerContext* context);
  std::vector<v1::StylePlan> Plan(
      const v1::ObjectSpec& object,
      const google::protobuf::RepeatedPtrField<v1::StyleSelection>& styles) const;

  FakeBehaviour behaviour_;
  mutable std::mutex mutex_;
  std::map<uint64_t, int> calls_by_seed_;
  std::map<uint64_t, int> completed_by_seed_;
  std::set<uint64_t> broken_once_;
  v1::EvaluateGraspsRequest last_request_;
  std::string last_authorization_;
  std::atomic<int> evaluate_calls_{0};
};

// A FakeGraspService on 127.0.0.1 at a free port, with the health service SERVING; plain
// text unless `credentials` are given (TLS tests).
class FakeServer {
 public:
  explicit FakeServer(FakeBehaviour behaviour = {},
                      std::shared_ptr<grpc::ServerCredentials> credentials = nullptr);
  ~FakeServer();
  const std::string& address() const { return address_; }  // "127.0.0.1:PORT"
  int port() const { return port_; }
  FakeGraspService& service() { return service_; }
  void SetServing(bool serving);
  void Shutdown();

 private:
  FakeGraspService service_;
  std::unique_ptr<grpc::Server> server_;
  std::string address_;
  int port_ = 0;
};

}  // namespace graspd::client::testing
