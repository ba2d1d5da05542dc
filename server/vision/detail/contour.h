// graspd/server/vision/detail/contour.h: the projected silhouette contour of a mesh, sampled
// as 3-D model points with their 2-D outward normals (step 1 of pose_estimator.h).
//
// A silhouette edge has one adjacent face toward the camera centre c and one away
// (n_f . c > n_f . v_f is "toward"); a boundary edge of an open mesh counts when its face is
// toward. For a convex closed mesh these edges are exactly the outline of the projection; for
// other meshes the caller keeps only the samples on the outer boundary (KeepOuterContour).
// The outward normal points away from the projection of the toward face's third vertex.
//
// Cost. A full extraction tests every face (single-precision planes in flat arrays, a
// vectorised loop); the edges are tested all (compacted without a branch per edge) only on a
// camera's first scan: later scans with its SilhouetteTracker re-examine just the last
// silhouette and the edges of faces that changed side, the same set. Only silhouette edges
// are projected, each vertex once. While tracking, the outer contour moves little between
// iterations, so ContourNeighbourhood lists the edges within a few rings of the last outer
// contour and ExtractContour can test just those. The outer test casts one ray per sample
// against OutlineCoverage (outline_coverage.h) instead of rasterizing the mesh.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "server/geometry/mesh.h"
#include "server/vision/detail/outline_coverage.h"
#include "server/vision/stereo_calibration.h"

namespace graspd::vision::detail {

// A mesh prepared once: its edges with their faces, face planes, vertex-to-edge adjacency,
// whether it is convex, and the ray-cast tree of the outer-contour test.
struct ContourMesh {
  geometry::TriangleMesh mesh;
  std::vector<std::array<int, 2>> edge_vertices;
  std::vector<std::array<int, 2>> edge_faces;  // second -1 for a boundary edge
  std::vector<std::array<int, 2>> edge_opposite;
  std::vector<std::array<int, 3>> face_edges;  // the edges of each face
  std::vector<Eigen::Vector3d> face_normals;
  // Face f is toward a camera at c when plane_n{x,y,z}[f] . (c - plane_origin_O) >
  // plane_d[f]. Single precision about the mesh's centre (errors ~1e-7 of the mesh size, so
  // only faces within that of edge-on can flip) in flat arrays, so a full scan reads half the
  // memory and vectorises.
  Eigen::Vector3d plane_origin_O = Eigen::Vector3d::Zero();
  std::vector<float> plane_nx, plane_ny, plane_nz, plane_d;
  // edge_faces as flat arrays, a boundary edge's missing face as face count (never toward).
  std::vector<int> edge_face0, edge_face1;
  std::vector<int> vertex_edge_start;  // CSR: edges of vertex v are
  std::vector<int> vertex_edges;       // vertex_edges[start[v] .. start[v + 1])
  std::vector<int> vertex_neighbours;  // the other end of each of those edges
  bool convex = false;
  OutlineCoverage outline;

  explicit ContourMesh(geometry::TriangleMesh m);
  // The camera centre in the frame of the plane arrays.
  Eigen::Vector3f PlaneFrame(const Eigen::Vector3d& c_O) const {
    return (c_O - plane_origin_O).cast<float>();
  }
  bool Toward(std::size_t face, const Eigen::Vector3f& c) const {
    return plane_nx[face] * c.x() + plane_ny[face] * c.y() + plane_nz[face] * c.z() > plane_d[face];
  }
};

struct ContourSample {
  int edge = -1;        // index into ContourMesh::edge_vertices
  Eigen::Vector3d p_O;  // on the model, frame O, metres
  Eigen::Vector2d u;    // its projection, pixels
  Eigen::Vector2d n;    // outward unit normal of the projected contour
};

// The face sides and silhouette edges of the last full extraction for one camera, so the
// next one only re-examines the edges of faces that changed side (the same result).
struct SilhouetteTracker {
  std::vector<unsigned char> toward;   // per face, plus a never-toward entry
  std::vector<unsigned char> scratch;  // the sides before the last scan
  std::vector<int> silhouette;         // edges, ascending
  bool valid = false;                  // false: the next scan tests every edge
};

// Samples of the contour of `mesh` at pose X_C_O seen by `camera`, spaced about spacing_px
// (wider if that would exceed max_points). Samples behind the camera are skipped. With
// `candidate_edges` (ascending edge indices) only those edges are tested and sampled, in the
// same order and with the same spacing as a full extraction restricted to them. Without
// them, a `tracker` (one per camera, for one mesh) carries the full scan's state from call to
// call. `spacing_used_px`, if given, receives the spacing the samples got (0 if none).
void ExtractContour(const ContourMesh& mesh, const CameraIntrinsics& camera,
                    const Eigen::Isometry3d& X_C_O, double spacing_px, int max_points,
                    std::vector<ContourSample>& out,
                    const std::vector<int>* candidate_edges = nullptr,
                    SilhouetteTracker* tracker = nullptr, double* spacing_used_px = nullptr);

// The edges with an end within `rings` edges of the samples' edges, ascending: the region
// where the outer contour can be while the pose moves a little, so later iterations may test
// only these and skip KeepOuterContour.
void ContourNeighbourhood(const ContourMesh& mesh, const std::vector<ContourSample>& samples,
                          int rings, std::vector<int>& edges);

// Keeps only the samples on the outer boundary of the projected model: the pixel nearest to
// the point 1.5 px outside along n must not be covered by the model (OutlineCoverage, the
// same rule as rasterizing it at the camera's resolution). For non-convex meshes, whose
// silhouette edges include folds inside the outline and edges hidden behind other parts.
void KeepOuterContour(const ContourMesh& mesh, const CameraIntrinsics& camera,
                      const Eigen::Isometry3d& X_C_O, std::vector<ContourSample>& samples);

}  // namespace graspd::vision::detail
