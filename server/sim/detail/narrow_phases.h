// graspd/server/sim/detail/narrow_phases.h: the narrow phases graspd puts in place of Bullet's
// convex-convex algorithm, registered alike on every world it builds (the trials' and the
// servo's), so both see the same contacts.
//
// Internal to server/sim (includes Bullet).
#pragma once

#include "server/sim/detail/box_cylinder_collision.h"
#include "server/sim/detail/bullet.h"
#include "server/sim/detail/cylinder_cylinder_collision.h"

namespace graspd::sim::detail {

// Must outlive the dispatcher it is registered on (declare it before the dispatcher).
struct NarrowPhases {
  // A finger link or the palm's boxes against a cylinder (box_cylinder_collision.h).
  BoxCylinderCollisionAlgorithm::CreateFunc box_cylinder{/*with_patches=*/true};
  // The palm's round base against a cylinder, its cap on the object's side a line contact
  // (cylinder_cylinder_collision.h).
  CylinderCylinderCollisionAlgorithm::CreateFunc cylinder_cylinder{/*with_patches=*/true};

  void RegisterOn(btCollisionDispatcher* dispatcher) {
    BoxCylinderCollisionAlgorithm::Register(dispatcher, &box_cylinder);
    CylinderCylinderCollisionAlgorithm::Register(dispatcher, &cylinder_cylinder);
  }
};

}  // namespace graspd::sim::detail
