// Tests of the spread drive's mirror (server/sim/detail/hand_rig.h: MakeSpreadDrive,
// CrossBodyGear): F2's spread follows F1's when the two knuckles are on different bodies, as in
// the trial rig, and Bullet's own gear does not do it there (the reason CrossBodyGear exists).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "server/hand/barrett_hand_model.h"
#include "server/sim/detail/bullet.h"
#include "server/sim/detail/hand_rig.h"

namespace graspd::sim::detail {
namespace {

constexpr double kStep = 1.0 / 240.0;
constexpr double kSpread = 0.3;   // rad, F1's servo target
constexpr double kOffset = 0.01;  // rad, F2 starts this far from F1

// One knuckle on a fixed base: a 50 g link turning about z.
std::unique_ptr<btMultiBody> Knuckle(double angle_rad) {
  auto body = std::make_unique<btMultiBody>(1, 1.0, btVector3(1e-3, 1e-3, 1e-3),
                                            /*fixedBase=*/true, /*canSleep=*/false);
  body->setupRevolute(0, 0.05, btVector3(2e-5, 2e-5, 2e-3), -1, btQuaternion::getIdentity(),
                      btVector3(0, 0, 1), btVector3(0, 0, 0), btVector3(0.02, 0, 0), true);
  body->finalizeMultiDof();
  body->setJointPos(0, angle_rad);
  body->setLinearDamping(0.0);
  body->setAngularDamping(0.0);
  return body;
}

struct MirrorWorld {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  std::unique_ptr<btMultiBody> f1 = Knuckle(kSpread), f2 = Knuckle(kSpread + kOffset);
  // Bullet solves a multibody constraint in the island of its bodies' colliders: each link
  // gets one (touching nothing: mask 0).
  btSphereShape ball{0.01};
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  SpreadDrive drive;

  MirrorWorld() {
    world.setGravity(btVector3(0, 0, 0));
    world.getSolverInfo().m_timeStep = kStep;
    world.getSolverInfo().m_numIterations = 12;
    for (btMultiBody* body : {f1.get(), f2.get()}) {
      world.addMultiBody(body);
      auto collider = std::make_unique<btMultiBodyLinkCollider>(body, 0);
      collider->setCollisionShape(&ball);
      collider->setActivationState(DISABLE_DEACTIVATION);
      world.addCollisionObject(collider.get(), 1, 0);
      body->getLink(0).m_collider = collider.get();
      colliders.push_back(std::move(collider));
    }
    const hand::BarrettHandModel model = hand::BarrettHandModel::Builtin();
    // The trial rig's numbers: 5 N m spread servo, 20 N m hold, coupling ERP 0.8 over 0.2.
    drive = MakeSpreadDrive({f1.get(), 0}, {f2.get(), 0}, kSpread, model.limits(), 5.0 * kStep,
                            20.0 * kStep, 0.8 / 0.2);
    world.addMultiBodyConstraint(drive.motor.get());
    for (auto& c : drive.constraints)
      world.addMultiBodyConstraint(c.get());
  }
  ~MirrorWorld() {
    for (auto& c : drive.constraints)
      world.removeMultiBodyConstraint(c.get());
    world.removeMultiBodyConstraint(drive.motor.get());
    for (auto& collider : colliders)
      world.removeCollisionObject(collider.get());
    world.removeMultiBody(f2.get());
    world.removeMultiBody(f1.get());
  }
  double Error() const { return f2->getJointPos(0) - f1->getJointPos(0); }
  void Run(int steps, bool correct) {
    for (int i = 0; i < steps; ++i) {
      if (correct) drive.mirror.BeforeStep();
      world.stepSimulation(kStep, 0, kStep);
    }
  }
};

TEST(SpreadMirror, F2FollowsF1AcrossBodies) {
  MirrorWorld w;
  ASSERT_NEAR(w.Error(), kOffset, 1e-12);
  w.Run(30, /*correct=*/true);
  // ERP 0.8 removes most of the error every step: 30 steps leave far below a microradian.
  EXPECT_LT(std::abs(w.Error()), 1e-6);
  EXPECT_NEAR(w.f1->getJointPos(0), kSpread, 1e-3);  // the servo holds F1 meanwhile
}

// Bullet's gear alone gears the velocities but corrects no position error between two bodies:
// F2 stays where it started. If a Bullet release ever reads body B's joint, this fails, and
// CrossBodyGear's correction must go (it would then correct twice).
TEST(SpreadMirror, BulletsGearAloneKeepsTheOffsetAcrossBodies) {
  MirrorWorld w;
  w.Run(30, /*correct=*/false);
  EXPECT_NEAR(w.Error(), kOffset, 1e-4);
}

}  // namespace
}  // namespace graspd::sim::detail
