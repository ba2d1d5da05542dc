#include "client/campaign_runner.h"

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "client/exit_codes.h"
#include "client/proto_json.h"
#include "server/common/strings.h"

namespace graspd::client {
namespace {

using nlohmann::json;

bool IsRetryable(grpc::StatusCode code) {
  return code == grpc::StatusCode::UNAVAILABLE || code == grpc::StatusCode::RESOURCE_EXHAUSTED;
}

std::string OutcomeName(v1::Outcome outcome) {
  std::string name = v1::Outcome_Name(outcome);
  constexpr std::string_view kPrefix = "OUTCOME_";
  if (name.rfind(kPrefix, 0) == 0) name = name.substr(kPrefix.size());
  return name.empty() ? std::string("UNKNOWN") : name;
}

// One call's result: complete only with a `done` event whose count matches the outcomes.
struct Attempt {
  grpc::Status status;
  ItemResult result;
};

Attempt CallOnce(const CampaignPlan& plan, const WorkItem& item, const GraspClient& client,
                 CallCanceller* canceller) {
  Attempt attempt;
  const bool with_trajectory = plan.spec->trajectory_rate_hz > 0.0;
  bool done = false;
  std::string protocol_error;
  std::set<std::pair<std::string, int>> seen;
  v1::EvaluateGraspsRequest request = BuildRequest(plan, item);
  auto on_event = [&](const v1::EvaluateGraspsEvent& event) {
    switch (event.event_case()) {
      case v1::EvaluateGraspsEvent::kPlan:
        if (event.plan().candidates_size() == 0 && !event.plan().reason_if_empty().empty()) {
          attempt.result.plan_note = event.plan().reason_if_empty();
        }
        break;
      case v1::EvaluateGraspsEvent::kOutcome: {
        ResultRow row = MakeResultRow(plan, item, event.outcome(), with_trajectory);
        if (!seen.emplace(row.style, row.candidate_index).second) {
          protocol_error =
              Cat("the server sent candidate ", row.style, " #", row.candidate_index, " twice");
          return false;
        }
        if (IsSuccessfulGrasp(row)) ++attempt.result.held;
        attempt.result.rows.push_back(std::move(row));
        break;
      }
      case v1::EvaluateGraspsEvent::kDone:
        done = true;
        attempt.result.candidates = event.done().candidates();
        attempt.result.wall_s = event.done().wall_s();
        break;
      default:
        break;  // progress, and events a newer server may add
    }
    return true;
  };
  attempt.status = client.EvaluateGrasps(request, on_event, canceller, &attempt.result.endpoint);
  if (!protocol_error.empty()) {
    attempt.status = grpc::Status(grpc::StatusCode::INTERNAL, protocol_error);
  } else if (attempt.status.ok() && !done) {
    attempt.status =
        grpc::Status(grpc::StatusCode::INTERNAL, "the stream ended without a done event");
  } else if (attempt.status.ok() &&
             attempt.result.candidates != static_cast<int>(attempt.result.rows.size())) {
    attempt.status =
        grpc::Status(grpc::StatusCode::INTERNAL, Cat("done reports ", attempt.result.candidates,
                                                     " candidates but the stream carried ",
                                                     attempt.result.rows.size(), " outcomes"));
  }
  return attempt;
}

}  // namespace

ResultRow MakeResultRow(const CampaignPlan& plan, const WorkItem& item,
                        const v1::CandidateOutcome& outcome, bool with_trajectory) {
  const v1::GraspCandidate& candidate = outcome.candidate();
  const v1::TrialResult& trial = outcome.trial();
  ResultRow row;
  row.item_key = item.key;
  row.object = plan.ObjectName(item);
  // The entry's label, not the candidate's plugin: two entries of one plugin with different
  // options must stay apart in summaries and exports (the plugin is in candidate_json).
  row.style = plan.StyleName(item);
  row.candidate_index = candidate.index();
  row.friction = item.friction;
  row.pose_id = plan.poses[item.pose_index].id;
  row.outcome = OutcomeName(trial.outcome());
  row.reason = trial.reason();
  row.score = candidate.score();
  row.reachable = candidate.reachable();
  json& metrics = row.metrics;
  metrics["score"] = candidate.score();
  metrics["reach_miss_m"] = candidate.reach_miss_m();
  metrics["slip_distance_m"] = trial.slip_distance_m();
  metrics["slip_rotation_rad"] = trial.slip_rotation_rad();
  metrics["time_to_stable_s"] = trial.time_to_stable_s();
  metrics["peak_penetration_m"] = trial.peak_penetration_m();
  metrics["simulated_s"] = trial.simulated_s();
  metrics["wall_s"] = trial.wall_s();
  metrics["contacts_at_close"] = trial.contacts_at_close_size();
  // Trial metrics are measured on the real contacts; the plan's are the style's predictions.
  for (const v1::Metric& metric : trial.metrics())
    metrics[metric.name()] = metric.value();
  for (const v1::Metric& metric : candidate.metrics()) {
    metrics["plan." + metric.name()] = metric.value();
  }
  row.candidate_json = ProtoToJsonText(candidate);
  if (with_trajectory &&
      (trial.trajectory().samples_size() > 0 || trial.trajectory().events_size() > 0)) {
    // The real contacts at the end of closing travel with the trajectory, so the viewer can
    // draw them beside the planned ones.
    nlohmann::json trajectory = ProtoToJson(trial.trajectory());
    for (const v1::Contact& contact : trial.contacts_at_close())
      trajectory["contacts_at_close"].push_back(ProtoToJson(contact));
    row.trajectory_json = trajectory.dump();
  }
  return row;
}

RunStats RunWorkItems(const CampaignPlan& plan, const std::vector<const WorkItem*>& items,
                      const GraspClient& client, ResultStore& store, const RunnerOptions& options,
                      ProgressSink& progress, const std::atomic<bool>& stop) {
  RunStats stats;
  stats.items = static_cast<int>(items.size());
  CallCanceller canceller;
  std::mutex mutex;  // guards stats, progress, first_error, finished_workers
  std::condition_variable changed;
  std::exception_ptr first_error;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stopping{false};
  int finished_workers = 0;

  auto sleep_unless_stopped = [&](double seconds) {
    auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!stopping && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  };

  auto run_item = [&](const WorkItem& item, std::mt19937_64& jitter) {
    for (int attempt_number = 1;; ++attempt_number) {
      Attempt attempt = CallOnce(plan, item, client, &canceller);
      if (attempt.status.ok()) {
        attempt.result.attempts = attempt_number;
        store.RecordDone(item.key, attempt.result);
        std::lock_guard lock(mutex);
        ++stats.done;
        stats.candidates += attempt.result.candidates;
        stats.held += attempt.result.held;
        progress.OnItemDone(item, attempt.result);
        return;
      }
      if (stopping) return;  // most likely cancelled by the stop: leave it pending
      const std::string error = FormatStatus(attempt.status);
      if (IsRetryable(attempt.status.error_code()) && attempt_number < options.max_attempts) {
        double delay = options.backoff_initial_s;
        for (int i = 1; i < attempt_number && delay < options.backoff_max_s; ++i)
          delay *= 2.0;
        delay = std::min(delay, options.backoff_max_s);
        // Jitter in [0.5, 1.5) x: workers that failed together do not retry together.
        delay *= 0.5 + std::uniform_real_distribution<double>(0.0, 1.0)(jitter);
        {
          std::lock_guard lock(mutex);
          ++stats.retries;
          progress.OnRetry(item, attempt_number, error, delay);
        }
        sleep_unless_stopped(delay);
        if (stopping) return;
        continue;
      }
      store.RecordFailure(item.key, attempt_number, error);
      std::lock_guard lock(mutex);
      ++stats.failed;
      stats.failures.push_back({item.key, plan.ObjectName(item), plan.StyleName(item), error});
      progress.OnItemFailed(item, error);
      return;
    }
  };

  auto worker = [&](int worker_index) {
    std::mt19937_64 jitter(0x6772617370ULL + static_cast<uint64_t>(worker_index));
    try {
      while (!stopping) {
        std::size_t index = next.fetch_add(1);
        if (index >= items.size()) break;
        run_item(*items[index], jitter);
      }
    } catch (...) {
      std::lock_guard lock(mutex);
      if (!first_error) first_error = std::current_exception();
      stopping = true;
    }
    std::lock_guard lock(mutex);
    ++finished_workers;
    changed.notify_all();
  };

  const int jobs = std::max(1, std::min<int>(options.jobs, std::max<int>(1, stats.items)));
  std::vector<std::thread> threads;
  for (int i = 0; i < jobs; ++i)
    threads.emplace_back(worker, i);
  {
    std::unique_lock lock(mutex);
    while (finished_workers < jobs) {
      changed.wait_for(lock, std::chrono::milliseconds(100));
      if ((stop || first_error) && !canceller.cancelled()) {
        stats.interrupted = stop.load();
        stopping = true;
        canceller.CancelAll();
      }
      progress.OnTick();
    }
  }
  for (std::thread& thread : threads)
    thread.join();
  if (first_error) std::rethrow_exception(first_error);
  return stats;
}

}  // namespace graspd::client
