// graspd/server/geometry/mesh_simplify.h: vertex-clustering simplification of triangle meshes.
//
// What. Rossignac-Borrel clustering: space is cut into cubic cells of side h; all vertices in
// a cell merge into one at their mean; triangles whose corners land in fewer than three cells
// vanish, and repeated triangles are kept once. It is fast (one hash per vertex) and stays
// within about h of the input surface (a vertex moves at most one cell diagonal, sqrt(3) h),
// but the result may be non-manifold or open where a thin part collapses. graspd therefore
// uses it only where an approximation is wanted (planning meshes, collision shapes, previews)
// and never for mass properties, which come from the full mesh.
// Deterministic: representatives are numbered in vertex order. Units: metres.
#pragma once

#include <cstddef>

#include "server/geometry/mesh.h"

namespace graspd::geometry {

// @throws std::invalid_argument if cell_size_m is not positive and finite.
TriangleMesh SimplifyByVertexClustering(const TriangleMesh& mesh, double cell_size_m);

struct SimplifiedMesh {
  TriangleMesh mesh;
  double cell_size_m = 0.0;  // 0 when the input was already within budget (returned as is)
};

// The finest clustering with at most max_triangles triangles, found by a geometric search on
// the cell size (at most 24 clusterings). A mesh already within budget is returned unchanged.
// @throws std::invalid_argument if max_triangles < 4.
SimplifiedMesh SimplifyToTriangleBudget(const TriangleMesh& mesh, std::size_t max_triangles);

}  // namespace graspd::geometry
