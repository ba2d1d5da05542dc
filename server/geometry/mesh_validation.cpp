#include "server/geometry/mesh_validation.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_set>

#include "server/common/check.h"
#include "server/geometry/detail/half_edges.h"
#include "server/geometry/detail/text.h"
#include "server/geometry/mass_properties.h"

namespace graspd::geometry {
namespace {

using detail::FormatNumber;
using detail::FormatPoint;

std::uint64_t Mix(std::uint64_t x) {  // splitmix64 finaliser: a cheap, well-spread hash
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t EdgeKey(std::int32_t a, std::int32_t b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b));
  const auto hi = static_cast<std::uint64_t>(std::max(a, b));
  return (lo << 32) | hi;
}

// "1 edge", "2 edges"; words with an irregular plural pass it explicitly.
std::string Plural(std::size_t n, const std::string& word, const std::string& plural = "") {
  return std::to_string(n) + " " + (n == 1 ? word : (plural.empty() ? word + "s" : plural));
}

// Open-addressing table of vertex indices keyed by a 64-bit hash (linear probing, at most
// half full); the caller decides what "same key" means by comparing the vertices.
class IndexTable {
 public:
  explicit IndexTable(std::size_t n) {
    std::size_t size = 16;
    while (size < 2 * n)
      size *= 2;
    slots_.assign(size, -1);
    mask_ = size - 1;
  }
  // The slot holding an index equal (by `same`) to the key, or the empty slot to put it in.
  template <typename Same>
  std::int32_t& Find(std::uint64_t hash, const Same& same) {
    std::size_t i = static_cast<std::size_t>(hash) & mask_;
    while (slots_[i] >= 0 && !same(slots_[i]))
      i = (i + 1) & mask_;
    return slots_[i];
  }

 private:
  std::vector<std::int32_t> slots_;
  std::size_t mask_ = 0;
};

std::uint64_t HashBits(const Eigen::Vector3d& p) {
  // +0.0 and -0.0 are the same point: adding 0.0 turns -0.0 into +0.0.
  return Mix(std::bit_cast<std::uint64_t>(p.x() + 0.0) ^
             Mix(std::bit_cast<std::uint64_t>(p.y() + 0.0) ^
                 Mix(std::bit_cast<std::uint64_t>(p.z() + 0.0))));
}

std::array<std::int64_t, 3> CellOf(const Eigen::Vector3d& p, double inverse_cell) {
  return {static_cast<std::int64_t>(std::floor(p.x() * inverse_cell)),
          static_cast<std::int64_t>(std::floor(p.y() * inverse_cell)),
          static_cast<std::int64_t>(std::floor(p.z() * inverse_cell))};
}

std::uint64_t HashCell(const std::array<std::int64_t, 3>& c) {
  return Mix(static_cast<std::uint64_t>(c[0]) ^
             Mix(static_cast<std::uint64_t>(c[1]) ^ Mix(static_cast<std::uint64_t>(c[2]))));
}

// Welds vertices: exact duplicates through a hash of their bits, then near ones through a grid
// of cells 2 tol wide, so every vertex within tol of v lies in at most 2 cells per axis.
// Returns old index -> representative index (into `vertices`), for referenced vertices only.
std::vector<std::int32_t> WeldVertices(const std::vector<Eigen::Vector3d>& vertices,
                                       const std::vector<char>& referenced, double tolerance,
                                       std::size_t* welded) {
  std::vector<std::int32_t> map(vertices.size(), -1);
  std::vector<std::int32_t> unique;
  {
    IndexTable exact(vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      if (!referenced[i]) continue;
      const Eigen::Vector3d& p = vertices[i];
      std::int32_t& slot = exact.Find(HashBits(p), [&](std::int32_t j) {
        const Eigen::Vector3d& o = vertices[static_cast<std::size_t>(j)];
        return o.x() == p.x() && o.y() == p.y() && o.z() == p.z();
      });
      if (slot < 0) {
        slot = static_cast<std::int32_t>(i);
        unique.push_back(slot);
      }
      map[i] = slot;
    }
  }
  if (tolerance > 0.0) {
    const double inverse_cell = 1.0 / (2.0 * tolerance);
    const double tol2 = tolerance * tolerance;
    IndexTable head(unique.size());  // cell -> the latest representative inserted in it
    std::vector<std::int32_t> next(vertices.size(), -1);  // older representatives, same cell
    std::vector<std::array<std::int64_t, 3>> cell_of(vertices.size());  // of representatives
    auto slot_of = [&](const std::array<std::int64_t, 3>& c) -> std::int32_t& {
      return head.Find(HashCell(c), [&](std::int32_t j) {
        const auto& other = cell_of[static_cast<std::size_t>(j)];
        return other[0] == c[0] && other[1] == c[1] && other[2] == c[2];
      });
    };
    for (const std::int32_t v : unique) {
      const Eigen::Vector3d& p = vertices[static_cast<std::size_t>(v)];
      const auto lo = CellOf(p - Eigen::Vector3d::Constant(tolerance), inverse_cell);
      const auto hi = CellOf(p + Eigen::Vector3d::Constant(tolerance), inverse_cell);
      std::int32_t found = -1;
      for (std::int64_t x = lo[0]; x <= hi[0] && found < 0; ++x) {
        for (std::int64_t y = lo[1]; y <= hi[1] && found < 0; ++y) {
          for (std::int64_t z = lo[2]; z <= hi[2] && found < 0; ++z) {
            for (std::int32_t r = slot_of({x, y, z}); r >= 0;
                 r = next[static_cast<std::size_t>(r)]) {
              if ((vertices[static_cast<std::size_t>(r)] - p).squaredNorm() <= tol2) {
                found = r;
                break;
              }
            }
          }
        }
      }
      if (found >= 0) {
        map[static_cast<std::size_t>(v)] = found;
        continue;
      }
      cell_of[static_cast<std::size_t>(v)] = CellOf(p, inverse_cell);
      std::int32_t& own = slot_of(cell_of[static_cast<std::size_t>(v)]);
      next[static_cast<std::size_t>(v)] = own;
      own = v;
    }
    // Exact duplicates point at their first copy; route them to that copy's representative.
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      if (map[i] >= 0) map[i] = map[static_cast<std::size_t>(map[i])];
    }
  }
  std::size_t reps = 0, used = 0;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (map[i] < 0) continue;
    ++used;
    if (map[i] == static_cast<std::int32_t>(i)) ++reps;
  }
  *welded = used - reps;
  return map;
}

