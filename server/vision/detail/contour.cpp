// graspd/server/vision/detail/contour.cpp
#include "server/vision/detail/contour.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>

namespace graspd::vision::detail {

ContourMesh::ContourMesh(geometry::TriangleMesh m) : mesh(std::move(m)) {
  std::map<std::pair<int, int>, std::size_t> index;
  face_normals.resize(mesh.triangles.size());
  face_edges.resize(mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    face_normals[f] = geometry::TriangleNormal(mesh, f);
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const int a = t[static_cast<std::size_t>(k)];
      const int b = t[static_cast<std::size_t>((k + 1) % 3)];
      const int c = t[static_cast<std::size_t>((k + 2) % 3)];
      const std::pair<int, int> key{std::min(a, b), std::max(a, b)};
      auto [it, inserted] = index.try_emplace(key, edge_vertices.size());
      face_edges[f][static_cast<std::size_t>(k)] = static_cast<int>(it->second);
      if (inserted) {
        edge_vertices.push_back({key.first, key.second});
        edge_faces.push_back({static_cast<int>(f), -1});
        edge_opposite.push_back({c, -1});
      } else {
        edge_faces[it->second][1] = static_cast<int>(f);
        edge_opposite[it->second][1] = c;
      }
    }
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d hi = -lo;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  if (!mesh.vertices.empty()) plane_origin_O = 0.5 * (lo + hi);
  for (std::size_t f = 0; f < face_normals.size(); ++f) {
    const Eigen::Vector3d& n = face_normals[f];
    plane_nx.push_back(static_cast<float>(n.x()));
    plane_ny.push_back(static_cast<float>(n.y()));
    plane_nz.push_back(static_cast<float>(n.z()));
    plane_d.push_back(static_cast<float>(n.dot(mesh.corner(f, 0) - plane_origin_O)));
  }
  edge_face0.resize(edge_faces.size());
  edge_face1.resize(edge_faces.size());
  for (std::size_t e = 0; e < edge_faces.size(); ++e) {
    edge_face0[e] = edge_faces[e][0];
    edge_face1[e] =
        edge_faces[e][1] >= 0 ? edge_faces[e][1] : static_cast<int>(face_normals.size());
  }
  vertex_edge_start.assign(mesh.vertices.size() + 1, 0);
  for (const auto& [a, b] : edge_vertices) {
    ++vertex_edge_start[static_cast<std::size_t>(a) + 1];
    ++vertex_edge_start[static_cast<std::size_t>(b) + 1];
  }
  for (std::size_t v = 1; v < vertex_edge_start.size(); ++v)
    vertex_edge_start[v] += vertex_edge_start[v - 1];
  vertex_edges.resize(2 * edge_vertices.size());
  vertex_neighbours.resize(2 * edge_vertices.size());
  std::vector<int> next(vertex_edge_start.begin(), vertex_edge_start.end() - 1);
  for (std::size_t e = 0; e < edge_vertices.size(); ++e) {
    const auto& [a, b] = edge_vertices[e];
    for (const auto& [v, other] : {std::pair{a, b}, std::pair{b, a}}) {
      const auto slot = static_cast<std::size_t>(next[static_cast<std::size_t>(v)]++);
      vertex_edges[slot] = static_cast<int>(e);
      vertex_neighbours[slot] = other;
    }
  }
  outline = OutlineCoverage(mesh);
  // Convex iff every vertex lies behind every face plane (tolerance relative to the size).
  const double tolerance = 1e-6 * (hi - lo).norm();
  convex = true;
  for (std::size_t f = 0; f < mesh.triangles.size() && convex; ++f) {
    const Eigen::Vector3d& n = face_normals[f];
    if (n.squaredNorm() == 0.0) continue;
    const double offset = n.dot(mesh.corner(f, 0));
    for (const Eigen::Vector3d& v : mesh.vertices) {
      if (n.dot(v) - offset > tolerance) {
        convex = false;
        break;
      }
    }
  }
}

namespace {

// A silhouette edge found by the face test, before sampling.
struct SilhouetteEdge {
  Eigen::Vector3d a, b;  // in O
  Eigen::Vector2d ua, ub;
  Eigen::Vector2d w;  // projection of the toward face's third vertex
  double length_px;
  int index;
};

// A set of edge indices read back in ascending order (the order of a full extraction):
// marking is one bit, reading off walks the words, cheaper than sorting many duplicates.
class AscendingEdgeSet {
 public:
  void Reset(std::size_t edges) { words_.assign((edges + 63) / 64, 0); }
  void Mark(std::size_t e) { words_[e / 64] |= std::uint64_t{1} << (e % 64); }
  template <typename Fn>
  void ForEach(Fn&& fn) const {
    for (std::size_t w = 0; w < words_.size(); ++w) {
      for (std::uint64_t bits = words_[w]; bits != 0; bits &= bits - 1)
        fn(64 * w + static_cast<std::size_t>(std::countr_zero(bits)));
    }
  }

