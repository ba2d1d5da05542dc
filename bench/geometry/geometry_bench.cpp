// Benchmarks of server/geometry on the YCB mustard bottle (65k triangles), each beside a naive
// baseline in the same run so the ratio survives a noisy machine:
//   load + validate     ours (parse, weld, topology, repairs)    vs assimp's own clean-up
//                       (JoinIdenticalVertices + FindDegenerates + FixInfacingNormals), and
//                       parse only (the floor)
//   build object        MeshObject::Create (tree, pseudo-normals, planning mesh, integrals)
//   sampling            area table + binary search                vs a linear scan per sample
//   closest point       TriangleBvh                               vs testing every triangle
//   ray                 TriangleBvh                               vs testing every triangle
// plus the parametric and primitive queries for scale.
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <benchmark/benchmark.h>

#include <assimp/Importer.hpp>
#include <filesystem>
#include <fstream>

#include "server/geometry/expression_surface.h"
#include "server/geometry/mesh_bvh.h"
#include "server/geometry/mesh_loader.h"
#include "server/geometry/mesh_object.h"
#include "server/geometry/parametric_object.h"
#include "server/geometry/primitive_object.h"
#include "server/geometry/seeded_random.h"
#include "server/geometry/surface_library.h"
#include "tests/support/oracle.h"

