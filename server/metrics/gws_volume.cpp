// graspd/server/metrics/gws_volume.cpp: the 6-volume of W1.
#include "server/metrics/gws_volume.h"

namespace graspd::metrics {

double GraspWrenchSpaceVolume(const WrenchSpace& wrenches, ConvexHull6& hull) {
  // Below affine rank 6 the hull is flat; qhull would only report it as singular input.
  if (wrenches.affine_rank() < 6) return 0.0;
  const HullSummary summary = hull.Compute(wrenches.wrenches(), /*want_volume=*/true);
  return summary.full_dimensional ? summary.volume : 0.0;
}

double GraspWrenchSpaceVolume(const WrenchSpace& wrenches) {
  if (wrenches.affine_rank() < 6) return 0.0;
  ConvexHull6 hull;
  return GraspWrenchSpaceVolume(wrenches, hull);
}

}  // namespace graspd::metrics
