// graspd/server/geometry/mesh_validation.h: checks and repairs that turn a raw triangle mesh
// (from a file or a client) into one graspd can compute with.
//
// What. ValidateAndRepairMesh either returns a closed, edge-manifold, consistently and
// outward-oriented mesh with a report of every repair it made, or throws
// std::invalid_argument with a message naming the mesh, the problem and the limit.
//
// Errors (never repaired): no triangles; more than max_triangles; an index out of range; a
// NaN or infinite vertex; a bounding box larger than max_extent_m or smaller than
// min_extent_m (with a units hint); an edge shared by more than two triangles; a
// non-orientable surface; an open surface when require_closed is set and its holes are too
// large to fill (or filling is off).
//
// Repairs (in this order, each counted in the report):
//  1. weld vertices closer than weld_tolerance_m (STL stores every corner separately);
//  2. drop degenerate triangles (a vertex repeated after welding);
//  3. drop duplicate triangles (same three vertices, same orientation) and remove
//     coincident pairs of opposite orientation (zero-thickness fins, as in some YCB scans);
//  4. flip triangles so every edge is traversed once each way (consistent orientation);
//  5. fill holes of at most max_hole_edges boundary edges by greedy ear clipping, shortest
//     new edge first (which zips scan cracks shut across their width and fans convex holes;
//     ears whose new edge exists already are skipped, and a fan around the loop's centroid
//     finishes a loop with no valid ear); the added area is reported;
//  6. reverse each closed connected component whose signed volume is negative, so normals
//     point outward (a hollow solid given as two nested shells is therefore filled in);
//  7. drop vertices no triangle uses.
// Reported but kept: zero-area triangles with three distinct vertices (they add nothing to
// areas or volumes) and pinch vertices where two fans touch (volumes stay exact).
// Not checked: self-intersections.
//
// Units: metres. The report's counts refer to the input's triangles and vertices.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "server/geometry/mesh.h"

namespace graspd::geometry {

struct MeshLimits {
  std::size_t max_input_bytes = std::size_t{512} << 20;  // file or message size
  std::size_t max_triangles = 5'000'000;
  double max_extent_m = 5.0;   // largest bounding-box side allowed
  double min_extent_m = 1e-3;  // the largest side must be at least this
  double weld_tolerance_m = 1e-7;
  bool fill_holes = true;
  std::size_t max_hole_edges = 256;
  bool require_closed = true;

  // @throws std::invalid_argument naming the field if a limit is itself unusable.
  void Check() const;
};

struct MeshRepairReport {
  std::size_t input_vertices = 0;
  std::size_t input_triangles = 0;
  std::size_t output_vertices = 0;
  std::size_t output_triangles = 0;
  std::size_t welded_vertices = 0;
  std::size_t degenerate_triangles_removed = 0;
  std::size_t duplicate_triangles_removed = 0;
  std::size_t opposite_pairs_removed = 0;
  std::size_t triangles_flipped = 0;
  std::size_t components_reversed = 0;
  std::size_t holes_filled = 0;
  std::size_t hole_triangles_added = 0;
  double hole_area_added_m2 = 0.0;
  std::size_t unused_vertices_removed = 0;
  std::size_t zero_area_triangles = 0;
  std::size_t pinch_vertices = 0;
  std::size_t boundary_edges = 0;  // left open
  std::size_t components = 0;
  bool closed = false;
  std::vector<std::string> repairs;   // one sentence per repair made
  std::vector<std::string> warnings;  // kept oddities

  bool repaired() const { return !repairs.empty(); }
  // "repairs: ...; warnings: ..." or "no repairs".
  std::string Summary() const;
};

struct ValidatedMesh {
  TriangleMesh mesh;
  MeshRepairReport report;
};

// `source` names the mesh in messages (a file name, "upload 3f2a...", ...).
// @throws std::invalid_argument as listed above; the message starts with `source`.
ValidatedMesh ValidateAndRepairMesh(const TriangleMesh& raw, const MeshLimits& limits,
                                    std::string_view source = "mesh");

}  // namespace graspd::geometry