namespace graspd::geometry {
namespace {

const std::string& MustardBytes() {
  static const std::string bytes = [] {
    const std::filesystem::path path =
        graspd::testing::DatasetsDir() / "ycb" / "mustard_bottle" / "nontextured.stl";
    std::error_code error;
    const auto size = std::filesystem::file_size(path, error);
    if (error) return std::string();
    std::string out(static_cast<std::size_t>(size), '\0');
    std::ifstream in(path, std::ios::binary);
    in.read(out.data(), static_cast<std::streamsize>(size));
    return out;
  }();
  return bytes;
}

const MeshObject* Mustard() {
  static const std::shared_ptr<const MeshObject> object =
      MustardBytes().empty() ? nullptr : LoadMeshObjectFromBytes(MustardBytes(), MeshFormat::kStl);
  return object.get();
}

bool NeedMustard(benchmark::State& state) {
  if (Mustard() != nullptr) return true;
  state.SkipWithError("no YCB dataset (set GRASPD_DATASETS_DIR)");
  return false;
}

// Query points in and around the bottle's bounding box, fixed by a seed.
std::vector<Eigen::Vector3d> Queries(const Aabb& box, int n) {
  SeededRandom random(1);
  std::vector<Eigen::Vector3d> out;
  const Eigen::Vector3d lo = box.min_O - 0.2 * box.extent(), hi = box.max_O + 0.2 * box.extent();
  for (int i = 0; i < n; ++i) {
    out.emplace_back(random.Uniform(lo.x(), hi.x()), random.Uniform(lo.y(), hi.y()),
                     random.Uniform(lo.z(), hi.z()));
  }
  return out;
}

void BM_YcbLoadValidate(benchmark::State& state) {
  if (!NeedMustard(state)) return;
  for (auto _ : state) {
    ValidatedMesh mesh = LoadMeshFromBytes(MustardBytes(), MeshFormat::kStl, {});
    benchmark::DoNotOptimize(mesh.mesh.triangles.data());
  }
}
BENCHMARK(BM_YcbLoadValidate)->Unit(benchmark::kMillisecond);

// Baseline: assimp's post-processing steps that overlap ours (it does not check manifoldness,
// fill holes or fix fins).
void BM_YcbLoadAssimpCleanup(benchmark::State& state) {
  if (!NeedMustard(state)) return;
  for (auto _ : state) {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFileFromMemory(
        MustardBytes().data(), MustardBytes().size(),
        aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_FindDegenerates |
            aiProcess_FixInfacingNormals | aiProcess_ValidateDataStructure,
        "stl");
    benchmark::DoNotOptimize(scene);
  }
}
BENCHMARK(BM_YcbLoadAssimpCleanup)->Unit(benchmark::kMillisecond);

void BM_YcbParseOnly(benchmark::State& state) {
  if (!NeedMustard(state)) return;
  for (auto _ : state) {
    TriangleMesh mesh = ParseMeshBytes(MustardBytes(), MeshFormat::kStl, {});
    benchmark::DoNotOptimize(mesh.triangles.data());
  }
}
BENCHMARK(BM_YcbParseOnly)->Unit(benchmark::kMillisecond);

void BM_YcbBuildMeshObject(benchmark::State& state) {
  if (!NeedMustard(state)) return;
  const ValidatedMesh mesh = LoadMeshFromBytes(MustardBytes(), MeshFormat::kStl, {});
  for (auto _ : state) {
    auto object = MeshObject::Create(mesh, "mustard");
    benchmark::DoNotOptimize(object.get());
  }
}
BENCHMARK(BM_YcbBuildMeshObject)->Unit(benchmark::kMillisecond);

void BM_SampleMesh(benchmark::State& state) {
  if (!NeedMustard(state)) return;
  const int n = static_cast<int>(state.range(0));
  std::uint64_t seed = 0;
  for (auto _ : state) {
    auto samples = Mustard()->SampleSurface({.count = n, .seed = seed++});
    benchmark::DoNotOptimize(samples.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_SampleMesh)->Arg(1024)->Unit(benchmark::kMicrosecond);

// Baseline: the same draws, but each sample walks the cumulative areas from the start.
void BM_SampleMeshLinearScan(benchmark::State& state) {
  if (!NeedMustard(state)) return;
  const TriangleMesh& mesh = Mustard()->mesh();
  std::vector<double> cumulative(mesh.triangles.size());
  double total = 0.0;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    cumulative[i] = total += TriangleArea(mesh, i);
  const int n = static_cast<int>(state.range(0));
  std::uint64_t seed = 0;
  for (auto _ : state) {
    SeededRandom random(seed++);
    std::vector<SurfaceSample> samples(static_cast<std::size_t>(n));
    for (SurfaceSample& s : samples) {
      const double pick = random.Uniform(0.0, total);
      std::size_t f = 0;
      while (f + 1 < cumulative.size() && cumulative[f] <= pick)
        ++f;
      const double r1 = std::sqrt(random.Uniform()), r2 = random.Uniform();
      s.p_OS = (1 - r1) * mesh.corner(f, 0) + r1 * (1 - r2) * mesh.corner(f, 1) +
               r1 * r2 * mesh.corner(f, 2);
      s.n_O = TriangleNormal(mesh, f);
    }
    benchmark::DoNotOptimize(samples.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_SampleMeshLinearScan)->Arg(1024)->Unit(benchmark::kMicrosecond);

void BM_SampleParametricCup(benchmark::State& state) {
  static const auto cup = ParametricObject::Create(MakeCupSurface());
  std::uint64_t seed = 0;
  for (auto _ : state) {
    auto samples = cup->SampleSurface({.count = 1024, .seed = seed++});
    benchmark::DoNotOptimize(samples.data());
  }
  state.SetItemsProcessed(state.iterations() * 1024);
}
BENCHMARK(BM_SampleParametricCup)->Unit(benchmark::kMicrosecond);

void BM_ClosestPointMeshBvh(benchmark::State& state) {
  if (!NeedMustard(state)) return;
  const std::vector<Eigen::Vector3d> queries = Queries(Mustard()->bounding_box(), 1024);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(Mustard()->ClosestPoint(queries[i++ % queries.size()]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClosestPointMeshBvh)->Unit(benchmark::kMicrosecond);

void BM_ClosestPointMeshBruteForce(benchmark::State& state) {
  if (!NeedMustard(state)) return;
  const std::vector<Eigen::Vector3d> queries = Queries(Mustard()->bounding_box(), 64);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        ClosestPointBruteForce(Mustard()->mesh(), queries[i++ % queries.size()]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClosestPointMeshBruteForce)->Unit(benchmark::kMicrosecond);

void BM_RayMeshBvh(benchmark::State& state) {
  if (!NeedMustard(state)) return;
  const std::vector<Eigen::Vector3d> queries = Queries(Mustard()->bounding_box(), 1024);
  const Eigen::Vector3d centre = Mustard()->centre_of_mass();
  std::size_t i = 0;
  for (auto _ : state) {
    const Eigen::Vector3d& q = queries[i++ % queries.size()];
    benchmark::DoNotOptimize(Mustard()->CastRay(Ray{q, (centre - q).normalized()}));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RayMeshBvh)->Unit(benchmark::kMicrosecond);

void BM_RayMeshBruteForce(benchmark::State& state) {
  if (!NeedMustard(state)) return;
  const std::vector<Eigen::Vector3d> queries = Queries(Mustard()->bounding_box(), 64);
  const Eigen::Vector3d centre = Mustard()->centre_of_mass();
  std::size_t i = 0;
  for (auto _ : state) {
    const Eigen::Vector3d& q = queries[i++ % queries.size()];
    benchmark::DoNotOptimize(
        CastRayBruteForce(Mustard()->mesh(), q, (centre - q).normalized(), kInfinity));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RayMeshBruteForce)->Unit(benchmark::kMicrosecond);

void BM_ClosestPointParametricCup(benchmark::State& state) {
  static const auto cup = ParametricObject::Create(MakeCupSurface());
  const std::vector<Eigen::Vector3d> queries = Queries(cup->bounding_box(), 1024);
  std::size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(cup->ClosestPoint(queries[i++ % queries.size()]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClosestPointParametricCup)->Unit(benchmark::kMicrosecond);

void BM_ClosestPointPrimitiveCylinder(benchmark::State& state) {
  static const auto cylinder = PrimitiveObject::Create(Cylinder{0.03, 0.1});
  const std::vector<Eigen::Vector3d> queries = Queries(cylinder->bounding_box(), 1024);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cylinder->ClosestPoint(queries[i++ % queries.size()]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClosestPointPrimitiveCylinder)->Unit(benchmark::kMicrosecond);

void BM_BuildParametricCup(benchmark::State& state) {
  const auto surface = MakeCupSurface();
  for (auto _ : state)
    benchmark::DoNotOptimize(ParametricObject::Create(surface).get());
}
BENCHMARK(BM_BuildParametricCup)->Unit(benchmark::kMillisecond);

// A user torus as expressions: muparser evaluation and finite-difference frames dominate.
void BM_BuildExpressionTorus(benchmark::State& state) {
  ExpressionSurfaceSpec spec;
  spec.hx = "(R + r*cos(2*pi*s))*cos(2*pi*t)";
  spec.hy = "(R + r*cos(2*pi*s))*sin(2*pi*t)";
  spec.hz = "r*sin(2*pi*s)";
  spec.parameters = {{"R", 0.05}, {"r", 0.015}};
  for (auto _ : state) {
    benchmark::DoNotOptimize(ParametricObject::Create(ExpressionSurface::Create(spec)).get());
  }
}
BENCHMARK(BM_BuildExpressionTorus)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace graspd::geometry

BENCHMARK_MAIN();