 private:
  std::vector<std::uint64_t> words_;
};

// Which face of edge e is toward the camera when e is a silhouette edge, else -1; `toward`
// gives a face's side.
template <typename TowardFn>
int FrontFace(const ContourMesh& cm, std::size_t e, const TowardFn& toward) {
  const auto& faces_e = cm.edge_faces[e];
  const bool t0 = toward(static_cast<std::size_t>(faces_e[0]));
  if (faces_e[1] < 0) return t0 ? 0 : -1;
  if (t0 == toward(static_cast<std::size_t>(faces_e[1]))) return -1;
  return t0 ? 0 : 1;
}

// Vertex projections of one extraction, each computed once: consecutive silhouette edges
// share ends (and third vertices), so most are asked for several times.
class VertexProjections {
 public:
  VertexProjections(const ContourMesh& cm, const CameraIntrinsics& camera,
                    const Eigen::Isometry3d& X_C_O)
      : cm_(cm), camera_(camera), X_C_O_(X_C_O) {
    thread_local Cache cache;
    cache_ = &cache;
    if (cache.stamp.size() != cm.mesh.vertices.size()) {
      cache.stamp.assign(cm.mesh.vertices.size(), 0);
      cache.u.resize(cm.mesh.vertices.size());
      cache.valid.resize(cm.mesh.vertices.size());
      cache.generation = 0;
    }
    if (++cache.generation == 0) {  // wrapped: forget every stamp
      std::fill(cache.stamp.begin(), cache.stamp.end(), 0);
      cache.generation = 1;
    }
  }
  // The pixel of vertex v; false if it is not in front of the camera.
  bool Get(int v, Eigen::Vector2d& u) {
    const auto i = static_cast<std::size_t>(v);
    if (cache_->stamp[i] != cache_->generation) {
      cache_->stamp[i] = cache_->generation;
      const auto projected = camera_.Project(X_C_O_ * cm_.mesh.vertices[i]);
      cache_->valid[i] = projected.has_value();
      if (projected) cache_->u[i] = *projected;
    }
    u = cache_->u[i];
    return cache_->valid[i] != 0;
  }

