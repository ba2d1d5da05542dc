// graspd/server/metrics/contact.h: a point contact on an object, the input of every metric.
//
// What. A Contact is where a fingertip touches the object: the contact point C and the inward
// unit normal n there (pointing into the object, the direction a frictionless fingertip
// pushes). Friction belongs to the pair of materials and lives in FrictionCone
// (friction_cone.h); the point about which torques are taken lives in TorqueReference
// (torque_reference.h).
//
// Frames and units (server/common/frames.h). Everything is in the object frame O: p_OC is C
// measured from O's origin and expressed in O, in metres; n_O is a dimensionless unit vector
// expressed in O.
//
// Invariants, checked by ValidateContacts (every metric calls it first, so bad input is a
// std::invalid_argument naming the field, never a NaN result): every component finite and
// |n_O| = 1 within kUnitNormalTolerance. Normals are not silently renormalised: a normal that
// is not unit usually means the caller mixed up outward and unnormalised gradients.
#pragma once

#include <Eigen/Core>
#include <span>

namespace graspd::metrics {

// How far |n_O| may be from 1; loose enough for normals computed in float or from meshes.
inline constexpr double kUnitNormalTolerance = 1e-6;

// Contacts per grasp accepted by the metrics; bounds the cost of the wrench-space hulls.
inline constexpr int kMaxContacts = 64;

struct Contact {
  Eigen::Vector3d p_OC = Eigen::Vector3d::Zero();  // contact point C in O, m
  Eigen::Vector3d n_O = Eigen::Vector3d::UnitZ();  // inward unit normal at C, in O
};

// @throws std::invalid_argument naming the first bad field, e.g. "contacts[1].n_O.y", when a
//   component is not finite, a normal is not unit, or there are more than kMaxContacts.
void ValidateContacts(std::span<const Contact> contacts);

}  // namespace graspd::metrics