// Removes repeated and coincident triangles. Triangles with the same vertex set are "even" if
// they are a rotation of the sorted triple and "odd" otherwise; the even and odd copies cancel
// in pairs (a fin has no volume), and one copy of the surplus orientation is kept. Groups are
// found by hashing the sorted triple, so the cost is linear.
std::vector<Triangle> RemoveDuplicates(const std::vector<Triangle>& triangles,
                                       std::size_t* duplicates, std::size_t* opposite_pairs) {
  const std::size_t n = triangles.size();
  auto sorted = [&](std::size_t i) {
    Triangle s = triangles[i];
    std::sort(s.begin(), s.end());
    return s;
  };
  std::vector<Triangle> keys(n);
  std::vector<char> even(n);
  std::vector<std::int32_t> group(n);  // the first triangle with the same vertex set
  IndexTable table(n);
  bool any_repeat = false;
  for (std::size_t i = 0; i < n; ++i) {
    keys[i] = sorted(i);
    const Triangle& t = triangles[i];
    const std::size_t k =
        static_cast<std::size_t>(std::min_element(t.begin(), t.end()) - t.begin());
    even[i] = static_cast<char>(t[(k + 1) % 3] == keys[i][1]);
    const Triangle& key = keys[i];
    const std::uint64_t hash =
        Mix(static_cast<std::uint64_t>(key[0]) ^
            Mix(static_cast<std::uint64_t>(key[1]) ^ Mix(static_cast<std::uint64_t>(key[2]))));
    std::int32_t& slot =
        table.Find(hash, [&](std::int32_t j) { return keys[static_cast<std::size_t>(j)] == key; });
    if (slot < 0) slot = static_cast<std::int32_t>(i);
    group[i] = slot;
    any_repeat = any_repeat || slot != static_cast<std::int32_t>(i);
  }
  if (!any_repeat) return triangles;
  // Per group (indexed by its first triangle): counts and the first of each orientation.
  std::vector<std::int32_t> n_even(n, 0), n_odd(n, 0), first_even(n, -1), first_odd(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const auto g = static_cast<std::size_t>(group[i]);
    if (even[i]) {
      if (n_even[g]++ == 0) first_even[g] = static_cast<std::int32_t>(i);
    } else {
      if (n_odd[g]++ == 0) first_odd[g] = static_cast<std::int32_t>(i);
    }
  }
  std::vector<Triangle> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto g = static_cast<std::size_t>(group[i]);
    if (g == i) {  // account for the group once
      const auto e = static_cast<std::size_t>(n_even[g]), o = static_cast<std::size_t>(n_odd[g]);
      *opposite_pairs += std::min(e, o);
      if (e != o) *duplicates += (e > o ? e - o : o - e) - 1;
    }
    const std::int32_t keep = n_even[g] > n_odd[g]   ? first_even[g]
                              : n_odd[g] > n_even[g] ? first_odd[g]
                                                     : -1;
    if (keep == static_cast<std::int32_t>(i)) out.push_back(triangles[i]);
  }
  return out;
}

