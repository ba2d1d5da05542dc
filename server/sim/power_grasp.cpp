// graspd/server/sim/power_grasp.cpp: the centred power grasp stand-in.
#include "server/sim/power_grasp.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspd::sim {

GraspPose CentredPowerGrasp(const HandArticulation& hand, const geometry::ObjectModel& object,
                            const PowerGraspOptions& options) {
  const Eigen::Vector3d c = object.reference_centre();
  const Eigen::Matrix3d axes = object.principal_axes().R_OP;
  const std::vector<Eigen::Vector3d>& vertices = object.planning_mesh().vertices;

  // Extent of the object along each principal axis, from its surface vertices.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Eigen::Vector3d& v : vertices) {
    const Eigen::Vector3d a = axes.transpose() * (v - c);
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(a);
  }
  const Eigen::Vector3d extent = hi - lo;

  Eigen::Vector3d x = axes.col(0);
  Eigen::Vector3d z;
  if (options.approach_O) {
    z = options.approach_O->normalized();
    for (int k = 0; k < 3; ++k) {  // the longest axis not nearly along the approach
      if (std::abs(axes.col(k).dot(z)) < 0.9) {
        x = (axes.col(k) - axes.col(k).dot(z) * z).normalized();
        break;
      }
    }
  } else {
    const int narrow = extent(1) <= extent(2) ? 1 : 2;
    z = x.cross(axes.col(narrow)).normalized();
  }

  double below = 0.0;  // how far the surface reaches from the centre towards the palm
  for (const Eigen::Vector3d& v : vertices)
    below = std::max(below, (c - v).dot(z));

  Eigen::Matrix3d R_OH;
  R_OH.col(0) = x;
  R_OH.col(1) = z.cross(x);
  R_OH.col(2) = z;
  const Eigen::Vector3d p_OH = c - (below + options.clearance_m + hand.palm_surface_z()) * z;

  GraspPose grasp;
  grasp.M_OH = cga::Motor::FromRotationTranslation(R_OH, p_OH);
  const double largest = extent.maxCoeff(), smallest = extent.minCoeff();
  grasp.spread_rad = largest <= options.round_aspect * smallest ? options.round_spread_rad : 0.0;
  return grasp;
}

}  // namespace graspd::sim
