// graspd/server/vision/detail/contour.h: the projected silhouette contour of a mesh, sampled
// as 3-D model points with their 2-D outward normals (step 1 of pose_estimator.h).
//
// A silhouette edge has one adjacent face toward the camera centre c and one away
// (n_f . (c - v_f) > 0 is "toward"); a boundary edge of an open mesh counts when its face is
// toward. For a convex closed mesh these edges are exactly the outline of the projection; for
// other meshes the caller filters samples that are not on the outer boundary (OuterFilter).
// The outward normal points away from the projection of the toward face's third vertex.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "server/geometry/mesh.h"
#include "server/vision/stereo_calibration.h"

namespace graspd::vision::detail {

// A mesh prepared once: its edges with their faces, face planes, and whether it is convex.
struct ContourMesh {
  geometry::TriangleMesh mesh;
  std::vector<std::array<int, 2>> edge_vertices;
  std::vector<std::array<int, 2>> edge_faces;  // second -1 for a boundary edge
  std::vector<int> edge_third_vertex;          // of edge_faces[0], then of [1] below
  std::vector<std::array<int, 2>> edge_opposite;
  std::vector<Eigen::Vector3d> face_normals;
  bool convex = false;

  explicit ContourMesh(geometry::TriangleMesh m);
};

struct ContourSample {
  int edge = -1;        // index into ContourMesh::edge_vertices
  Eigen::Vector3d p_O;  // on the model, frame O, metres
  Eigen::Vector2d u;    // its projection, pixels
  Eigen::Vector2d n;    // outward unit normal of the projected contour
};

// Samples of the contour of `mesh` at pose X_C_O seen by `camera`, spaced about spacing_px
// (wider if that would exceed max_points). Samples behind the camera are skipped. With
// `allowed_vertices` (one flag per mesh vertex) only edges with a flagged end are sampled.
void ExtractContour(const ContourMesh& mesh, const CameraIntrinsics& camera,
                    const Eigen::Isometry3d& X_C_O, double spacing_px, int max_points,
                    std::vector<ContourSample>& out,
                    const std::vector<char>* allowed_vertices = nullptr);

// Flags the vertices within `rings` edges of the samples' edges: the region where the outer
// contour can be while the pose moves a little, so later iterations may skip KeepOuterContour.
void FlagContourNeighbourhood(const ContourMesh& mesh, const std::vector<ContourSample>& samples,
                              int rings, std::vector<char>& flags);

// Keeps only the samples on the outer boundary of the projected model: the point 1.5 px
// outside along n must not be covered by the model (rasterized at the camera's resolution
// around the samples). For non-convex meshes, whose silhouette edges include folds inside
// the outline and edges hidden behind other parts.
void KeepOuterContour(const ContourMesh& mesh, const CameraIntrinsics& camera,
                      const Eigen::Isometry3d& X_C_O, std::vector<ContourSample>& samples);

}  // namespace graspd::vision::detail