// Edge adjacency: for every triangle side, the triangle across it (-1 at a boundary).
struct Adjacency {
  std::vector<std::array<std::int32_t, 3>> neighbour;
  std::size_t boundary_edges = 0;
  std::size_t nonmanifold_edges = 0;
  std::uint64_t example_nonmanifold = 0;
  std::size_t example_count = 0;
};

Adjacency BuildAdjacency(const std::vector<Triangle>& triangles, std::size_t vertex_count) {
  const std::vector<detail::HalfEdge> half = detail::GroupHalfEdges(triangles, vertex_count);
  Adjacency adj;
  adj.neighbour.assign(triangles.size(), {-1, -1, -1});
  for (std::size_t begin = 0; begin < half.size();) {
    std::size_t end = begin + 1;
    while (end < half.size() && half[end].lo == half[begin].lo && half[end].hi == half[begin].hi) {
      ++end;
    }
    const std::size_t count = end - begin;
    if (count == 1) {
      ++adj.boundary_edges;
    } else if (count == 2) {
      const detail::HalfEdge& a = half[begin];
      const detail::HalfEdge& b = half[begin + 1];
      adj.neighbour[static_cast<std::size_t>(a.triangle)][static_cast<std::size_t>(a.side)] =
          b.triangle;
      adj.neighbour[static_cast<std::size_t>(b.triangle)][static_cast<std::size_t>(b.side)] =
          a.triangle;
    } else if (adj.nonmanifold_edges++ == 0) {
      adj.example_nonmanifold = EdgeKey(half[begin].lo, half[begin].hi);
      adj.example_count = count;
    }
    begin = end;
  }
  return adj;
}

// True if triangle t traverses the undirected edge {a, b} from a to b.
bool Traverses(const Triangle& t, std::int32_t a, std::int32_t b) {
  for (std::size_t k = 0; k < 3; ++k) {
    if (t[k] == a && t[(k + 1) % 3] == b) return true;
  }
  return false;
}

// Breadth-first orientation propagation; returns the component of each triangle. Flips are
// applied to `triangles`; a component is flipped back as a whole if that changes fewer faces.
std::vector<std::int32_t> OrientConsistently(std::vector<Triangle>& triangles, const Adjacency& adj,
                                             const std::vector<Eigen::Vector3d>& vertices,
                                             std::string_view source, std::size_t* flipped,
                                             std::size_t* components) {
  const std::size_t n = triangles.size();
  std::vector<std::int32_t> component(n, -1);
  std::vector<char> flip(n, 0);
  std::vector<std::int32_t> queue;
  queue.reserve(n);
  std::int32_t next_component = 0;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (component[seed] >= 0) continue;
    const std::int32_t c = next_component++;
    queue.clear();
    queue.push_back(static_cast<std::int32_t>(seed));
    component[seed] = c;
    std::size_t flips_here = 0;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::size_t f = static_cast<std::size_t>(queue[head]);
      for (std::size_t k = 0; k < 3; ++k) {
        const std::int32_t g = adj.neighbour[f][k];
        if (g < 0) continue;
        const std::int32_t a = triangles[f][k], b = triangles[f][(k + 1) % 3];
        // f (as oriented now) runs a -> b iff not flipped; g must run b -> a.
        const bool f_runs_ab = !flip[f];
        const bool g_runs_ab_raw = Traverses(triangles[static_cast<std::size_t>(g)], a, b);
        const std::size_t gi = static_cast<std::size_t>(g);
        if (component[gi] < 0) {
          component[gi] = c;
          flip[gi] = static_cast<char>(g_runs_ab_raw == f_runs_ab);
          flips_here += static_cast<std::size_t>(flip[gi]);
          queue.push_back(g);
        } else {
          const bool g_runs_ab = g_runs_ab_raw != static_cast<bool>(flip[gi]);
          if (g_runs_ab == f_runs_ab) {
            ThrowInvalidArgument(std::string(source) +
                                 ": the surface is not orientable (it has no consistent inside "
                                 "and outside, like a Moebius strip) near " +
                                 FormatPoint(vertices[static_cast<std::size_t>(a)]));
          }
        }
      }
    }
    if (2 * flips_here > queue.size()) {
      for (const std::int32_t f : queue)
        flip[static_cast<std::size_t>(f)] ^= 1;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (flip[i]) {
      std::swap(triangles[i][1], triangles[i][2]);
      ++*flipped;
    }
  }
  *components = static_cast<std::size_t>(next_component);
  return component;
}

