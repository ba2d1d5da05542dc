// Benchmarks of server/kinematic: the whole-hand collision check and the kinematic closure, on
// a primitive cylinder (r 35 mm, exact FCL shape) and on the YCB mustard bottle (65,537
// triangles, ../shared/datasets/ycb). The hand sits where a power grasp puts it (palm 2 mm from
// the object, across its long axis) and, for the collision check, closed onto the object by
// CloseHand: every finger within 0.1 mm of the surface, the hardest case for a tree (it must
// descend to the leaves to tell "apart" from "touching").
//
// The brief's targets: hand-vs-mesh collision <= 50 us; closure <= 2 ms (>= 500 evaluations per
// second per core). Baselines timed in the same run, for ratios that survive a noisy machine:
//   *BaselineFclObbRss                  the same OBBRSS tree through FCL's own traversal (libccd
//                                       MPR per triangle) instead of graspd's SAT fast path
//   *BaselineAabb, *BaselineRss         FCL's traversal over AABB or RSS trees
//   BM_ClosureMustardBaseline*          the closure with those trees
//   Collision/cylinder_tessellated, Closure/cylinder_tessellated: the same cylinder as a
//                                       4k-triangle OBBRSS mesh (what a primitive saves)
// Counters: us (CPU microseconds per call), per_s (calls per second per core), and for the
// closure the FCL queries per closure.
#include <benchmark/benchmark.h>

#include <ctime>
#include <map>

#include "server/geometry/mesh_object.h"
#include "server/geometry/parametric_object.h"
#include "server/geometry/primitive_object.h"
#include "server/kinematic/closure.h"
#include "server/kinematic/detail/fcl_bridge.h"
#include "tests/support/oracle.h"

