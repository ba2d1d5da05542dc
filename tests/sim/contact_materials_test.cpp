// Tests of server/sim/detail/contact_materials.h: the coefficients Bullet itself combines for a
// hand link touching an object (read off the manifold point its collision detection creates)
// are the trial's mu = hand_friction * object_friction and torsional lever
// mu * torsional_friction_m, and that Bullet's solver, set up as for the trials, resists spin
// with exactly that lever.
#include "server/sim/detail/contact_materials.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <utility>

#include "server/sim/detail/bullet.h"
#include "server/sim/detail/solver_info.h"

namespace graspd::sim::detail {
namespace {

struct Combined {
  double friction = 0.0;
  double spinning = 0.0;
  int points = 0;
};

constexpr double kG = 9.81;

// A 20 mm, 0.1 kg ball resting on a hand link (a fixed multibody's box, as the trials' links are
// multibody colliders) under gravity, with the trials' solver, turned by `torque_nm` about the
// contact normal for 0.25 s: its spin rate (rad/s) half way and at the end. A single contact
// point resists spin only through its torsional friction, up to mu * lever * m g.
std::pair<double, double> SpinOnALink(const ContactMaterial& link,
                                      const ContactMaterial& ball_material, double torque_nm) {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher(&configuration);
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world(&dispatcher, &broadphase, &solver, &configuration);
  world.setGravity(btVector3(0, 0, -kG));
  const SolverSettings settings;
  ApplySolverSettings(settings, world.getSolverInfo());

  btBoxShape slab(btVector3(0.05, 0.05, 0.005));
  btMultiBody floor(0, 1.0, btVector3(1, 1, 1), /*fixedBase=*/true, /*canSleep=*/false);
  floor.finalizeMultiDof();
  floor.setBaseWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -0.005)));
  world.addMultiBody(&floor);
  btMultiBodyLinkCollider floor_collider(&floor, -1);
  floor_collider.setCollisionShape(&slab);
  floor_collider.setWorldTransform(floor.getBaseWorldTransform());
  floor_collider.setFriction(link.friction);
  floor_collider.setSpinningFriction(link.spinning_friction);
  floor.setBaseCollider(&floor_collider);
  world.addCollisionObject(&floor_collider, 1, 2);

  constexpr double kMass = 0.1, kRadius = 0.02;
  btSphereShape sphere(kRadius);
  btVector3 inertia;
  sphere.calculateLocalInertia(kMass, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(kMass, nullptr, &sphere, inertia);
  info.m_friction = ball_material.friction;
  info.m_spinningFriction = ball_material.spinning_friction;
  info.m_startWorldTransform.setOrigin(btVector3(0, 0, kRadius - 1e-5));
  btRigidBody ball(info);
  ball.setActivationState(DISABLE_DEACTIVATION);
  world.addRigidBody(&ball, 2, 1);

  const int steps = static_cast<int>(std::lround(0.25 / settings.time_step_s));
  std::pair<double, double> spin;
  for (int i = 0; i < steps; ++i) {
    ball.applyTorque(btVector3(0, 0, torque_nm));
    world.stepSimulation(settings.time_step_s, 0, settings.time_step_s);
    if (i + 1 == steps / 2) spin.first = ball.getAngularVelocity().z();
  }
  spin.second = ball.getAngularVelocity().z();
  world.removeRigidBody(&ball);
  world.removeCollisionObject(&floor_collider);
  world.removeMultiBody(&floor);
  return spin;
}

// Below the torsional limit mu * r_t * m g the ball does not spin up; above it, it spins up at
// (torque - limit) / I, as Coulomb torsion says. (Bullet applies an external torque a step
// before friction sees it, so a torque below the limit leaves a steady torque * h / I.)
TEST(ContactMaterials, ABallSpinsUpOnALinkOnlyPastTheTorsionalLimit) {
  constexpr double kMuHand = 1.0, kMuObject = 0.5, kLever = 0.003, kHalfTime = 0.125;
  const ContactMaterial link = HandLinkMaterial(kMuHand, kLever);
  const ContactMaterial ball = ObjectMaterial(kMuObject);
  const double limit = kMuHand * kMuObject * kLever * 0.1 * kG;  // 1.47e-3 N m
  const double inertia = 0.4 * 0.1 * 0.02 * 0.02;                // solid ball, kg m^2
  const double lag = 0.5 * limit * SolverSettings().time_step_s / inertia;

  const auto [below_mid, below_end] = SpinOnALink(link, ball, 0.5 * limit);
  EXPECT_LT(std::abs(below_end), 1.01 * lag);
  EXPECT_NEAR(below_end, below_mid, 1e-3);

  const auto [above_mid, above_end] = SpinOnALink(link, ball, 2.0 * limit);
  const double rate = (above_end - above_mid) / kHalfTime;  // rad/s^2
  const double expected = (2.0 * limit - limit) / inertia;  // 92 rad/s^2
  EXPECT_NEAR(rate, expected, 0.05 * expected);
}

