// graspd/server/service/metrics_registry.cpp
#include "server/service/metrics_registry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "server/common/strings.h"
#include "server/service/metrics_text.h"

namespace graspd::service {

void Counter::Increment(double by) {
  if (!(by >= 0.0)) throw std::invalid_argument(Cat("Counter::Increment: by = ", by, " < 0"));
  value_.fetch_add(by, std::memory_order_relaxed);
}

Histogram::Histogram(std::vector<double> upper_bounds) : upper_bounds_(std::move(upper_bounds)) {
  if (upper_bounds_.empty()) throw std::invalid_argument("Histogram: no bucket bounds");
  for (std::size_t i = 0; i < upper_bounds_.size(); ++i) {
    if (!std::isfinite(upper_bounds_[i]) || (i > 0 && !(upper_bounds_[i] > upper_bounds_[i - 1]))) {
      throw std::invalid_argument(
          "Histogram: bucket bounds must be finite and strictly increasing (+Inf is implied)");
    }
  }
  buckets_ = std::make_unique<std::atomic<std::uint64_t>[]>(upper_bounds_.size() + 1);
}

void Histogram::Observe(double value) {
  // The first bound >= value; NaN lands in +Inf only (it compares false with every bound).
  const auto bucket = static_cast<std::size_t>(
      std::lower_bound(upper_bounds_.begin(), upper_bounds_.end(), value) - upper_bounds_.begin());
  buckets_[std::isnan(value) ? upper_bounds_.size() : bucket].fetch_add(1,
                                                                        std::memory_order_relaxed);
  sum_.fetch_add(value, std::memory_order_relaxed);
}

Histogram::Snapshot Histogram::snapshot() const {
  Snapshot s;
  s.cumulative.reserve(upper_bounds_.size() + 1);
  std::uint64_t running = 0;
  for (std::size_t i = 0; i <= upper_bounds_.size(); ++i) {
    running += buckets_[i].load(std::memory_order_relaxed);
    s.cumulative.push_back(running);
  }
  s.count = running;
  s.sum = sum_.load(std::memory_order_relaxed);
  return s;
}

MetricFamilyBase::MetricFamilyBase(std::string name, std::string help, std::string type,
                                   std::vector<std::string> label_names)
    : name_(std::move(name)),
      help_(std::move(help)),
      type_(std::move(type)),
      label_names_(std::move(label_names)) {
  if (!IsValidMetricName(name_)) {
    throw std::invalid_argument(Cat("metric name '", name_, "' is not [a-zA-Z_:][a-zA-Z0-9_:]*"));
  }
  for (std::size_t i = 0; i < label_names_.size(); ++i) {
    const std::string& label = label_names_[i];
    if (!IsValidLabelName(label) || (type_ == "histogram" && label == "le")) {
      throw std::invalid_argument(Cat("metric ", name_, ": label name '", label,
                                      "' is not [a-zA-Z_][a-zA-Z0-9_]* or is reserved"));
    }
    if (std::find(label_names_.begin(), label_names_.begin() + static_cast<std::ptrdiff_t>(i),
                  label) != label_names_.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw std::invalid_argument(Cat("metric ", name_, ": label '", label, "' given twice"));
    }
  }
}

void MetricFamilyBase::CheckArity(const std::vector<std::string>& values) const {
  if (values.size() != label_names_.size()) {
    throw std::invalid_argument(Cat("metric ", name_, ": ", values.size(), " label values for ",
                                    label_names_.size(), " labels"));
  }
}

void MetricFamilyBase::RenderHeader(std::string& out) const {
  out += Cat("# HELP ", name_, " ", EscapeHelp(help_), "\n# TYPE ", name_, " ", type_, "\n");
}

std::string MetricFamilyBase::LabelText(const std::vector<std::string>& values,
                                        const std::string& extra_name,
                                        const std::string& extra_value) const {
  if (values.empty() && extra_name.empty()) return "";
  std::string text = "{";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) text += ",";
    text += Cat(label_names_[i], "=\"", EscapeLabelValue(values[i]), "\"");
  }
  if (!extra_name.empty()) {
    if (!values.empty()) text += ",";
    text += Cat(extra_name, "=\"", EscapeLabelValue(extra_value), "\"");
  }
  return text + "}";
}