// Closes one boundary loop (its edges run loop[i] -> loop[i+1], the direction the new
// triangles must use) by greedy ear clipping: each step cuts the ear whose new edge is
// shortest, skipping ears whose new edge already exists in the mesh (that would make it
// non-manifold). Shortest-first zips thin cracks shut across their width and fans convex
// holes without a new vertex; a centroid fan finishes any loop no valid ear is left in.
void TriangulateLoop(std::vector<std::int32_t> loop, std::vector<Eigen::Vector3d>& vertices,
                     std::vector<Triangle>& triangles,
                     std::unordered_set<std::uint64_t>& existing_edges) {
  while (loop.size() > 3) {
    const std::size_t n = loop.size();
    std::size_t best = n;
    double best_length = kInfinity;
    for (std::size_t i = 0; i < n; ++i) {
      const std::int32_t a = loop[(i + n - 1) % n], c = loop[(i + 1) % n];
      if (a == c || loop[i] == a || loop[i] == c || existing_edges.count(EdgeKey(a, c)) > 0) {
        continue;
      }
      const double length =
          (vertices[static_cast<std::size_t>(a)] - vertices[static_cast<std::size_t>(c)]).norm();
      if (length < best_length) {
        best_length = length;
        best = i;
      }
    }
    if (best == n) break;
    const std::int32_t a = loop[(best + n - 1) % n], b = loop[best], c = loop[(best + 1) % n];
    triangles.push_back({a, b, c});
    existing_edges.insert(EdgeKey(a, c));
    loop.erase(loop.begin() + static_cast<std::ptrdiff_t>(best));
  }
  if (loop.size() == 3) {
    // Its three sides are loop edges (boundary edges or diagonals cut above): all valid.
    triangles.push_back({loop[0], loop[1], loop[2]});
    return;
  }
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const std::int32_t v : loop)
    centre += vertices[static_cast<std::size_t>(v)];
  centre /= static_cast<double>(loop.size());
  const auto c = static_cast<std::int32_t>(vertices.size());
  vertices.push_back(centre);
  for (std::size_t i = 0; i < loop.size(); ++i) {
    triangles.push_back({loop[i], loop[(i + 1) % loop.size()], c});
  }
}

struct HoleStats {
  double area_added = 0.0;
  std::size_t filled = 0;
  std::size_t triangles_added = 0;
  std::size_t largest_filled = 0;
  std::size_t open_loops = 0;
  std::size_t open_edges = 0;
  std::size_t largest_open = 0;
};

