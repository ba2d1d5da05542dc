// graspd/server/vision/detail/rasterizer.cpp: edge-function rasterization with a 1/z buffer.
#include "server/vision/detail/rasterizer.h"

#include <algorithm>
#include <cmath>

namespace graspd::vision::detail {

void LabelGrid::Reset(int w, int h) {
  width = w;
  height = h;
  label.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  inverse_depth.assign(label.size(), 0.0f);
}

void RasterizeMesh(const geometry::TriangleMesh& mesh,
                   const std::vector<Eigen::Vector3d>& vertices_C, const CameraIntrinsics& camera,
                   const GridMapping& mapping, std::uint8_t label, LabelGrid& grid, double near_m) {
  std::vector<Eigen::Vector2d> g(vertices_C.size());
  std::vector<double> w(vertices_C.size());
  for (std::size_t i = 0; i < vertices_C.size(); ++i) {
    const Eigen::Vector3d& p = vertices_C[i];
    if (p.z() <= near_m) {
      w[i] = 0.0;
      continue;
    }
    g[i] = mapping.scale * camera.DistortNormalised(p.head<2>() / p.z()) + mapping.offset;
    w[i] = 1.0 / p.z();
  }
  for (const auto& t : mesh.triangles) {
    const auto ia = static_cast<std::size_t>(t[0]);
    const auto ib = static_cast<std::size_t>(t[1]);
    const auto ic = static_cast<std::size_t>(t[2]);
    if (w[ia] == 0.0 || w[ib] == 0.0 || w[ic] == 0.0) continue;
    const Eigen::Vector2d& a = g[ia];
    Eigen::Vector2d b = g[ib];
    Eigen::Vector2d c = g[ic];
    double wb = w[ib];
    double wc = w[ic];
    double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    if (area == 0.0 || !std::isfinite(area)) continue;
    if (area < 0.0) {  // make the winding counter-clockwise in grid coordinates
      std::swap(b, c);
      std::swap(wb, wc);
      area = -area;
    }
    const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({a.x(), b.x(), c.x()}))));
    const int x1 =
        std::min(grid.width - 1, static_cast<int>(std::floor(std::max({a.x(), b.x(), c.x()}))));
    const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({a.y(), b.y(), c.y()}))));
    const int y1 =
        std::min(grid.height - 1, static_cast<int>(std::floor(std::max({a.y(), b.y(), c.y()}))));
    if (x0 > x1 || y0 > y1) continue;
    const double inv_area = 1.0 / area;
    // Edge functions e_k(x, y) = A_k x + B_k y + C_k, >= 0 inside; stepped along each row.
    const auto edge = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
      return Eigen::Vector3d(-(q.y() - p.y()), q.x() - p.x(),
                             (q.y() - p.y()) * p.x() - (q.x() - p.x()) * p.y());
    };
    const Eigen::Vector3d ea = edge(b, c);  // weight of a
    const Eigen::Vector3d eb = edge(c, a);
    const Eigen::Vector3d ec = edge(a, b);
    const double wa = w[ia];
    for (int y = y0; y <= y1; ++y) {
      double fa = ea[0] * x0 + ea[1] * y + ea[2];
      double fb = eb[0] * x0 + eb[1] * y + eb[2];
      double fc = ec[0] * x0 + ec[1] * y + ec[2];
      const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(grid.width);
      for (int x = x0; x <= x1; ++x, fa += ea[0], fb += eb[0], fc += ec[0]) {
        if (fa < 0.0 || fb < 0.0 || fc < 0.0) continue;
        const float depth = static_cast<float>((fa * wa + fb * wb + fc * wc) * inv_area);
        const std::size_t k = row + static_cast<std::size_t>(x);
        if (depth > grid.inverse_depth[k]) {
          grid.inverse_depth[k] = depth;
          grid.label[k] = label;
        }
      }
    }
  }
}

}  // namespace graspd::vision::detail
