// Tests of server/sim/detail/contact_materials.h: the coefficients Bullet itself combines for a
// hand link touching an object (read off the manifold point its collision detection creates)
// are the trial's mu = hand_friction * object_friction and torsional lever
// mu * torsional_friction_m.
#include "server/sim/detail/contact_materials.h"

#include <gtest/gtest.h>

#include <memory>

#include "server/sim/detail/bullet.h"

namespace graspd::sim::detail {
namespace {

struct Combined {
  double friction = 0.0;
  double spinning = 0.0;
  int points = 0;
};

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