// Walks the boundary loops (hole edges run opposite to their triangle's side) and fills those
// of at most max_edges edges.
HoleStats FillHoles(std::vector<Eigen::Vector3d>& vertices, std::vector<Triangle>& triangles,
                    std::vector<std::int32_t>& component, const Adjacency& adj, bool fill,
                    std::size_t max_edges) {
  HoleStats stats;
  struct HoleEdge {
    std::int32_t from, to, component;
    bool used;
  };
  std::vector<HoleEdge> edges;
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    for (std::size_t k = 0; k < 3; ++k) {
      if (adj.neighbour[f][k] >= 0) continue;
      edges.push_back({triangles[f][(k + 1) % 3], triangles[f][k], component[f], false});
    }
  }
  if (edges.empty()) return stats;
  std::unordered_set<std::uint64_t> existing_edges;
  if (fill) {
    existing_edges.reserve(3 * triangles.size());
    for (const Triangle& t : triangles) {
      for (std::size_t k = 0; k < 3; ++k)
        existing_edges.insert(EdgeKey(t[k], t[(k + 1) % 3]));
    }
  }
  std::sort(edges.begin(), edges.end(), [](const HoleEdge& a, const HoleEdge& b) {
    return a.from != b.from ? a.from < b.from : a.to < b.to;
  });
  auto first_from = [&](std::int32_t v) {
    return std::lower_bound(edges.begin(), edges.end(), v,
                            [](const HoleEdge& e, std::int32_t x) { return e.from < x; });
  };
  std::vector<std::int32_t> loop;
  for (std::size_t start = 0; start < edges.size(); ++start) {
    if (edges[start].used) continue;
    loop.clear();
    std::size_t current = start;
    while (true) {
      edges[current].used = true;
      loop.push_back(edges[current].from);
      const std::int32_t v = edges[current].to;
      if (v == edges[start].from) break;
      auto it = first_from(v);
      while (it != edges.end() && it->from == v && it->used)
        ++it;
      if (it == edges.end() || it->from != v) break;  // cannot happen once oriented; be safe
      current = static_cast<std::size_t>(it - edges.begin());
    }
    const bool closed_loop = edges[current].to == edges[start].from;
    if (fill && closed_loop && loop.size() <= max_edges && loop.size() >= 3) {
      const std::size_t before = triangles.size();
      TriangulateLoop(loop, vertices, triangles, existing_edges);
      for (std::size_t i = before; i < triangles.size(); ++i) {
        component.push_back(edges[start].component);
        const Eigen::Vector3d& a = vertices[static_cast<std::size_t>(triangles[i][0])];
        stats.area_added +=
            0.5 * (vertices[static_cast<std::size_t>(triangles[i][1])] - a)
                      .cross(vertices[static_cast<std::size_t>(triangles[i][2])] - a)
                      .norm();
      }
      stats.triangles_added += triangles.size() - before;
      ++stats.filled;
      stats.largest_filled = std::max(stats.largest_filled, loop.size());
    } else {
      ++stats.open_loops;
      stats.open_edges += loop.size();
      stats.largest_open = std::max(stats.largest_open, loop.size());
    }
  }
  return stats;
}

struct UnionFind {
  std::vector<std::int32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::int32_t Find(std::int32_t x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  }
  void Unite(std::int32_t a, std::int32_t b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }
};

// A vertex is a pinch point when its triangle corners fall into more than one fan: corners
// are joined across every shared edge, then the fans at each vertex are counted.
std::size_t CountPinchVertices(const std::vector<Triangle>& triangles, std::size_t vertex_count) {
  const std::vector<detail::HalfEdge> half = detail::GroupHalfEdges(triangles, vertex_count);
  UnionFind corners(3 * triangles.size());
  // The corners at an edge's two ends: side k of triangle f runs from corner k to k + 1.
  auto ends = [&](const detail::HalfEdge& e, std::int32_t* at_lo, std::int32_t* at_hi) {
    const auto f = static_cast<std::size_t>(e.triangle), k = static_cast<std::size_t>(e.side);
    const auto from = static_cast<std::int32_t>(3 * f + k);
    const auto to = static_cast<std::int32_t>(3 * f + (k + 1) % 3);
    const bool forward = triangles[f][k] == e.lo;
    *at_lo = forward ? from : to;
    *at_hi = forward ? to : from;
  };
  for (std::size_t i = 0; i + 1 < half.size(); ++i) {
    if (half[i].lo != half[i + 1].lo || half[i].hi != half[i + 1].hi) continue;
    std::int32_t a_lo, a_hi, b_lo, b_hi;
    ends(half[i], &a_lo, &a_hi);
    ends(half[i + 1], &b_lo, &b_hi);
    corners.Unite(a_lo, b_lo);
    corners.Unite(a_hi, b_hi);
  }
  // fan[v]: -1 unseen, >= 0 the root of its first fan, -2 already counted as a pinch.
  std::vector<std::int32_t> fan(vertex_count, -1);
  std::size_t pinches = 0;
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    for (std::size_t k = 0; k < 3; ++k) {
      std::int32_t& slot = fan[static_cast<std::size_t>(triangles[f][k])];
      const std::int32_t root = corners.Find(static_cast<std::int32_t>(3 * f + k));
      if (slot == -1) {
        slot = root;
      } else if (slot >= 0 && slot != root) {
        ++pinches;
        slot = -2;
      }
    }
  }
  return pinches;
}

}  // namespace

