// graspd/server/geometry/detail/half_edges.h: triangle sides grouped by undirected edge
// (internal).
//
// Every side k of triangle f (vertex k to vertex k+1) is a half-edge. GroupHalfEdges sorts
// them by undirected edge {min, max} with a counting sort on the smaller vertex and an
// insertion sort inside each bucket (a vertex has a handful of edges), so the cost is linear
// in the number of triangles, and the order is deterministic: by (min, max, triangle, side).
#pragma once

#include <cstdint>
#include <vector>

#include "server/geometry/mesh.h"

namespace graspd::geometry::detail {

struct HalfEdge {
  std::int32_t lo, hi;    // the undirected edge, lo < hi
  std::int32_t triangle;  // owner
  std::int32_t side;      // 0, 1, 2: from corner side to corner side + 1
};

// Half-edges in (lo, hi, triangle, side) order; equal (lo, hi) are adjacent. Sides whose two
// ends coincide are left out.
std::vector<HalfEdge> GroupHalfEdges(const std::vector<Triangle>& triangles,
                                     std::size_t vertex_count);

}  // namespace graspd::geometry::detail
