// graspd/server/service/metrics_registry.h: a small Prometheus metrics registry: counters,
// gauges and histograms with fixed buckets, grouped in labelled families, rendered in the text
// exposition format 0.0.4 (https://prometheus.io/docs/instrumenting/exposition_formats/).
//
// Debian 12 ships no prometheus-cpp, and graspd needs only this much. Updating a metric is a
// lock-free atomic operation; finding a family's child by label values takes the family's mutex
// (callers on hot paths keep the reference: children live as long as the registry).
//
// Invariants: metric and label names follow Prometheus' rules ([a-zA-Z_:][a-zA-Z0-9_:]* and
// [a-zA-Z_][a-zA-Z0-9_]*, no "__" prefix, "le" reserved for histograms); names are unique in a
// registry; histogram bounds are finite and strictly increasing (+Inf is always added).
// Breaking one is a programming error: registration throws std::invalid_argument.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace graspd::service {

// A value that only goes up (requests, outcomes).
class Counter {
 public:
  // @throws std::invalid_argument if `by` is negative or NaN (counters never go down).
  void Increment(double by = 1.0);
  double value() const { return value_.load(std::memory_order_relaxed); }

 private:
  std::atomic<double> value_{0.0};
};

// A value that goes up and down (queue depth, work in flight).
class Gauge {
 public:
  void Set(double value) { value_.store(value, std::memory_order_relaxed); }
  void Increment(double by = 1.0) { value_.fetch_add(by, std::memory_order_relaxed); }
  void Decrement(double by = 1.0) { value_.fetch_sub(by, std::memory_order_relaxed); }
  double value() const { return value_.load(std::memory_order_relaxed); }

 private:
  std::atomic<double> value_{0.0};
};

// Observations counted into fixed buckets `value <= upper_bound`, plus their sum and count.
class Histogram {
 public:
  // @throws std::invalid_argument unless `upper_bounds` is non-empty, finite and increasing.
  explicit Histogram(std::vector<double> upper_bounds);
  void Observe(double value);

  struct Snapshot {
    std::vector<std::uint64_t> cumulative;  // one per bound, then +Inf (== count)
    double sum = 0.0;
    std::uint64_t count = 0;
  };
  // Read bucket by bucket without a lock: a scrape racing an Observe may see the observation in
  // some buckets only, which Prometheus tolerates (the next scrape is consistent again).
  Snapshot snapshot() const;
  const std::vector<double>& upper_bounds() const { return upper_bounds_; }

 private:
  std::vector<double> upper_bounds_;
  std::unique_ptr<std::atomic<std::uint64_t>[]> buckets_;  // per bound, then the +Inf bucket
  std::atomic<double> sum_{0.0};
};

// One metric name, its help and type, and a child per distinct tuple of label values.
class MetricFamilyBase {
 public:
  virtual ~MetricFamilyBase() = default;
  const std::string& name() const { return name_; }
  // Appends "# HELP", "# TYPE" and one line per sample.
  virtual void Render(std::string& out) const = 0;

 protected:
  MetricFamilyBase(std::string name, std::string help, std::string type,
                   std::vector<std::string> label_names);
  void RenderHeader(std::string& out) const;
  // `{a="x",b="y"}` (with `extra` appended, e.g. le), or "" without labels.
  std::string LabelText(const std::vector<std::string>& values, const std::string& extra_name = "",
                        const std::string& extra_value = "") const;
  void CheckArity(const std::vector<std::string>& values) const;

  const std::string name_;
  const std::string help_;
  const std::string type_;
  const std::vector<std::string> label_names_;
};

template <typename Metric>
class MetricFamily final : public MetricFamilyBase {
 public:
  using Factory = std::function<std::unique_ptr<Metric>()>;
  MetricFamily(std::string name, std::string help, std::string type,
               std::vector<std::string> label_names, Factory make)
      : MetricFamilyBase(std::move(name), std::move(help), std::move(type), std::move(label_names)),
        make_(std::move(make)) {}

  // The child for these label values (created at zero on first use); the reference stays valid
  // as long as the family. @throws std::invalid_argument on the wrong number of values.
  Metric& WithLabels(const std::vector<std::string>& values) {
    CheckArity(values);
    std::lock_guard lock(mutex_);
    std::unique_ptr<Metric>& child = children_[values];
    if (!child) child = make_();
    return *child;
  }

  void Render(std::string& out) const override;

 private:
  Factory make_;
  mutable std::mutex mutex_;
  std::map<std::vector<std::string>, std::unique_ptr<Metric>> children_;
};

// Defined in metrics_registry.cpp for the three metric types.
template <>
void MetricFamily<Counter>::Render(std::string& out) const;
template <>
void MetricFamily<Gauge>::Render(std::string& out) const;
template <>
void MetricFamily<Histogram>::Render(std::string& out) const;

class MetricsRegistry {
 public:
  MetricsRegistry() = default;
  MetricsRegistry(const MetricsRegistry&) = delete;
  MetricsRegistry& operator=(const MetricsRegistry&) = delete;

  // Each @throws std::invalid_argument for a bad or repeated name or bad bounds.
  MetricFamily<Counter>& AddCounter(const std::string& name, const std::string& help,
                                    std::vector<std::string> label_names = {});
  MetricFamily<Gauge>& AddGauge(const std::string& name, const std::string& help,
                                std::vector<std::string> label_names = {});
  MetricFamily<Histogram>& AddHistogram(const std::string& name, const std::string& help,
                                        std::vector<std::string> label_names,
                                        std::vector<double> upper_bounds);
  // A gauge read at each scrape (for values another object already keeps, like a queue's
  // length); `read` must stay callable for the registry's lifetime and be thread-safe.
  void AddGaugeFunction(const std::string& name, const std::string& help,
                        std::function<double()> read);

  // The whole registry in the text exposition format, families in registration order,
  // children in label order.
  std::string Render() const;

 private:
  template <typename Family>
  Family& Add(std::unique_ptr<Family> family);

  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<MetricFamilyBase>> families_;
};

// The content type of Render()'s text.
inline constexpr const char* kMetricsContentType = "text/plain; version=0.0.4; charset=utf-8";

}  // namespace graspd::service