void MeshLimits::Check() const {
  GRASPD_CHECK_ARG(max_triangles > 0, "MeshLimits.max_triangles must be positive");
  GRASPD_CHECK_ARG(max_input_bytes > 0, "MeshLimits.max_input_bytes must be positive");
  GRASPD_CHECK_ARG(
      std::isfinite(max_extent_m) && max_extent_m > 0.0,
      "MeshLimits.max_extent_m = " + FormatNumber(max_extent_m) + " must be positive and finite");
  GRASPD_CHECK_ARG(
      std::isfinite(min_extent_m) && min_extent_m >= 0.0 && min_extent_m < max_extent_m,
      "MeshLimits.min_extent_m = " + FormatNumber(min_extent_m) + " must be in [0, max_extent_m)");
  GRASPD_CHECK_ARG(std::isfinite(weld_tolerance_m) && weld_tolerance_m >= 0.0 &&
                       weld_tolerance_m < 0.01 * max_extent_m,
                   "MeshLimits.weld_tolerance_m = " + FormatNumber(weld_tolerance_m) +
                       " must be in [0, max_extent_m / 100)");
  GRASPD_CHECK_ARG(max_triangles < (std::size_t{1} << 30),
                   "MeshLimits.max_triangles must be below 2^30 (indices are 32-bit)");
}

std::string MeshRepairReport::Summary() const {
  std::string out;
  auto join = [](const std::vector<std::string>& items) {
    std::string s;
    for (const std::string& item : items)
      s += (s.empty() ? "" : "; ") + item;
    return s;
  };
  out = repairs.empty() ? "no repairs" : "repairs: " + join(repairs);
  if (!warnings.empty()) out += "; warnings: " + join(warnings);
  return out;
}