namespace graspd::kinematic {
namespace {

double CpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

const KinematicHand& Hand() {
  static const auto hand = KinematicHand::Create(hand::BarrettHandModel::Builtin());
  return *hand;
}

struct Scene {
  std::shared_ptr<const CollisionObject> object;
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  KinematicClosure closed;  // CloseHand from the open hand at X_OH
};

// Palm across the object's long axis (x_H along it), facing it along the principal axis of
// largest inertia... z_H = x_H x y_H with y_H the middle axis, moved until its palm is 2 mm from
// the object.
Scene MakeScene(std::shared_ptr<const CollisionObject> object) {
  Scene s;
  s.object = std::move(object);
  const geometry::ObjectModel& model = s.object->object();
  const Eigen::Matrix3d& R = model.principal_axes().R_OP;
  s.X_OH.linear().col(0) = R.col(0);
  s.X_OH.linear().col(1) = R.col(1);
  s.X_OH.linear().col(2) = R.col(0).cross(R.col(1));
  const Eigen::Vector3d z = s.X_OH.linear().col(2);
  s.X_OH.translation() = model.reference_centre() - 0.5 * z;
  ClearanceOptions palm;
  palm.links.fill(false);
  palm.links[0] = true;
  for (int i = 0; i < 20; ++i) {
    const double d = ComputeHandClearance(Hand(), *s.object, {}, s.X_OH, palm).clearance_m;
    if (std::abs(d - 0.002) < 1e-6) break;
    s.X_OH.translation() += (d - 0.002) * z;
  }
  s.closed = CloseHand(Hand(), *s.object, s.X_OH, 0.0);
  return s;
}

std::shared_ptr<const geometry::ObjectModel> CylinderModel() {
  static const auto m = geometry::PrimitiveObject::Create(geometry::Cylinder{0.035, 0.12});
  return m;
}
std::shared_ptr<const geometry::ObjectModel> TessellatedCylinderModel() {
  static const auto m = geometry::ParametricObject::Create(
      geometry::PrimitiveAsParametric(geometry::Cylinder{0.035, 0.12}));
  return m;
}
std::shared_ptr<const geometry::ObjectModel> MustardModel() {
  static const auto m = geometry::LoadMeshObjectFromFile(testing::DatasetsDir() / "ycb" /
                                                         "mustard_bottle" / "nontextured.stl");
  return m;
}

const Scene& Cylinder() {
  static const Scene s = MakeScene(CollisionObject::Create(CylinderModel()));
  return s;
}
const Scene& TessellatedCylinder() {
  static const Scene s = MakeScene(CollisionObject::Create(TessellatedCylinderModel()));
  return s;
}
const Scene& Mustard() {
  static const Scene s = MakeScene(CollisionObject::Create(MustardModel()));
  return s;
}
// The same pose and closed state with another tree (FCL has no mesh distance over AABBs, so the
// placement is the OBBRSS scene's).
const Scene& Mustard(detail::BoundingVolume bv) {
  if (bv == detail::BoundingVolume::kObbRss) return Mustard();
  static std::map<detail::BoundingVolume, Scene> scenes;
  auto it = scenes.find(bv);
  if (it == scenes.end()) {
    Scene s = Mustard();
    s.object = CollisionObject::CreateWithBoundingVolume(MustardModel(), bv);
    it = scenes.emplace(bv, std::move(s)).first;
  }
  return it->second;
}

void Report(benchmark::State& state, double cpu, std::int64_t calls) {
  state.counters["us"] = 1e6 * cpu / static_cast<double>(calls);
  state.counters["per_s"] = static_cast<double>(calls) / cpu;
}

// The whole hand, closed onto the object (every link tested: no early exit on a hit, since
// none overlaps).
void CollisionClosed(benchmark::State& state, const Scene& scene) {
  std::int64_t calls = 0, hits = 0;
  const double start = CpuSeconds();
  for (auto _ : state) {
    const bool hit = HandCollides(Hand(), *scene.object, scene.closed.state, scene.X_OH);
    benchmark::DoNotOptimize(hit);
    hits += hit ? 1 : 0;
    ++calls;
  }
  Report(state, CpuSeconds() - start, calls);
  state.counters["colliding"] = static_cast<double>(hits) / static_cast<double>(calls);
  state.counters["triangles"] = static_cast<double>(scene.object->triangle_count());
}

// The open hand at the grasp pose (palm 2 mm from the object): the approach check the style
// plugins make per candidate.
void CollisionOpen(benchmark::State& state, const Scene& scene) {
  std::int64_t calls = 0;
  const double start = CpuSeconds();
  for (auto _ : state) {
    benchmark::DoNotOptimize(HandCollides(Hand(), *scene.object, {}, scene.X_OH));
    ++calls;
  }
  Report(state, CpuSeconds() - start, calls);
}

void Closure(benchmark::State& state, const Scene& scene) {
  std::int64_t calls = 0, queries = 0;
  const double start = CpuSeconds();
  for (auto _ : state) {
    const KinematicClosure c = CloseHand(Hand(), *scene.object, scene.X_OH, 0.0);
    benchmark::DoNotOptimize(c.state);
    for (const FingerClosure& f : c.fingers)
      queries += f.queries;
    ++calls;
  }
  Report(state, CpuSeconds() - start, calls);
  state.counters["queries"] = static_cast<double>(queries) / static_cast<double>(calls);
  state.counters["fingers_in_contact"] = scene.closed.fingers_in_contact;
}

void BM_CollisionCylinder(benchmark::State& s) {
  CollisionClosed(s, Cylinder());
}
void BM_CollisionCylinderTessellated(benchmark::State& s) {
  CollisionClosed(s, TessellatedCylinder());
}
void BM_CollisionMustard(benchmark::State& s) {
  CollisionClosed(s, Mustard(detail::BoundingVolume::kObbRss));
}
void BM_CollisionMustardBaselineFclObbRss(benchmark::State& s) {
  CollisionClosed(s, Mustard(detail::BoundingVolume::kObbRssFcl));
}
void BM_CollisionMustardBaselineAabb(benchmark::State& s) {
  CollisionClosed(s, Mustard(detail::BoundingVolume::kAabb));
}
void BM_CollisionMustardBaselineRss(benchmark::State& s) {
  CollisionClosed(s, Mustard(detail::BoundingVolume::kRss));
}
void BM_CollisionOpenCylinder(benchmark::State& s) {
  CollisionOpen(s, Cylinder());
}
void BM_CollisionOpenMustard(benchmark::State& s) {
  CollisionOpen(s, Mustard(detail::BoundingVolume::kObbRss));
}
void BM_CollisionOpenMustardBaselineAabb(benchmark::State& s) {
  CollisionOpen(s, Mustard(detail::BoundingVolume::kAabb));
}
void BM_ClosureCylinder(benchmark::State& s) {
  Closure(s, Cylinder());
}
void BM_ClosureCylinderTessellated(benchmark::State& s) {
  Closure(s, TessellatedCylinder());
}
void BM_ClosureMustard(benchmark::State& s) {
  Closure(s, Mustard(detail::BoundingVolume::kObbRss));
}
void BM_CollisionOpenMustardBaselineFclObbRss(benchmark::State& s) {
  CollisionOpen(s, Mustard(detail::BoundingVolume::kObbRssFcl));
}
void BM_ClosureMustardBaselineFclObbRss(benchmark::State& s) {
  Closure(s, Mustard(detail::BoundingVolume::kObbRssFcl));
}
void BM_ClosureMustardBaselineAabb(benchmark::State& s) {
  Closure(s, Mustard(detail::BoundingVolume::kAabb));
}

BENCHMARK(BM_CollisionCylinder)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CollisionCylinderTessellated)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CollisionMustard)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CollisionMustardBaselineFclObbRss)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CollisionMustardBaselineAabb)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CollisionMustardBaselineRss)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CollisionOpenCylinder)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CollisionOpenMustard)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CollisionOpenMustardBaselineFclObbRss)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CollisionOpenMustardBaselineAabb)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ClosureCylinder)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ClosureCylinderTessellated)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ClosureMustard)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ClosureMustardBaselineFclObbRss)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ClosureMustardBaselineAabb)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace graspd::kinematic

BENCHMARK_MAIN();
