// graspd/server/metrics/torque_reference.h: the point torques are taken about and the length
// that turns torques into forces, so that 6-D wrenches have one unit.
//
// Math. A force f at C has the moment m = (p_OC - p_OR) x f about the reference point R; the
// metrics use the scaled wrench w = [f; m / rho], whose six components all have the unit of
// force. Without the scale, the wrench-space hulls, epsilon and the grasp-matrix singular
// values would change with the unit of length.
//
// The scale rho. Use the object's own length (graspd's plugins pass the radius of the
// object's bounding sphere about R) so that scores of different grasps of one object are
// comparable. When length_m is not given, rho defaults to max_i |p_OC_i - p_OR|, the radius of
// the smallest R-centred sphere through the contacts; for contacts on a sphere about its
// centre that equals the sphere's radius, but it depends on the contacts themselves, so
// compare defaulted scores only for grasps with the same contact distances. If that maximum is
// 0 (no contacts, or all at R) rho is 1 m.
//
// Frames and units: p_OR is R measured from O's origin, in O, metres; length_m in metres.
// Invariants (ValidateTorqueReference): p_OR finite; length_m, if given, finite and > 0.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>

#include "server/metrics/contact.h"

namespace graspd::metrics {

struct TorqueReference {
  // R, e.g. the object's centre of mass or the paper's Cm (eq. 45), in O, m.
  Eigen::Vector3d p_OR = Eigen::Vector3d::Zero();
  // rho, m; std::nullopt selects the default above.
  std::optional<double> length_m;
};

// @throws std::invalid_argument naming "torque.p_OR" or "torque.length_m".
void ValidateTorqueReference(const TorqueReference& torque);

// rho as documented above (the given length, else the default). Assumes validated input.
double ResolveTorqueLength(std::span<const Contact> contacts, const TorqueReference& torque);

}  // namespace graspd::metrics
