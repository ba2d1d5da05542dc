#include "server/geometry/mesh_simplify.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "server/common/check.h"

namespace graspd::geometry {
namespace {

struct Cell {
  std::array<std::int64_t, 3> index;
  bool operator==(const Cell&) const = default;
};
struct CellHash {
  std::size_t operator()(const Cell& c) const {
    std::uint64_t h = 1469598103934665603ULL;
    for (const std::int64_t v : c.index) {
      h ^= static_cast<std::uint64_t>(v) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    }
    return static_cast<std::size_t>(h);
  }
};

}  // namespace

TriangleMesh SimplifyByVertexClustering(const TriangleMesh& mesh, double cell_size_m) {
  GRASPD_CHECK_ARG(std::isfinite(cell_size_m) && cell_size_m > 0.0,
                   "SimplifyByVertexClustering: cell_size_m must be positive and finite");
  const Aabb box = BoundingBox(mesh);
  std::unordered_map<Cell, std::int32_t, CellHash> cluster_of_cell;
  cluster_of_cell.reserve(mesh.vertices.size());
  std::vector<std::int32_t> cluster(mesh.vertices.size(), -1);
  std::vector<Eigen::Vector3d> sum;
  std::vector<int> count;
  for (const Triangle& t : mesh.triangles) {
    for (const std::int32_t v : t) {
      const auto vi = static_cast<std::size_t>(v);
      if (cluster[vi] >= 0) continue;
      const Eigen::Vector3d rel = (mesh.vertices[vi] - box.min_O) / cell_size_m;
      const Cell cell{{static_cast<std::int64_t>(std::floor(rel.x())),
                       static_cast<std::int64_t>(std::floor(rel.y())),
                       static_cast<std::int64_t>(std::floor(rel.z()))}};
      const auto [it, inserted] =
          cluster_of_cell.try_emplace(cell, static_cast<std::int32_t>(sum.size()));
      if (inserted) {
        sum.push_back(Eigen::Vector3d::Zero());
        count.push_back(0);
      }
      cluster[vi] = it->second;
      sum[static_cast<std::size_t>(it->second)] += mesh.vertices[vi];
      ++count[static_cast<std::size_t>(it->second)];
    }
  }
  TriangleMesh out;
  out.vertices.resize(sum.size());
  for (std::size_t c = 0; c < sum.size(); ++c)
    out.vertices[c] = sum[c] / count[c];

  std::vector<std::array<std::int32_t, 4>> keyed;  // sorted corners + original order
  keyed.reserve(mesh.triangles.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Triangle& t = mesh.triangles[i];
    const Triangle m{cluster[static_cast<std::size_t>(t[0])],
                     cluster[static_cast<std::size_t>(t[1])],
                     cluster[static_cast<std::size_t>(t[2])]};
    if (m[0] == m[1] || m[1] == m[2] || m[2] == m[0]) continue;
    std::array<std::int32_t, 3> s = m;
    std::sort(s.begin(), s.end());
    keyed.push_back({s[0], s[1], s[2], static_cast<std::int32_t>(i)});
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::int32_t> kept;
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    if (i > 0 && keyed[i][0] == keyed[i - 1][0] && keyed[i][1] == keyed[i - 1][1] &&
        keyed[i][2] == keyed[i - 1][2]) {
      continue;
    }
    kept.push_back(keyed[i][3]);
  }
  std::sort(kept.begin(), kept.end());  // keep the input's triangle order
  out.triangles.reserve(kept.size());
  for (const std::int32_t i : kept) {
    const Triangle& t = mesh.triangles[static_cast<std::size_t>(i)];
    out.triangles.push_back({cluster[static_cast<std::size_t>(t[0])],
                             cluster[static_cast<std::size_t>(t[1])],
                             cluster[static_cast<std::size_t>(t[2])]});
  }
  return out;
}

SimplifiedMesh SimplifyToTriangleBudget(const TriangleMesh& mesh, std::size_t max_triangles) {
  GRASPD_CHECK_ARG(max_triangles >= 4, "SimplifyToTriangleBudget: max_triangles = " +
                                           std::to_string(max_triangles) + " must be at least 4");
  if (mesh.triangles.size() <= max_triangles) return {mesh, 0.0};
  // A closed surface of area A clustered at h has about 2 A / h^2 triangles: start there.
  const double area = SurfaceArea(mesh);
  const double diagonal = BoundingBox(mesh).diagonal();
  double h = std::sqrt(2.0 * area / static_cast<double>(max_triangles));
  if (!(h > 0.0)) h = diagonal / 8.0;
  double fine = 0.0;    // largest cell known to give too many triangles
  double coarse = 0.0;  // smallest cell known to fit
  TriangleMesh best;
  for (int iteration = 0; iteration < 24; ++iteration) {
    TriangleMesh candidate = SimplifyByVertexClustering(mesh, h);
    if (candidate.triangles.size() <= max_triangles) {
      coarse = h;
      best = std::move(candidate);
      // Stop once the fit uses at least 85 % of the budget or the bracket is tight.
      if (best.triangles.size() * 100 >= max_triangles * 85) break;
    } else {
      fine = h;
    }
    if (coarse > 0.0 && fine > 0.0 && coarse / fine < 1.02) break;
    h = (coarse > 0.0 && fine > 0.0) ? std::sqrt(coarse * fine)
                                     : (coarse > 0.0 ? h / 1.3 : h * 1.3);
  }
  if (coarse == 0.0) {  // never fit (cannot happen for h beyond the diagonal, but be safe)
    coarse = 2.0 * diagonal;
    best = SimplifyByVertexClustering(mesh, coarse);
  }
  return {std::move(best), coarse};
}

}  // namespace graspd::geometry
