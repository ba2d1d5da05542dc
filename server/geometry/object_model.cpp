#include "server/geometry/object_model.h"

#include <cmath>

#include "server/common/check.h"
#include "server/geometry/detail/text.h"

namespace graspd::geometry {

ObjectModel::ObjectModel(ObjectKind kind, std::string name, ObjectSummary summary)
    : kind_(kind), name_(std::move(name)), summary_(std::move(summary)) {
  if (summary_.solid) {
    axes_ =
        ComputePrincipalAxes(CentralInertiaPerDensity(*summary_.solid), summary_.solid->centroid());
  } else if (summary_.surface.measure > 0.0) {
    axes_ = ComputePrincipalAxes(CentralInertiaPerDensity(summary_.surface),
                                 summary_.surface.centroid());
  } else {
    axes_.p_OP = summary_.paper_centre;  // a particle: identity axes at the point
  }
}

ObjectModel::~ObjectModel() = default;

Eigen::Vector3d ObjectModel::centre_of_mass() const {
  GRASPD_CHECK_ARG(summary_.solid.has_value(),
                   "object \"" + name_ + "\" is an open surface: it has no centre of mass");
  return summary_.solid->centroid();
}

Eigen::Vector3d ObjectModel::reference_centre() const {
  if (summary_.solid) return summary_.solid->centroid();
  if (summary_.surface.measure > 0.0) return summary_.surface.centroid();
  return summary_.paper_centre;
}

MassProperties ObjectModel::MassFromDensity(double density_kg_m3) const {
  GRASPD_CHECK_ARG(summary_.solid.has_value(),
                   "object \"" + name_ + "\" is an open surface: it has no volume or mass");
  return geometry::MassFromDensity(*summary_.solid, density_kg_m3);
}

MassProperties ObjectModel::MassFromTotalMass(double mass_kg) const {
  GRASPD_CHECK_ARG(summary_.solid.has_value(),
                   "object \"" + name_ + "\" is an open surface: it has no volume or mass");
  return geometry::MassFromTotalMass(*summary_.solid, mass_kg);
}

void ObjectModel::CheckSamplingOptions(const SamplingOptions& options) {
  GRASPD_CHECK_ARG(options.count >= 1 && options.count <= SamplingOptions::kMaxSamples,
                   "SamplingOptions.count = " + std::to_string(options.count) + " must be in [1, " +
                       std::to_string(SamplingOptions::kMaxSamples) + "]");
}

void ObjectModel::CheckRay(const Ray& ray) {
  GRASPD_CHECK_ARG(ray.p_OR.allFinite() && ray.d_O.allFinite() && !std::isnan(ray.max_distance_m),
                   "ray: origin and direction must be finite");
  GRASPD_CHECK_ARG(std::abs(ray.d_O.norm() - 1.0) <= 1e-9,
                   "ray: the direction " + detail::FormatPoint(ray.d_O) + " must be a unit vector");
  GRASPD_CHECK_ARG(ray.max_distance_m >= 0.0, "ray: max_distance_m must not be negative");
}

}  // namespace graspd::geometry
