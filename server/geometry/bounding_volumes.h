// graspd/server/geometry/bounding_volumes.h: bounding boxes and spheres of point sets.
//
// What. ComputeAabb is exact for the points given. ComputeBoundingSphere returns a sphere that
// contains every point (checked, so the guarantee survives round-off) and is close to the
// smallest one: the best of (a) the box-centred sphere, (b) Ritter's two-pass sphere and
// (c) a Badoiu-Clarkson iteration (centre steps towards the farthest point with step 1/(k+1),
// which converges to the minimal centre; 100 steps). On spheres and boxes it is within 0.5 %
// of the minimum (tests/geometry/bounding_volumes_test.cpp); in general within a few %.
// Deterministic: no random order.
// Units: metres, any frame (the points' own).
#pragma once

#include <Eigen/Core>
#include <span>

#include "server/geometry/geometry_types.h"

namespace graspd::geometry {

Aabb ComputeAabb(std::span<const Eigen::Vector3d> points);

// Radius 0 at the origin for an empty set.
BoundingSphere ComputeBoundingSphere(std::span<const Eigen::Vector3d> points);

}  // namespace graspd::geometry
