#include "server/geometry/detail/half_edges.h"

#include <algorithm>
#include <cstddef>

namespace graspd::geometry::detail {

std::vector<HalfEdge> GroupHalfEdges(const std::vector<Triangle>& triangles,
                                     std::size_t vertex_count) {
  std::vector<std::int32_t> start(vertex_count + 1, 0);
  for (const Triangle& t : triangles) {
    for (std::size_t k = 0; k < 3; ++k) {
      const std::int32_t a = t[k], b = t[(k + 1) % 3];
      if (a != b) ++start[static_cast<std::size_t>(std::min(a, b)) + 1];
    }
  }
  for (std::size_t v = 0; v < vertex_count; ++v)
    start[v + 1] += start[v];
  std::vector<HalfEdge> out(static_cast<std::size_t>(start[vertex_count]));
  std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    for (std::size_t k = 0; k < 3; ++k) {
      const std::int32_t a = triangles[f][k], b = triangles[f][(k + 1) % 3];
      if (a == b) continue;
      const std::int32_t lo = std::min(a, b);
      out[static_cast<std::size_t>(fill[static_cast<std::size_t>(lo)]++)] = {
          lo, std::max(a, b), static_cast<std::int32_t>(f), static_cast<std::int32_t>(k)};
    }
  }
  // Within a bucket the triangles already ascend (filled in triangle order); order by hi
  // with an insertion sort (stable, and buckets hold a handful of entries).
  for (std::size_t v = 0; v < vertex_count; ++v) {
    const auto begin = static_cast<std::size_t>(start[v]),
               end = static_cast<std::size_t>(start[v + 1]);
    for (std::size_t i = begin + 1; i < end; ++i) {
      const HalfEdge item = out[i];
      std::size_t j = i;
      while (j > begin && out[j - 1].hi > item.hi) {
        out[j] = out[j - 1];
        --j;
      }
      out[j] = item;
    }
  }
  return out;
}

}  // namespace graspd::geometry::detail
