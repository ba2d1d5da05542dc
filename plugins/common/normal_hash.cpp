// graspd/plugins/common/normal_hash.cpp: NormalHash construction.
#include "plugins/common/normal_hash.h"

namespace graspd::styles {

NormalHash::NormalHash(const std::vector<Eigen::Vector3d>& normals, double cell_size)
    : normals_(normals) {
  cell_size_ = std::clamp(cell_size, kMinCellSize, 2.0);
  cells_ = std::max(1, static_cast<int>(std::ceil(2.0 / cell_size_)));
  const int total = cells_ * cells_ * cells_;
  std::vector<int> cell_of(normals_.size());
  start_.assign(total + 1, 0);
  for (std::size_t i = 0; i < normals_.size(); ++i) {
    const Eigen::Vector3d& n = normals_[i];
    cell_of[i] = (CellOf(n.x()) * cells_ + CellOf(n.y())) * cells_ + CellOf(n.z());
    ++start_[cell_of[i] + 1];
  }
  for (int c = 0; c < total; ++c)
    start_[c + 1] += start_[c];
  order_.resize(normals_.size());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < normals_.size(); ++i)
    order_[fill[cell_of[i]]++] = static_cast<int>(i);
}

}  // namespace graspd::styles
