// graspd/client/campaign_runner.h: runs work items concurrently and records each result.
//
// `jobs` worker threads each take the next item, make its EvaluateGrasps call and read the
// stream (progress, plan, one outcome per candidate, done). A finished item is written to the
// ResultStore in one transaction; partial streams are never written. UNAVAILABLE (a server
// down or shutting down) and RESOURCE_EXHAUSTED (its queue full) are retried with jittered
// exponential backoff, at most max_attempts calls per item; the channel's round_robin sends
// each retry to the next server. Any other error fails the item (recorded with its status; a
// later run tries it again). A stop request (Ctrl-C) cancels calls in flight and leaves their
// items pending.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "client/campaign_plan.h"
#include "client/grasp_client.h"
#include "client/result_store.h"

namespace graspd::client {

struct RunnerOptions {
  int jobs = 4;
  int max_attempts = 6;
  double backoff_initial_s = 0.2;
  double backoff_max_s = 5.0;
};

struct ItemFailure {
  std::string key;
  std::string object;
  std::string style;
  std::string error;
};

struct RunStats {
  int items = 0;   // given to Run
  int done = 0;    // finished and recorded in this run
  int failed = 0;  // failed in this run
  int retries = 0;
  int64_t candidates = 0;
  int64_t held = 0;
  bool interrupted = false;
  std::vector<ItemFailure> failures;
};

// Told about each item as it ends; calls are serialised (never two at once).
class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  virtual void OnItemDone(const WorkItem& /*item*/, const ItemResult& /*result*/) {}
  virtual void OnItemFailed(const WorkItem& /*item*/, const std::string& /*error*/) {}
  virtual void OnRetry(const WorkItem& /*item*/, int /*attempt*/, const std::string& /*status*/,
                       double /*delay_s*/) {}
  virtual void OnTick() {}  // about ten times a second while items run
};

// The outcome of one call, before it is recorded (exposed for tests).
ResultRow MakeResultRow(const CampaignPlan& plan, const WorkItem& item,
                        const v1::CandidateOutcome& outcome, bool with_trajectory);

// Runs `items` (not yet done) and records them. Returns when all ended or `stop` was set.
// @throws CommandError(kExitDatabase) if recording fails (in-flight calls are cancelled first).
RunStats RunWorkItems(const CampaignPlan& plan, const std::vector<const WorkItem*>& items,
                      const GraspClient& client, ResultStore& store, const RunnerOptions& options,
                      ProgressSink& progress, const std::atomic<bool>& stop);

}  // namespace graspd::client
