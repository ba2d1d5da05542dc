// graspd/plugins/three_point/three_point_search.cpp: FindEquilibriumTriples.
#include "plugins/three_point/three_point_search.h"

#include <algorithm>
#include <cmath>

#include "plugins/common/normal_hash.h"

namespace graspd::styles {
namespace {

// Normals shorter than this are "no normal" (the particle's samples).
constexpr double kMinNormal = 0.5;
// Points closer to the centre than this have no direction to compare the normal with.
constexpr double kMinRadius_m = 1e-9;

struct Context {
  const std::vector<geometry::SurfaceSample>& critical;
  const Eigen::Vector3d& centre;
  const ThreePointSearchOptions& options;
};

double CircumRadius(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double ab = (b - a).norm(), bc = (c - b).norm(), ca = (a - c).norm();
  const double twice_area = (b - a).cross(c - a).norm();
  if (twice_area <= 0.0) return std::numeric_limits<double>::infinity();
  return ab * bc * ca / (2.0 * twice_area);
}

// Two points of one triple are at most the circle's diameter apart: a cheap test before the
// normal lookup (on large objects most pairs fail it).
bool TooFarApart(const Context& ctx, int i, int j) {
  const double span = 2.0 * ctx.options.max_circle_radius_m;
  return (ctx.critical[i].p_OS - ctx.critical[j].p_OS).squaredNorm() > span * span;
}

// Geometric admissibility of a triple and its residual; false when it is not admissible.
bool Evaluate(const Context& ctx, Triple& triple) {
  const auto& s = ctx.critical;
  const Eigen::Vector3d& p0 = s[triple.sample[0]].p_OS;
  const Eigen::Vector3d& p1 = s[triple.sample[1]].p_OS;
  const Eigen::Vector3d& p2 = s[triple.sample[2]].p_OS;
  const double sep2 = ctx.options.min_separation_m * ctx.options.min_separation_m;
  if ((p0 - p1).squaredNorm() < sep2 || (p1 - p2).squaredNorm() < sep2 ||
      (p2 - p0).squaredNorm() < sep2) {
    return false;
  }
  if (CircumRadius(p0, p1, p2) > ctx.options.max_circle_radius_m) return false;
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
  double total = 0.0;
  for (int k = 0; k < 3; ++k) {
    const geometry::SurfaceSample& x = s[triple.sample[k]];
    const double w = triple.force_weight[k];
    force += w * x.n_O;
    moment += w * (x.p_OS - ctx.centre).cross(x.n_O);
    total += w;
  }
  triple.residual = force.norm() / total + moment.norm() / (ctx.options.torque_length_m * total);
  return true;
}

// Keeps the best triples, skipping one whose three points all lie within diversity_m of the
// points of a triple already kept.
std::vector<Triple> RankAndThin(const Context& ctx, std::vector<Triple> matches) {
  std::sort(matches.begin(), matches.end(), [](const Triple& a, const Triple& b) {
    if (a.residual != b.residual) return a.residual < b.residual;
    return a.sample < b.sample;  // deterministic ties
  });
  const double d2 = ctx.options.diversity_m * ctx.options.diversity_m;
  std::vector<Triple> kept;
  for (const Triple& t : matches) {
    if (static_cast<int>(kept.size()) >= ctx.options.max_triples) break;
    bool duplicate = false;
    for (const Triple& k : kept) {
      int near = 0;
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
          if ((ctx.critical[t.sample[a]].p_OS - ctx.critical[k.sample[b]].p_OS).squaredNorm() <=
              d2) {
            ++near;
            break;
          }
        }
      }
      if (near == 3) {
        duplicate = true;
        break;
      }
    }
    if (!duplicate) kept.push_back(t);
  }
  return kept;
}