template <>
void MetricFamily<Counter>::Render(std::string& out) const {
  RenderHeader(out);
  std::lock_guard lock(mutex_);
  for (const auto& [labels, counter] : children_) {
    out += Cat(name_, LabelText(labels), " ", FormatMetricValue(counter->value()), "\n");
  }
}

template <>
void MetricFamily<Gauge>::Render(std::string& out) const {
  RenderHeader(out);
  std::lock_guard lock(mutex_);
  for (const auto& [labels, gauge] : children_) {
    out += Cat(name_, LabelText(labels), " ", FormatMetricValue(gauge->value()), "\n");
  }
}

template <>
void MetricFamily<Histogram>::Render(std::string& out) const {
  RenderHeader(out);
  std::lock_guard lock(mutex_);
  for (const auto& [labels, histogram] : children_) {
    const Histogram::Snapshot s = histogram->snapshot();
    const std::vector<double>& bounds = histogram->upper_bounds();
    for (std::size_t i = 0; i <= bounds.size(); ++i) {
      const std::string le = i < bounds.size() ? FormatMetricValue(bounds[i]) : "+Inf";
      out += Cat(name_, "_bucket", LabelText(labels, "le", le), " ", s.cumulative[i], "\n");
    }
    out += Cat(name_, "_sum", LabelText(labels), " ", FormatMetricValue(s.sum), "\n");
    out += Cat(name_, "_count", LabelText(labels), " ", s.count, "\n");
  }
}

namespace {

// A gauge whose value is read at each scrape.
class GaugeFunctionFamily final : public MetricFamilyBase {
 public:
  GaugeFunctionFamily(std::string name, std::string help, std::function<double()> read)
      : MetricFamilyBase(std::move(name), std::move(help), "gauge", {}), read_(std::move(read)) {}
  void Render(std::string& out) const override {
    RenderHeader(out);
    out += Cat(name_, " ", FormatMetricValue(read_()), "\n");
  }

 private:
  std::function<double()> read_;
};

}  // namespace

template <typename Family>
Family& MetricsRegistry::Add(std::unique_ptr<Family> family) {
  std::lock_guard lock(mutex_);
  for (const auto& existing : families_) {
    if (existing->name() == family->name()) {
      throw std::invalid_argument(Cat("metric ", family->name(), " registered twice"));
    }
  }
  Family& added = *family;
  families_.push_back(std::move(family));
  return added;
}

MetricFamily<Counter>& MetricsRegistry::AddCounter(const std::string& name, const std::string& help,
                                                   std::vector<std::string> label_names) {
  return Add(std::make_unique<MetricFamily<Counter>>(name, help, "counter", std::move(label_names),
                                                     [] { return std::make_unique<Counter>(); }));
}

MetricFamily<Gauge>& MetricsRegistry::AddGauge(const std::string& name, const std::string& help,
                                               std::vector<std::string> label_names) {
  return Add(std::make_unique<MetricFamily<Gauge>>(name, help, "gauge", std::move(label_names),
                                                   [] { return std::make_unique<Gauge>(); }));
}

MetricFamily<Histogram>& MetricsRegistry::AddHistogram(const std::string& name,
                                                       const std::string& help,
                                                       std::vector<std::string> label_names,
                                                       std::vector<double> upper_bounds) {
  Histogram check(upper_bounds);  // refuse bad bounds now, not at the first observation
  return Add(std::make_unique<MetricFamily<Histogram>>(
      name, help, "histogram", std::move(label_names),
      [bounds = std::move(upper_bounds)] { return std::make_unique<Histogram>(bounds); }));
}

void MetricsRegistry::AddGaugeFunction(const std::string& name, const std::string& help,
                                       std::function<double()> read) {
  Add(std::make_unique<GaugeFunctionFamily>(name, help, std::move(read)));
}

std::string MetricsRegistry::Render() const {
  std::string out;
  std::lock_guard lock(mutex_);
  for (const auto& family : families_)
    family->Render(out);
  return out;
}

}  // namespace graspd::service
