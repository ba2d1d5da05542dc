// graspd/server/sim/detail/narrow_phase_algorithm.h: the Bullet collision algorithm that every
// one of graspd's narrow phases (box_cylinder_collision.h, cylinder_cylinder_collision.h) is,
// parameterised by its pair of shapes.
//
// Why one template: the pairs differ only in their closest points and their line patches; what
// an algorithm does with them (the manifold it owns or is handed, the warm-started separating
// axis, the switch between an exact contact, nothing and Bullet's GJK + EPA, a patch replacing
// the manifold's points) must be the same for every pair, so it is written once here.
//
// Internal to server/sim (includes Bullet).
#pragma once

#include "server/sim/detail/bullet.h"
#include "server/sim/detail/narrow_phase_manifold.h"

namespace graspd::sim::detail {

// The closest points of a pair's two shapes (first, second) with their margins, as Bullet's
// convex-convex algorithm reports them (the surfaces are the cores grown by the margins).
struct NarrowPhaseClosest {
  enum class Status {
    kContact,  // the fields below hold
    kBeyond,   // the surfaces are farther apart than max_distance (fields unset)
    kOverlap,  // the cores overlap or the run degenerated: ask Bullet's GJK + EPA
  };
  Status status = Status::kOverlap;
  btVector3 normal_W;    // unit, from the first shape towards the second
  btVector3 on_first_W;  // on the first shape's surface (margin included)
  double distance = 0;   // between the surfaces; < 0 when they overlap within the margins
  int iterations = 0;    // GJK support queries
};

// What NarrowPhaseAlgorithm<Pair> asks of Pair, for a pair of shapes First and Second (First
// may be Second):
//   using First, Second;             the shape classes
//   static constexpr int kFirstType, kSecondType;  their Bullet proxy types
//   using Closest;                   NarrowPhaseClosest or a struct derived from it
//   static Closest Distance(const First&, const btTransform& X_WFirst, const Second&,
//                           const btTransform& X_WSecond, double max_distance,
//                           btVector3* axis_First);
//       the closest points, axis_First warm-starting the search (in the first's frame)
//   static ContactPatch Patch(const First&, const btTransform&, const Second&,
//                             const btTransform&, const Closest& closest);
//       the line contact for a kContact result, or count 0
template <typename Pair>
class NarrowPhaseAlgorithm : public btActivatingCollisionAlgorithm {
 public:
  using First = typename Pair::First;
  using Second = typename Pair::Second;
  using Closest = typename Pair::Closest;

  NarrowPhaseAlgorithm(btPersistentManifold* manifold,
                       const btCollisionAlgorithmConstructionInfo& ci,
                       const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1,
                       bool patches)
      : btActivatingCollisionAlgorithm(ci, body0, body1),
        manifold_(manifold),
        own_manifold_(false),
        patches_(patches),
        axis_First_(0, 1, 0) {}
  ~NarrowPhaseAlgorithm() override {
    if (own_manifold_ && manifold_ != nullptr) m_dispatcher->releaseManifold(manifold_);
  }

  void processCollision(const btCollisionObjectWrapper* body0,
                        const btCollisionObjectWrapper* body1, const btDispatcherInfo& info,
                        btManifoldResult* result) override {
    if (manifold_ == nullptr) {
      manifold_ =
          m_dispatcher->getNewManifold(body0->getCollisionObject(), body1->getCollisionObject());
      own_manifold_ = true;
    }
    result->setPersistentManifold(manifold_);

    // The pair's first shape is body0 unless the dispatcher handed the pair over reversed
    // (only where First and Second differ: then body0 has the second's type).
    const bool first_is_body0 = body0->getCollisionShape()->getShapeType() == Pair::kFirstType;
    const btCollisionObjectWrapper* first_wrap = first_is_body0 ? body0 : body1;
    const btCollisionObjectWrapper* second_wrap = first_is_body0 ? body1 : body0;
    const auto& first = *static_cast<const First*>(first_wrap->getCollisionShape());
    const auto& second = *static_cast<const Second*>(second_wrap->getCollisionShape());
    const btTransform& X_WFirst = first_wrap->getWorldTransform();
    const btTransform& X_WSecond = second_wrap->getWorldTransform();
    if (!have_axis_) {
      // The first search direction: from the first's centre to the second's.
      axis_First_ = X_WFirst.invXform(X_WSecond.getOrigin());
      if (axis_First_.fuzzyZero()) axis_First_ = btVector3(0, 1, 0);
      have_axis_ = true;
    }
    const double max_distance =
        manifold_->getContactBreakingThreshold() + result->m_closestPointDistanceThreshold;
    const Closest closest =
        Pair::Distance(first, X_WFirst, second, X_WSecond, max_distance, &axis_First_);
    switch (closest.status) {
      case NarrowPhaseClosest::Status::kBeyond:
        break;
      case NarrowPhaseClosest::Status::kOverlap:
        BulletConvexFallback(manifold_, body0, body1, info, result);
        break;
      case NarrowPhaseClosest::Status::kContact: {
        ContactPatch patch;
        if (patches_) patch = Pair::Patch(first, X_WFirst, second, X_WSecond, closest);
        if (patch.count == 2 && ReplaceWithPatch(manifold_, patch, first_is_body0, result)) {
          // the manifold holds the patch
        } else {
          AddFirstToSecondContact({closest.normal_W, closest.on_first_W, closest.distance},
                                  first_is_body0, result);
        }
        break;
      }
    }
    if (own_manifold_) result->refreshContactPoints();
  }
  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&,
                                 btManifoldResult*) override {
    return btScalar(1);  // no continuous collision detection in graspd's worlds
  }
  void getAllContactManifolds(btManifoldArray& manifolds) override {
    if (manifold_ != nullptr && own_manifold_) manifolds.push_back(manifold_);
  }

  // Register on a dispatcher for both orders (one, where First is Second); must outlive every
  // algorithm it creates.
  // Without patches the algorithm adds one point per call, which the manifold accumulates (as
  // with Bullet's convex-convex algorithm); with them a line contact is replaced by its two
  // ends each call. The trials need patches: one exact point per call gives a line contact one
  // or two points that barely move, which resist turning far less than Bullet's inexact,
  // wandering points did (the held cylinder under tug turns 24.8 deg, against 1.6 with
  // Bullet's algorithm and 1.1 with patches).
  struct CreateFunc : public btCollisionAlgorithmCreateFunc {
    explicit CreateFunc(bool with_patches = false) : patches(with_patches) {}
    btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                   const btCollisionObjectWrapper* body0,
                                                   const btCollisionObjectWrapper* body1) override {
      return NewPooledAlgorithm<NarrowPhaseAlgorithm>(ci, ci.m_manifold, ci, body0, body1, patches);
    }
    bool patches;
  };
  static void Register(btCollisionDispatcher* dispatcher, CreateFunc* create) {
    dispatcher->registerCollisionCreateFunc(Pair::kFirstType, Pair::kSecondType, create);
    if constexpr (Pair::kFirstType != Pair::kSecondType) {
      dispatcher->registerCollisionCreateFunc(Pair::kSecondType, Pair::kFirstType, create);
    }
  }

 private:
  btPersistentManifold* manifold_;
  bool own_manifold_;
  bool patches_;
  bool have_axis_ = false;
  btVector3 axis_First_;  // the last separating axis, in the first's frame (moves with it)
};

}  // namespace graspd::sim::detail
