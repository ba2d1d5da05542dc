// Benchmarks of the stereo pose estimator (server/vision). Each "X" is timed beside
// "X:baseline" in the same run, so scripts/bench_table.py reports machine-independent ratios:
//   vision/track_disk, vision/track_cylinder, vision/track_mustard
//                    one stereo frame (640 x 480 BGR, 1 grey level of noise) tracked from the
//                    previous frame's pose (about 5 mm and 1.5 degrees away): ROI segmentation,
//                    contours, edge search and the Ceres fits, both cameras
//     :baseline      Segment() of the two full images: one pass over every pixel, the cost a
//                    whole-image method (thresholds, a distance transform) starts from
//   vision/track_mustard_exact_contours   the bottle tracked with the exact contour in every
//                    iteration (contour_view_directions = 0) instead of the stored views
//   vision/coarse_start_cylinder   one frame with no prior (the coarse start)
//     :baseline      the same baseline
// Frames are rendered once before timing; each iteration takes the next of 16. One core.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "server/vision/pose_estimator.h"
#include "server/vision/segmentation.h"
#include "server/vision/synthetic_renderer.h"
#include "tests/vision/synthetic_sequence.h"

namespace graspd::vision {
namespace {

namespace ts = test_scenes;
constexpr int kFrames = 16;

struct Sequence {
  std::vector<StereoFrame> frames;
  std::vector<Eigen::Isometry3d> truth;
  std::shared_ptr<const geometry::ObjectModel> model;
  std::unique_ptr<StereoPoseEstimator> estimator;
};

Sequence MakeSequence(const std::shared_ptr<const geometry::ObjectModel>& model) {
  const StereoCalibration rig = ts::TestRig();
  const SyntheticStereoRenderer renderer(rig, {.supersampling = 4, .noise_stddev = 1.0});
  Sequence s;
  s.model = model;
  s.truth = ts::PoseSequence(kFrames, 7);
  for (int k = 0; k < kFrames; ++k) {
    const StereoImages images = renderer.Render({model, s.truth[static_cast<std::size_t>(k)], {}},
                                                static_cast<std::uint64_t>(k));
    StereoFrame frame;
    frame.left = images.left;
    frame.right = images.right;
    s.frames.push_back(std::move(frame));
  }
  s.estimator = *StereoPoseEstimator::Create(rig, model);
  return s;
}

const Sequence& DiskSequence() {
  static const Sequence s = MakeSequence(ts::Disk());
  return s;
}
const Sequence& CylinderSequence() {
  static const Sequence s = MakeSequence(ts::Cylinder());
  return s;
}
const Sequence& MustardSequence() {
  static const Sequence s = MakeSequence(ts::MustardBottle());
  return s;
}

void Track(benchmark::State& state, const Sequence& s,
           const StereoPoseEstimator* estimator = nullptr) {
  if (estimator == nullptr) estimator = s.estimator.get();
  std::size_t k = 1;
  int failed = 0;
  for (auto _ : state) {
    // The prior is the previous frame's truth: what the last estimate is when tracking works.
    const PoseEstimate estimate = estimator->Estimate(s.frames[k], s.truth[k - 1]);
    failed += !estimate.ok();
    benchmark::DoNotOptimize(estimate);
    k = k + 1 < s.frames.size() ? k + 1 : 1;
  }
  state.counters["failed"] = failed;
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void SegmentBoth(benchmark::State& state, const Sequence& s) {
  std::size_t k = 0;
  const SegmentationOptions options;
  for (auto _ : state) {
    auto left = Segment(s.frames[k].left, options);
    auto right = Segment(s.frames[k].right, options);
    benchmark::DoNotOptimize(left);
    benchmark::DoNotOptimize(right);
    k = (k + 1) % s.frames.size();
  }
}

void TrackDisk(benchmark::State& state) {
  Track(state, DiskSequence());
}
void TrackCylinder(benchmark::State& state) {
  Track(state, CylinderSequence());
}
void TrackMustard(benchmark::State& state) {
  Track(state, MustardSequence());
}
void TrackMustardExactContours(benchmark::State& state) {
  const Sequence& s = MustardSequence();
  static const std::unique_ptr<StereoPoseEstimator> exact = [&] {
    PoseEstimatorOptions options;
    options.contour_view_directions = 0;
    return *StereoPoseEstimator::Create(ts::TestRig(), s.model, options);
  }();
  Track(state, s, exact.get());
}
void SegmentBaseline(benchmark::State& state) {
  SegmentBoth(state, CylinderSequence());
}

void CoarseStartCylinder(benchmark::State& state) {
  const Sequence& s = CylinderSequence();
  std::size_t k = 0;
  for (auto _ : state) {
    const PoseEstimate estimate = s.estimator->Estimate(s.frames[k]);
    benchmark::DoNotOptimize(estimate);
    k = (k + 1) % s.frames.size();
  }
}

BENCHMARK(TrackDisk)->Name("vision/track_disk")->Unit(benchmark::kMillisecond);
BENCHMARK(SegmentBaseline)->Name("vision/track_disk:baseline")->Unit(benchmark::kMillisecond);
BENCHMARK(TrackCylinder)->Name("vision/track_cylinder")->Unit(benchmark::kMillisecond);
BENCHMARK(SegmentBaseline)->Name("vision/track_cylinder:baseline")->Unit(benchmark::kMillisecond);
BENCHMARK(TrackMustard)->Name("vision/track_mustard")->Unit(benchmark::kMillisecond);
BENCHMARK(SegmentBaseline)->Name("vision/track_mustard:baseline")->Unit(benchmark::kMillisecond);
BENCHMARK(TrackMustardExactContours)
    ->Name("vision/track_mustard_exact_contours")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(SegmentBaseline)
    ->Name("vision/track_mustard_exact_contours:baseline")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(CoarseStartCylinder)->Name("vision/coarse_start_cylinder")->Unit(benchmark::kMillisecond);
BENCHMARK(SegmentBaseline)
    ->Name("vision/coarse_start_cylinder:baseline")
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace graspd::vision

BENCHMARK_MAIN();