// A 10 mm cube (the hand link) pressed 0.5 mm into a 20 mm sphere (the object), each with the
// given material, through a real collision world; the first manifold point's combined values.
Combined Touch(const ContactMaterial& link, const ContactMaterial& object) {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher(&configuration);
  btDbvtBroadphase broadphase;
  btCollisionWorld world(&dispatcher, &broadphase, &configuration);

  btBoxShape cube(btVector3(0.005, 0.005, 0.005));
  btSphereShape ball(0.02);
  btCollisionObject a, b;
  a.setCollisionShape(&cube);
  b.setCollisionShape(&ball);
  a.setFriction(link.friction);
  a.setSpinningFriction(link.spinning_friction);
  b.setFriction(object.friction);
  b.setSpinningFriction(object.spinning_friction);
  btTransform at = btTransform::getIdentity();
  at.setOrigin(btVector3(0.0, 0.0, 0.0245));  // the cube's lower face 0.5 mm inside the ball
  a.setWorldTransform(at);
  b.setWorldTransform(btTransform::getIdentity());
  world.addCollisionObject(&a);
  world.addCollisionObject(&b);
  world.performDiscreteCollisionDetection();

  Combined out;
  for (int i = 0; i < dispatcher.getNumManifolds(); ++i) {
    const btPersistentManifold* m = dispatcher.getManifoldByIndexInternal(i);
    out.points += m->getNumContacts();
    if (m->getNumContacts() > 0 && out.points == m->getNumContacts()) {
      out.friction = m->getContactPoint(0).m_combinedFriction;
      out.spinning = m->getContactPoint(0).m_combinedSpinningFriction;
    }
  }
  world.removeCollisionObject(&a);
  world.removeCollisionObject(&b);
  return out;
}

TEST(ContactMaterials, BulletCombinesTheTrialsFrictionAndTorsionalLever) {
  struct Case {
    double hand_mu, object_mu, lever_m;
  };
  for (const Case& c : {Case{1.0, 0.5, 0.003}, Case{0.8, 0.3, 0.004}, Case{1.0, 0.05, 0.003},
                        Case{0.6, 1.2, 0.0}}) {
    SCOPED_TRACE(testing::Message() << "hand mu " << c.hand_mu << ", object mu " << c.object_mu
                                    << ", lever " << c.lever_m << " m");
    const Combined got = Touch(HandLinkMaterial(c.hand_mu, c.lever_m), ObjectMaterial(c.object_mu));
    ASSERT_GE(got.points, 1);
    const double mu = c.hand_mu * c.object_mu;
    EXPECT_NEAR(got.friction, mu, 1e-15);
    EXPECT_NEAR(got.spinning, mu * c.lever_m, 1e-15);
  }
}

// The rule the materials are built on: Bullet's spinning combination is s_A mu_B + s_B mu_A,
// not s_A s_B. With the object carrying its friction as spinning friction (graspd's earlier
// materials) the lever was mu_o (r_t + mu_h): 0.5015 m for the defaults instead of 1.5 mm.
TEST(ContactMaterials, BulletsSpinningCombinationIsTheSumOfCrossProducts) {
  const Combined old_materials =
      Touch(HandLinkMaterial(1.0, 0.003), ContactMaterial{0.5, /*spinning_friction=*/0.5});
  ASSERT_GE(old_materials.points, 1);
  EXPECT_NEAR(old_materials.spinning, 0.003 * 0.5 + 0.5 * 1.0, 1e-15);
}

}  // namespace
}  // namespace graspd::sim::detail
