// graspd/plugins/common/normal_hash.h: unit normals bucketed on a grid, to find the normals
// near a given direction without a scan (three_point's "which point has normal -(n1 + n2)").
//
// What. The cube [-1, 1]^3 is cut into cells of edge `cell_size`; normal i goes into the cell
// that contains it. ForEachNear(target, radius) visits every normal within chord distance
// `radius` of `target` (|n_i - target| <= radius) by scanning the cells the ball touches, so
// a query costs the few cells around the unit sphere there, not the whole set. Cells are
// stored compactly (counting sort), built once, then read-only (thread-safe to query).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace graspd::styles {

class NormalHash {
 public:
  // @param cell_size in (0, 2]; clamped to at least kMinCellSize so the grid stays small.
  NormalHash(const std::vector<Eigen::Vector3d>& normals, double cell_size);

  template <typename Visit>
  void ForEachNear(const Eigen::Vector3d& target, double radius, Visit&& visit) const {
    const double r2 = radius * radius;
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = CellOf(target[a] - radius);
      hi[a] = CellOf(target[a] + radius);
    }
    for (int x = lo[0]; x <= hi[0]; ++x) {
      for (int y = lo[1]; y <= hi[1]; ++y) {
        for (int z = lo[2]; z <= hi[2]; ++z) {
          const int cell = (x * cells_ + y) * cells_ + z;
          for (int k = start_[cell]; k < start_[cell + 1]; ++k) {
            const int i = order_[k];
            if ((normals_[i] - target).squaredNorm() <= r2) visit(i);
          }
        }
      }
    }
  }

  static constexpr double kMinCellSize = 0.04;

 private:
  int CellOf(double v) const {
    return std::clamp(static_cast<int>(std::floor((v + 1.0) / cell_size_)), 0, cells_ - 1);
  }

  std::vector<Eigen::Vector3d> normals_;
  double cell_size_ = 0.1;
  int cells_ = 1;
  std::vector<int> start_;  // cells_^3 + 1 offsets into order_
  std::vector<int> order_;  // normal indices grouped by cell
};

}  // namespace graspd::styles