std::vector<Triple> SymmetricTriples(const Context& ctx, const NormalHash& hash,
                                     std::vector<Eigen::Vector3d> const& n, std::size_t& raw) {
  std::vector<Triple> matches;
  const double tol = ctx.options.normal_tolerance;
  const int count = static_cast<int>(n.size());
  // |n_i + n_j| must be within tol of 1 for -(n_i + n_j) to be within tol of a unit normal:
  // with |n_i + n_j|^2 = 2 + 2 n_i.n_j that bounds the dot product.
  const double dot_lo = (std::max(0.0, 1.0 - tol) * std::max(0.0, 1.0 - tol) - 2.0) / 2.0;
  const double dot_hi = ((1.0 + tol) * (1.0 + tol) - 2.0) / 2.0;
  for (int i = 0; i < count && matches.size() < ctx.options.max_matches; ++i) {
    for (int j = i + 1; j < count; ++j) {
      const double d = n[i].dot(n[j]);
      if (d < dot_lo || d > dot_hi) continue;
      if (TooFarApart(ctx, i, j)) continue;
      const Eigen::Vector3d target = -(n[i] + n[j]);
      hash.ForEachNear(target, tol, [&](int k) {
        if (k <= j) return;
        Triple t;
        t.sample = {i, j, k};
        t.kind = TripleKind::kSymmetric;
        if (Evaluate(ctx, t)) matches.push_back(t);
      });
    }
  }
  raw = matches.size();
  return matches;
}

std::vector<Triple> RelaxedTriples(const Context& ctx, const NormalHash& hash,
                                   std::vector<Eigen::Vector3d> const& n, std::size_t& raw) {
  std::vector<Triple> matches;
  const double tol = ctx.options.normal_tolerance;
  const int count = static_cast<int>(n.size());
  for (int i = 0; i < count && matches.size() < ctx.options.max_matches; ++i) {
    for (int k = 0; k < count; ++k) {  // k is the axis n3
      const double c = n[i].dot(n[k]);
      if (k == i || c >= -tol) continue;  // F3 = -2 n1.n3 must be clearly positive
      if (TooFarApart(ctx, i, k)) continue;
      const Eigen::Vector3d target = 2.0 * c * n[k] - n[i];
      hash.ForEachNear(target, tol, [&](int j) {
        // Each unordered pair {i, j} about axis k once.
        if (j <= i || j == k) return;
        Triple t;
        t.sample = {i, j, k};
        t.force_weight = {1.0, 1.0, -2.0 * c};
        t.kind = TripleKind::kRelaxed;
        if (Evaluate(ctx, t)) matches.push_back(t);
      });
    }
  }
  raw = matches.size();
  return matches;
}

}  // namespace

ThreePointSearchResult FindEquilibriumTriples(const std::vector<geometry::SurfaceSample>& samples,
                                              const Eigen::Vector3d& centre_O,
                                              const ThreePointSearchOptions& options) {
  ThreePointSearchResult result;
  for (const geometry::SurfaceSample& s : samples) {
    const double len = s.n_O.norm();
    if (len < kMinNormal) continue;
    const Eigen::Vector3d d = s.p_OS - centre_O;
    const double r = d.norm();
    if (r < kMinRadius_m) continue;
    geometry::SurfaceSample unit = s;
    unit.n_O = s.n_O / len;
    if (d.cross(unit.n_O).norm() / r <= options.critical_tolerance) result.critical.push_back(unit);
  }
  if (result.critical.size() < 3) return result;

  std::vector<Eigen::Vector3d> normals;
  normals.reserve(result.critical.size());
  for (const geometry::SurfaceSample& s : result.critical)
    normals.push_back(s.n_O);
  // Cells twice the query radius: a query then touches at most 2 x 2 x 2 cells.
  const NormalHash hash(normals, 2.0 * options.normal_tolerance);
  const Context ctx{result.critical, centre_O, options};

  result.kind = TripleKind::kSymmetric;
  std::vector<Triple> matches = SymmetricTriples(ctx, hash, normals, result.raw_matches);
  if (matches.empty() && options.allow_relaxed) {
    result.kind = TripleKind::kRelaxed;
    matches = RelaxedTriples(ctx, hash, normals, result.raw_matches);
  }
  result.triples = RankAndThin(ctx, std::move(matches));
  return result;
}

}  // namespace graspd::styles