 private:
  struct Cache {
    std::vector<std::uint32_t> stamp;
    std::vector<Eigen::Vector2d> u;
    std::vector<char> valid;
    std::uint32_t generation = 0;
  };
  const ContourMesh& cm_;
  const CameraIntrinsics& camera_;
  const Eigen::Isometry3d& X_C_O_;
  Cache* cache_ = nullptr;
};

// Projects silhouette edge e (front face `front`) and appends it, unless it is degenerate or
// behind the camera.
void AddSilhouetteEdge(const ContourMesh& cm, VertexProjections& projections, std::size_t e,
                       int front, std::vector<SilhouetteEdge>& edges, double& total_px) {
  const int ia = cm.edge_vertices[e][0];
  const int ib = cm.edge_vertices[e][1];
  const int iw = cm.edge_opposite[e][static_cast<std::size_t>(front)];
  Eigen::Vector2d ua, ub, uw;
  if (!projections.Get(ia, ua) || !projections.Get(ib, ub) || !projections.Get(iw, uw)) return;
  const double length = (ub - ua).norm();
  if (!(length > 1e-9)) return;
  edges.push_back({cm.mesh.vertices[static_cast<std::size_t>(ia)],
                   cm.mesh.vertices[static_cast<std::size_t>(ib)], ua, ub, uw, length,
                   static_cast<int>(e)});
  total_px += length;
}

// Samples at evenly spaced arc length along the whole contour, carried across edges, so
// short edges (fine tessellations) do not each get a sample of their own.
void SampleEdges(const std::vector<SilhouetteEdge>& edges, const CameraIntrinsics& camera,
                 const Eigen::Isometry3d& X_C_O, double spacing, std::vector<ContourSample>& out) {
  double carry = 0.5 * spacing;
  for (const SilhouetteEdge& edge : edges) {
    const Eigen::Vector2d d = (edge.ub - edge.ua) / edge.length_px;
    Eigen::Vector2d n(d.y(), -d.x());
    if (n.dot(edge.w - edge.ua) > 0.0) n = -n;
    double s = carry;
    while (s < edge.length_px) {
      const double t = s / edge.length_px;
      const Eigen::Vector3d p = edge.a + t * (edge.b - edge.a);
      // Project the 3-D point (not the 2-D interpolation) so it matches the residual's model.
      const auto u = camera.Project(X_C_O * p);
      if (u) out.push_back({edge.index, p, *u, n});
      s += spacing;
    }
    carry = s - edge.length_px;
  }
}

// Every face's side for camera centre c (plane frame): the bulk of a full scan's memory
// traffic. The entry after the last face (a boundary edge's missing face) is never toward.
void ComputeToward(const ContourMesh& cm, const Eigen::Vector3f& c,
                   std::vector<unsigned char>& toward) {
  const std::size_t faces = cm.plane_d.size();
  toward.resize(faces + 1);
  const float* nx = cm.plane_nx.data();
  const float* ny = cm.plane_ny.data();
  const float* nz = cm.plane_nz.data();
  const float* d = cm.plane_d.data();
  unsigned char* flags = toward.data();
  for (std::size_t f = 0; f < faces; ++f) {
    flags[f] = nx[f] * c.x() + ny[f] * c.y() + nz[f] * c.z() > d[f] ? 1 : 0;
  }
  flags[faces] = 0;
}

// All edges whose two faces differ, ascending, compacted without a branch per edge (which of
// them are is unpredictable).
void AllSilhouetteEdges(const ContourMesh& cm, const std::vector<unsigned char>& toward,
                        std::vector<int>& silhouette) {
  silhouette.resize(cm.edge_vertices.size());
  std::size_t count = 0;
  const int* f0 = cm.edge_face0.data();
  const int* f1 = cm.edge_face1.data();
  const unsigned char* flags = toward.data();
  for (std::size_t e = 0; e < cm.edge_vertices.size(); ++e) {
    silhouette[count] = static_cast<int>(e);
    count += flags[static_cast<std::size_t>(f0[e])] ^ flags[static_cast<std::size_t>(f1[e])];
  }
  silhouette.resize(count);
}

// The silhouette edges from the last scan's: an edge can change only if one of its faces
// changed side, so the candidates are the old silhouette plus the edges of changed faces
// (few, as the camera moves little between iterations), filtered and kept ascending. The same
// set as AllSilhouetteEdges.
void UpdateSilhouetteEdges(const ContourMesh& cm, const std::vector<unsigned char>& before,
                           const std::vector<unsigned char>& toward, std::vector<int>& silhouette) {
  thread_local AscendingEdgeSet marked;
  marked.Reset(cm.edge_vertices.size());
  for (int e : silhouette)
    marked.Mark(static_cast<std::size_t>(e));
  const std::size_t faces = cm.plane_d.size();
  const auto mark_face = [&](std::size_t f) {
    if (before[f] != toward[f]) {
      for (int e : cm.face_edges[f])
        marked.Mark(static_cast<std::size_t>(e));
    }
  };
  // Eight faces at a time: nearly all words are unchanged.
  std::size_t f = 0;
  for (; f + 8 <= faces; f += 8) {
    std::uint64_t a = 0, b = 0;
    std::memcpy(&a, before.data() + f, 8);
    std::memcpy(&b, toward.data() + f, 8);
    if (a == b) continue;
    for (std::size_t g = f; g < f + 8; ++g)
      mark_face(g);
  }
  for (; f < faces; ++f)
    mark_face(f);
  silhouette.clear();
  marked.ForEach([&](std::size_t e) {
    if (toward[static_cast<std::size_t>(cm.edge_face0[e])] !=
        toward[static_cast<std::size_t>(cm.edge_face1[e])]) {
      silhouette.push_back(static_cast<int>(e));
    }
  });
}

void UpdateSilhouette(const ContourMesh& cm, const Eigen::Vector3f& c, SilhouetteTracker& state) {
  ComputeToward(cm, c, state.scratch);
  state.toward.swap(state.scratch);  // scratch now holds the last scan's sides
  if (state.valid && state.scratch.size() == state.toward.size()) {
    UpdateSilhouetteEdges(cm, state.scratch, state.toward, state.silhouette);
  } else {
    AllSilhouetteEdges(cm, state.toward, state.silhouette);
  }
  state.valid = true;
}

}  // namespace

void ExtractContour(const ContourMesh& cm, const CameraIntrinsics& camera,
                    const Eigen::Isometry3d& X_C_O, double spacing_px, int max_points,
                    std::vector<ContourSample>& out, const std::vector<int>* candidate_edges,
                    SilhouetteTracker* tracker, double* spacing_used_px) {
  out.clear();
  if (spacing_used_px != nullptr) *spacing_used_px = 0.0;
  const Eigen::Vector3f c = cm.PlaneFrame(X_C_O.inverse().translation());
  thread_local std::vector<SilhouetteEdge> edges;
  edges.clear();
  VertexProjections projections(cm, camera, X_C_O);
  double total_px = 0.0;
  if (candidate_edges != nullptr) {
    // Few edges: test their faces directly.
    const auto toward = [&](std::size_t f) { return cm.Toward(f, c); };
    for (int e : *candidate_edges) {
      const int front = FrontFace(cm, static_cast<std::size_t>(e), toward);
      if (front >= 0)
        AddSilhouetteEdge(cm, projections, static_cast<std::size_t>(e), front, edges, total_px);
    }
  } else {
    thread_local SilhouetteTracker scratch;
    SilhouetteTracker& state = tracker != nullptr ? *tracker : scratch;
    if (tracker == nullptr) scratch.valid = false;
    UpdateSilhouette(cm, c, state);
    const int* f0 = cm.edge_face0.data();
    for (int e : state.silhouette) {
      const int front = state.toward[static_cast<std::size_t>(f0[e])] != 0 ? 0 : 1;
      AddSilhouetteEdge(cm, projections, static_cast<std::size_t>(e), front, edges, total_px);
    }
  }
  if (edges.empty()) return;
  const double spacing = std::max(spacing_px, total_px / std::max(1, max_points));
  if (spacing_used_px != nullptr) *spacing_used_px = spacing;
  SampleEdges(edges, camera, X_C_O, spacing, out);
}

void ContourNeighbourhood(const ContourMesh& cm, const std::vector<ContourSample>& samples,
                          int rings, std::vector<int>& edges) {
  // Breadth-first over the vertices from the samples' edges' ends, `rings` steps.
  thread_local std::vector<char> flagged;
  thread_local std::vector<int> vertices;
  flagged.resize(cm.mesh.vertices.size(), 0);
  vertices.clear();
  const auto flag = [&](int v) {
    if (flagged[static_cast<std::size_t>(v)] != 0) return;
    flagged[static_cast<std::size_t>(v)] = 1;
    vertices.push_back(v);
  };
  for (const ContourSample& s : samples) {
    for (int v : cm.edge_vertices[static_cast<std::size_t>(s.edge)])
      flag(v);
  }
  std::size_t ring_begin = 0;
  for (int ring = 0; ring < rings; ++ring) {
    const std::size_t ring_end = vertices.size();
    for (std::size_t k = ring_begin; k < ring_end; ++k) {
      const auto v = static_cast<std::size_t>(vertices[k]);
      for (int j = cm.vertex_edge_start[v]; j < cm.vertex_edge_start[v + 1]; ++j)
        flag(cm.vertex_neighbours[static_cast<std::size_t>(j)]);
    }
    ring_begin = ring_end;
  }
  // The edges with a flagged end, ascending.
  thread_local AscendingEdgeSet marked;
  marked.Reset(cm.edge_vertices.size());
  for (int v : vertices) {
    const auto vi = static_cast<std::size_t>(v);
    for (int j = cm.vertex_edge_start[vi]; j < cm.vertex_edge_start[vi + 1]; ++j)
      marked.Mark(static_cast<std::size_t>(cm.vertex_edges[static_cast<std::size_t>(j)]));
  }
  edges.clear();
  marked.ForEach([&](std::size_t e) { edges.push_back(static_cast<int>(e)); });
  for (int v : vertices)
    flagged[static_cast<std::size_t>(v)] = 0;  // ready for the next call
}

void KeepOuterContour(const ContourMesh& cm, const CameraIntrinsics& camera,
                      const Eigen::Isometry3d& X_C_O, std::vector<ContourSample>& samples) {
  constexpr double kOutside_px = 1.5;
  const Eigen::Isometry3d X_O_C = X_C_O.inverse();
  std::size_t kept = 0;
  for (const ContourSample& s : samples) {
    const Eigen::Vector2d q = s.u + kOutside_px * s.n;
    const PixelRay ray = RayThroughPixel(camera, X_O_C,
                                         Eigen::Vector2i(static_cast<int>(std::lround(q.x())),
                                                         static_cast<int>(std::lround(q.y()))));
    if (!cm.outline.Covers(ray)) samples[kept++] = s;
  }
  samples.resize(kept);
}

}  // namespace graspd::vision::detail