ValidatedMesh ValidateAndRepairMesh(const TriangleMesh& raw, const MeshLimits& limits,
                                    std::string_view source) {
  limits.Check();
  const std::string name(source.empty() ? "mesh" : source);
  MeshRepairReport report;
  report.input_vertices = raw.vertices.size();
  report.input_triangles = raw.triangles.size();

  GRASPD_CHECK_ARG(!raw.triangles.empty(), name + ": the mesh has no triangles");
  GRASPD_CHECK_ARG(
      raw.triangles.size() <= limits.max_triangles,
      name + ": the mesh has " + std::to_string(raw.triangles.size()) +
          " triangles, more than max_triangles = " + std::to_string(limits.max_triangles));
  GRASPD_CHECK_ARG(raw.vertices.size() < (std::size_t{1} << 31),
                   name + ": too many vertices for 32-bit indices");

  std::vector<char> referenced(raw.vertices.size(), 0);
  for (std::size_t i = 0; i < raw.triangles.size(); ++i) {
    for (const std::int32_t v : raw.triangles[i]) {
      GRASPD_CHECK_ARG(v >= 0 && static_cast<std::size_t>(v) < raw.vertices.size(),
                       name + ": triangle " + std::to_string(i) + " refers to vertex " +
                           std::to_string(v) + " but there are " +
                           std::to_string(raw.vertices.size()) + " vertices");
      referenced[static_cast<std::size_t>(v)] = 1;
    }
  }
  Aabb box;
  for (std::size_t i = 0; i < raw.vertices.size(); ++i) {
    if (!referenced[i]) continue;
    GRASPD_CHECK_ARG(raw.vertices[i].allFinite(),
                     name + ": vertex " + std::to_string(i) + " is not finite " +
                         FormatPoint(raw.vertices[i]) +
                         "; NaN or infinite coordinates cannot be repaired");
    box.Extend(raw.vertices[i]);
  }
  const double extent = box.extent().maxCoeff();
  if (extent > limits.max_extent_m) {
    std::string hint;
    if (extent / 1000.0 <= limits.max_extent_m && extent / 1000.0 >= limits.min_extent_m) {
      hint = " (is it in millimetres? graspd reads metres)";
    }
    ThrowInvalidArgument(name + ": the mesh is " + FormatNumber(extent) +
                         " m across (largest bounding-box side), more than max_extent_m = " +
                         FormatNumber(limits.max_extent_m) + " m" + hint);
  }
  if (extent < limits.min_extent_m) {
    ThrowInvalidArgument(name + ": the mesh is only " + FormatNumber(extent) +
                         " m across (largest bounding-box side), less than min_extent_m = " +
                         FormatNumber(limits.min_extent_m) + " m");
  }

  // 1. Weld.
  const std::vector<std::int32_t> rep =
      WeldVertices(raw.vertices, referenced, limits.weld_tolerance_m, &report.welded_vertices);
  // From here on only the representatives are kept (an STL has six copies of each vertex),
  // renumbered in input order.
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::int32_t> compact(raw.vertices.size(), -1);
  for (std::size_t i = 0; i < raw.vertices.size(); ++i) {
    if (rep[i] != static_cast<std::int32_t>(i)) continue;
    compact[i] = static_cast<std::int32_t>(vertices.size());
    vertices.push_back(raw.vertices[i]);
  }
  auto index_of = [&](std::int32_t v) {
    return compact[static_cast<std::size_t>(rep[static_cast<std::size_t>(v)])];
  };
  // 2. Degenerate triangles.
  std::vector<Triangle> triangles;
  triangles.reserve(raw.triangles.size());
  for (const Triangle& t : raw.triangles) {
    const Triangle m{index_of(t[0]), index_of(t[1]), index_of(t[2])};
    if (m[0] == m[1] || m[1] == m[2] || m[2] == m[0]) {
      ++report.degenerate_triangles_removed;
      continue;
    }
    triangles.push_back(m);
  }
  // 3. Duplicates and fins.
  triangles = RemoveDuplicates(triangles, &report.duplicate_triangles_removed,
                               &report.opposite_pairs_removed);
  GRASPD_CHECK_ARG(!triangles.empty(),
                   name + ": no triangles are left after removing degenerate and duplicate ones");

  // 4. Manifold edges and consistent orientation.
  Adjacency adj = BuildAdjacency(triangles, vertices.size());
  if (adj.nonmanifold_edges > 0) {
    const auto a = static_cast<std::size_t>(adj.example_nonmanifold >> 32);
    const auto b = static_cast<std::size_t>(adj.example_nonmanifold & 0xffffffffULL);
    ThrowInvalidArgument(name + ": " + Plural(adj.nonmanifold_edges, "edge") +
                         " shared by more than two triangles (non-manifold), e.g. the edge " +
                         FormatPoint(vertices[a]) + " - " + FormatPoint(vertices[b]) + " has " +
                         std::to_string(adj.example_count) +
                         " triangles; graspd does not repair non-manifold edges");
  }
  std::vector<std::int32_t> component = OrientConsistently(
      triangles, adj, vertices, name, &report.triangles_flipped, &report.components);

  // 5. Holes.
  HoleStats holes;
  if (adj.boundary_edges > 0) {
    holes =
        FillHoles(vertices, triangles, component, adj, limits.fill_holes, limits.max_hole_edges);
    report.holes_filled = holes.filled;
    report.hole_triangles_added = holes.triangles_added;
    report.hole_area_added_m2 = holes.area_added;
    report.boundary_edges = holes.open_edges;
  }
  report.closed = report.boundary_edges == 0;
  if (!report.closed && limits.require_closed) {
    std::string why =
        limits.fill_holes
            ? "holes of up to max_hole_edges = " + std::to_string(limits.max_hole_edges) +
                  " edges are filled"
            : "hole filling is off (fill_holes = false)";
    ThrowInvalidArgument(name + ": the mesh is open: " + Plural(holes.open_edges, "boundary edge") +
                         " in " + Plural(holes.open_loops, "hole") + " (the largest has " +
                         std::to_string(holes.largest_open) + " edges); " + why +
                         "; set require_closed = false to accept an open surface (it then has "
                         "no volume or mass)");
  }

  // 6. Outward orientation of each closed component.
  {
    std::vector<double> volume(report.components, 0.0);
    std::vector<char> open(report.components, 0);
    const Eigen::Vector3d r = box.center();
    const Adjacency final_adj =
        report.closed ? Adjacency{} : BuildAdjacency(triangles, vertices.size());
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      const Eigen::Vector3d u = vertices[static_cast<std::size_t>(triangles[i][0])] - r;
      const Eigen::Vector3d v = vertices[static_cast<std::size_t>(triangles[i][1])] - r;
      const Eigen::Vector3d w = vertices[static_cast<std::size_t>(triangles[i][2])] - r;
      volume[static_cast<std::size_t>(component[i])] += u.dot(v.cross(w)) / 6.0;
      if (!report.closed) {
        for (const std::int32_t g : final_adj.neighbour[i]) {
          if (g < 0) open[static_cast<std::size_t>(component[i])] = 1;
        }
      }
    }
    std::vector<char> reverse(report.components, 0);
    for (std::size_t c = 0; c < report.components; ++c) {
      if (!open[c] && volume[c] < 0.0) {
        reverse[c] = 1;
        ++report.components_reversed;
      }
    }
    if (report.components_reversed > 0) {
      for (std::size_t i = 0; i < triangles.size(); ++i) {
        if (reverse[static_cast<std::size_t>(component[i])]) {
          std::swap(triangles[i][1], triangles[i][2]);
        }
      }
    }
  }

  // Warnings: slivers and pinch points.
  const double sliver_area = 1e-24 * box.diagonal() * box.diagonal();
  for (const Triangle& t : triangles) {
    const Eigen::Vector3d& a = vertices[static_cast<std::size_t>(t[0])];
    const double twice_area = (vertices[static_cast<std::size_t>(t[1])] - a)
                                  .cross(vertices[static_cast<std::size_t>(t[2])] - a)
                                  .norm();
    if (0.5 * twice_area <= sliver_area) ++report.zero_area_triangles;
  }
  report.pinch_vertices = CountPinchVertices(triangles, vertices.size());

  // 7. Compact the vertices.
  std::vector<std::int32_t> new_index(vertices.size(), -1);
  TriangleMesh out;
  for (Triangle& t : triangles) {
    for (std::int32_t& v : t) {
      std::int32_t& slot = new_index[static_cast<std::size_t>(v)];
      if (slot < 0) {
        slot = static_cast<std::int32_t>(out.vertices.size());
        out.vertices.push_back(vertices[static_cast<std::size_t>(v)]);
      }
      v = slot;
    }
  }
  out.triangles = std::move(triangles);
  const std::size_t used_input =
      static_cast<std::size_t>(std::count(referenced.begin(), referenced.end(), 1));
  report.unused_vertices_removed = raw.vertices.size() - used_input;
  report.output_vertices = out.vertices.size();
  report.output_triangles = out.triangles.size();

  auto add = [&](std::size_t n, const std::string& text) {
    if (n > 0) report.repairs.push_back(text);
  };
  add(report.welded_vertices, "welded " + Plural(report.welded_vertices, "vertex", "vertices") +
                                  " onto a vertex closer than weld_tolerance_m = " +
                                  FormatNumber(limits.weld_tolerance_m) + " m");
  add(report.degenerate_triangles_removed,
      "removed " + Plural(report.degenerate_triangles_removed, "degenerate triangle") +
          " (a repeated vertex)");
  add(report.duplicate_triangles_removed,
      "removed " + Plural(report.duplicate_triangles_removed, "duplicate triangle"));
  add(report.opposite_pairs_removed, "removed " + Plural(report.opposite_pairs_removed, "pair") +
                                         " of coincident opposite triangles (zero-thickness fins)");
  add(report.triangles_flipped, "flipped " + Plural(report.triangles_flipped, "triangle") +
                                    " to make the orientation consistent");
  add(report.components_reversed, "reversed " + Plural(report.components_reversed, "component") +
                                      " whose normals pointed inward");
  add(report.holes_filled, "filled " + Plural(report.holes_filled, "hole") + " with " +
                               Plural(report.hole_triangles_added, "triangle") +
                               " (the largest had " + std::to_string(holes.largest_filled) +
                               " edges; " + FormatNumber(report.hole_area_added_m2) +
                               " m^2 of surface added)");
  add(report.unused_vertices_removed,
      "dropped " + Plural(report.unused_vertices_removed, "unused vertex", "unused vertices"));
  if (report.zero_area_triangles > 0) {
    report.warnings.push_back("kept " + Plural(report.zero_area_triangles, "zero-area triangle"));
  }
  if (report.pinch_vertices > 0) {
    report.warnings.push_back("kept " +
                              Plural(report.pinch_vertices, "pinch vertex", "pinch vertices") +
                              " where separate fans of triangles touch");
  }
  if (!report.closed) {
    report.warnings.push_back(
        "the surface is open: " + Plural(report.boundary_edges, "boundary edge") +
        "; it has no volume");
  }
  if (report.components > 1) {
    report.warnings.push_back(std::to_string(report.components) + " separate components");
  }
  return {std::move(out), std::move(report)};
}

}  // namespace graspd::geometry
