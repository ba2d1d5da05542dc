// Tests of server/sim/detail/cylinder_cylinder_collision.h: the cylinder/cylinder narrow phase
// (the palm's round base against a cylindrical object) against exact bounds on random poses,
// cold and warm-started, in both orders and as a compound's child; its cap-on-side patch
// against the closed form; and where Bullet's own algorithm ran EPA (overlapping cores only).
#include "server/sim/detail/cylinder_cylinder_collision.h"

#include <BulletCollision/CollisionDispatch/btConvexConvexAlgorithm.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "tests/sim/narrow_phase_test_support.h"

namespace graspd::sim::detail {
namespace {

using Route = CylinderCylinderClosest::Route;
using Status = CylinderCylinderClosest::Status;

// The shapes of the cylinder lift: the palm's base (44.5 mm radius, 60 mm high, 1 mm margin)
// and the object (35 mm radius, 120 mm long, 0.5 mm margin), each core exact.
constexpr double kPalmMargin = 0.001;
constexpr double kObjectMargin = 0.0005;
constexpr double kMargins = kPalmMargin + kObjectMargin;
constexpr double kReach = 0.002;
// The algorithm's GJK stops at 1e-8 m (cylinder_cylinder_collision.cpp): the certified gap
// between its distance and the exact one's lower bound must be within that.
constexpr double kDistanceTol = 1e-8 + 1e-12;
// Bullet is not exact on curved shapes: ours must be as good and close to it.
constexpr double kBulletTol = 5e-4;

struct Shapes {
  std::unique_ptr<btCylinderShape> a;  // the palm's
  std::unique_ptr<btCylinderShape> b;  // the object's
  Shapes(double ra, double ha, int up_a, double rb, double hb, int up_b)
      : a(MakeCylinder(ra, ha, up_a, kPalmMargin)), b(MakeCylinder(rb, hb, up_b, kObjectMargin)) {}
  Shapes() : Shapes(0.0445, 0.03, 2, 0.035, 0.06, 2) {}
};

// Bullet's EPA, counting its runs.
struct CountingEpa : btConvexPenetrationDepthSolver {
  btGjkEpaPenetrationDepthSolver epa;
  int calls = 0;
  bool calcPenDepth(btSimplexSolverInterface& simplex, const btConvexShape* a,
                    const btConvexShape* b, const btTransform& X_WA, const btTransform& X_WB,
                    btVector3& v, btVector3& pa, btVector3& pb, class btIDebugDraw* draw) override {
    ++calls;
    return epa.calcPenDepth(simplex, a, b, X_WA, X_WB, v, pa, pb, draw);
  }
};
// Places B along u from A so that Bullet's distance is `target` (Bullet only places).
btTransform PlaceBAt(const Shapes& s, const btTransform& X_WA, const btTransform& X_WB,
                     const btVector3& u, double target) {
  return PlaceAt(*s.a, X_WA, *s.b, X_WB, u, target);
}

// Certifies one answer (A, B in the order given): the witness points lie in their cores and
// are as far apart as reported; the separation along the normal (exact supports) is within
// kDistanceTol of it; against Bullet as good and close.
struct Check {
  double worst_vs_bullet = 0;
  void operator()(const btCylinderShape& a, const btTransform& X_WA, const btCylinderShape& b,
                  const btTransform& X_WB, const CylinderCylinderClosest& c, const char* what) {
    ASSERT_EQ(c.status, Status::kContact) << what;
    EXPECT_NEAR(c.normal_W.length(), 1.0, 1e-12) << what;
    const btVector3& n = c.normal_W;
    const double lower = -Reach(b, X_WB, -n) - Reach(a, X_WA, n);
    const btVector3 on_b = c.on_first_W + n * c.distance;
    const btVector3 core_a = c.on_first_W - n * a.getMargin();
    const btVector3 core_b = on_b + n * b.getMargin();
    EXPECT_LT(OutsideCylinderCore(a, X_WA, core_a), 1e-12) << what;
    EXPECT_LT(OutsideCylinderCore(b, X_WB, core_b), 1e-12) << what;
    const double margins = a.getMargin() + b.getMargin();
    EXPECT_NEAR(core_a.distance(core_b) - margins, c.distance, 1e-12) << what;
    EXPECT_LE(c.distance - lower, kDistanceTol) << what;
    EXPECT_GE(c.distance - lower, -1e-12) << what;
    const Reference r = Bullet(b, X_WB, a, X_WA);  // on A, towards B
    EXPECT_TRUE(r.has) << what;
    EXPECT_LE(c.distance, r.distance + kDistanceTol) << what;
    EXPECT_NEAR(c.distance, r.distance, kBulletTol) << what;
    worst_vs_bullet = std::max(worst_vs_bullet, std::abs(c.distance - r.distance));
  }
};

CylinderCylinderClosest Solve(const btCylinderShape& a, const btTransform& X_WA,
                              const btCylinderShape& b, const btTransform& X_WB,
                              btVector3* axis = nullptr) {
  btVector3 cold = X_WA.invXform(X_WB.getOrigin());
  return CylinderCylinderDistance(a, X_WA, b, X_WB, kReach + 1e-3, axis != nullptr ? axis : &cold);
}

// Random sizes, axes and poses, solved cold in both orders: each exact, and the two orders
// agree. Every route is taken.
TEST(CylinderCylinderCollisionTest, ExactOnRandomPosesInBothOrders) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> size(0.005, 0.06);
  std::uniform_real_distribution<double> gap(-0.9 * kMargins, kReach);
  std::uniform_int_distribution<int> axis(0, 2);
  std::normal_distribution<double> g(0.0, 1.0);
  Check check;
  std::map<Route, int> routes;
  for (int n = 0; n < 2000; ++n) {
    const Shapes s(size(rng), size(rng), axis(rng), size(rng), size(rng), axis(rng));
    const btTransform X_WA = RandomPose(rng, 0.1);
    const btVector3 u = btVector3(g(rng), g(rng), g(rng)).normalized();
    btTransform X_WB = RandomPose(rng, 0.0);
    if (n % 4 == 0) {
      // Axes parallel or perpendicular (caps on caps or sides): the degenerate orientations.
      btMatrix3x3 R;
      R.setEulerZYX(0.0, n % 8 == 0 ? 0.0 : M_PI / 2, 0.0);
      X_WB.setBasis(X_WA.getBasis() * R);
    }
    X_WB = PlaceBAt(s, X_WA, X_WB, u, gap(rng));
    const CylinderCylinderClosest ab = Solve(*s.a, X_WA, *s.b, X_WB);
    check(*s.a, X_WA, *s.b, X_WB, ab, "A,B");
    const CylinderCylinderClosest ba = Solve(*s.b, X_WB, *s.a, X_WA);
    check(*s.b, X_WB, *s.a, X_WA, ba, "B,A");
    EXPECT_NEAR(ab.distance, ba.distance, 2 * kDistanceTol);
    ++routes[ab.route];
    if (HasFailure()) {
      ADD_FAILURE() << "pose " << n;
      return;
    }
  }
  for (Route r : {Route::kSides, Route::kSideOfB, Route::kSideOfA, Route::kGeneral})
    EXPECT_GT(routes[r], 20) << "route " << static_cast<int>(r);
  RecordProperty("worst_distance_vs_bullet_m", std::to_string(check.worst_vs_bullet));
}

// The palm's cap on the object's side, the object level (a line: the closed-form cap route)
// or tilted so that the palm's rim touches (GJK on the rim, warm-started), moving a little
// each step as in the lift.
TEST(CylinderCylinderCollisionTest, WarmStartedPalmSequencesAreExact) {
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Shapes s;
  Check check;
  std::map<Route, int> routes;
  int contacts = 0;
  for (int run = 0; run < 40; ++run) {
    btTransform X_WA = RandomPose(rng, 0.1);
    // The object across the palm's +z cap, tilted by up to 15 mrad (0 for every fourth run).
    const double tilt = run % 4 == 0 ? 0.0 : 0.015 * unit(rng);
    btMatrix3x3 R;
    R.setEulerZYX(0.0, M_PI / 2 + tilt, M_PI * unit(rng));  // (x, y, z): B's axis level, turned
    const btVector3 up = X_WA.getBasis().getColumn(2);
    btTransform X_WB =
        PlaceBAt(s, X_WA, btTransform(X_WA.getBasis() * R, btVector3(0, 0, 0)), up, -0.0005);
    X_WB.setOrigin(X_WB.getOrigin() +
                   X_WA.getBasis() * btVector3(0.005 * unit(rng), 0.005 * unit(rng), 0));
    btVector3 axis = X_WA.invXform(X_WB.getOrigin());
    const btVector3 drift = X_WA.getBasis() * btVector3(unit(rng), unit(rng), unit(rng)) * 2e-5;
    for (int step = 0; step < 60; ++step) {
      const btTransform M(btQuaternion(btVector3(0, 0, 1), 1e-2), btVector3(1e-3, 0, 0));
      X_WA = M * X_WA;
      X_WB = M * btTransform(X_WB.getBasis(), X_WB.getOrigin() + drift * std::sin(0.2 * step));
      const CylinderCylinderClosest c =
          CylinderCylinderDistance(*s.a, X_WA, *s.b, X_WB, kReach, &axis);
      if (c.status != Status::kContact) continue;
      check(*s.a, X_WA, *s.b, X_WB, c, "warm");
      ++routes[c.route];
      ++contacts;
      if (HasFailure()) {
        ADD_FAILURE() << "run " << run << " step " << step;
        return;
      }
    }
  }
  EXPECT_GT(contacts, 2000);
  EXPECT_GT(routes[Route::kCapOfA], 300);    // the level runs
  EXPECT_GT(routes[Route::kSideOfB], 1000);  // the tilted: the rim
}

// Where Bullet's own algorithm ran EPA on the lift's palm contact: only where the cores
// overlap (the palm pressed more than the two margins, 1.5 mm, into the object: in the lift
// with Bullet's contacts 328 of its 398 palm calls, 1.5 to 3.3 mm deep). With the cores apart
// its GJK answers alone, and so does ours; with them overlapping ours leaves the pair to
// Bullet's GJK + EPA.
TEST(CylinderCylinderCollisionTest, BulletRunsEpaOnlyOnOverlappingCores) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Shapes s;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  CountingEpa epa;
  btConvexConvexAlgorithm::CreateFunc bullet(&epa);
  dispatcher.registerCollisionCreateFunc(CYLINDER_SHAPE_PROXYTYPE, CYLINDER_SHAPE_PROXYTYPE,
                                         &bullet);
  int apart_epa = 0;
  int deep_epa = 0;
  int deep = 0;
  for (int n = 0; n < 200; ++n) {
    const btTransform X_WA = RandomPose(rng, 0.1);
    btMatrix3x3 R;
    R.setEulerZYX(0.0, M_PI / 2 + 0.01 * unit(rng), M_PI * unit(rng));
    const btVector3 up = X_WA.getBasis().getColumn(2);
    // Odd poses as in the lift with our contacts (-0.95..0.75 mm), even ones as with Bullet's
    // (1.6 to 3.3 mm deep).
    const bool overlap = n % 2 == 0;
    const double target = overlap ? -0.00245 + 0.00085 * unit(rng) : -0.0001 + 0.00085 * unit(rng);
    const btTransform X_WB =
        PlaceBAt(s, X_WA, btTransform(X_WA.getBasis() * R, btVector3(0, 0, 0)), up, target);
    const CylinderCylinderClosest c = Solve(*s.a, X_WA, *s.b, X_WB);
    if (overlap) {
      EXPECT_EQ(c.status, Status::kOverlap) << "pose " << n;
    } else {
      EXPECT_EQ(c.status, Status::kContact) << "pose " << n;
    }
    PlacedObject a(s.a.get(), X_WA);
    PlacedObject b(s.b.get(), X_WB);
    const btCollisionObjectWrapper w0(nullptr, s.a.get(), &a, X_WA, -1, -1);
    const btCollisionObjectWrapper w1(nullptr, s.b.get(), &b, X_WB, -1, -1);
    btCollisionAlgorithm* algorithm =
        dispatcher.findAlgorithm(&w0, &w1, nullptr, BT_CONTACT_POINT_ALGORITHMS);
    btManifoldResult result(&w0, &w1);
    btDispatcherInfo info;
    algorithm->processCollision(&w0, &w1, info, &result);
    algorithm->~btCollisionAlgorithm();
    dispatcher.freeCollisionAlgorithm(algorithm);
    (overlap ? deep_epa : apart_epa) += epa.calls;
    deep += overlap ? 1 : 0;
    epa.calls = 0;
  }
  EXPECT_EQ(apart_epa, 0);
  EXPECT_EQ(deep_epa, deep);
}

// Beyond the margins the cores overlap: the algorithm hands the pair to Bullet's EPA.
TEST(CylinderCylinderCollisionTest, OverlappingCoresAreLeftToBullet) {
  const Shapes s;
  const btTransform X_WA = btTransform::getIdentity();
  const btTransform X_WB(btQuaternion(btVector3(1, 0, 0), M_PI / 2),
                         btVector3(0, 0, 0.03 + 0.035 - 0.003));
  EXPECT_EQ(Solve(*s.a, X_WA, *s.b, X_WB).status, Status::kOverlap);
  EXPECT_EQ(Solve(*s.b, X_WB, *s.a, X_WA).status, Status::kOverlap);
}

// --- The algorithm in a dispatcher ----------------------------------------------------------

using Pair = DispatcherPair<CylinderCylinderCollisionAlgorithm>;

// Whichever body comes first and whichever is a compound's child (the palm), the manifold's
// point is the exact one, on the right bodies; deep poses are Bullet's own answer.
TEST(CylinderCylinderCollisionTest, ManifoldIsRightInEveryOrder) {
  std::mt19937_64 rng(24);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> gap(-0.9 * kMargins, 0.0004);
  const Shapes s;
  Pair bullet(false);
  Pair ours(true);
  int compared = 0;
  for (int n = 0; n < 150; ++n) {
    const btTransform X_WA = RandomPose(rng, 0.1);
    const btVector3 u = btVector3(g(rng), g(rng), g(rng)).normalized();
    const bool deep = n % 4 == 0;
    const btTransform X_WB = PlaceBAt(s, X_WA, RandomPose(rng, 0.0), u, deep ? -0.004 : gap(rng));
    const btTransform X_ChildOffset = RandomPose(rng, 0.02);
    btCompoundShape compound_a(false);
    compound_a.addChildShape(X_ChildOffset, s.a.get());
    btCompoundShape compound_b(false);
    compound_b.addChildShape(X_ChildOffset, s.b.get());
    for (int variant = 0; variant < 3; ++variant) {
      PlacedObject a(s.a.get(), X_WA);
      PlacedObject b(s.b.get(), X_WB);
      if (variant == 1) {
        a.setCollisionShape(&compound_a);
        a.setWorldTransform(X_WA * X_ChildOffset.inverse());
      } else if (variant == 2) {
        b.setCollisionShape(&compound_b);
        b.setWorldTransform(X_WB * X_ChildOffset.inverse());
      }
      for (int order = 0; order < 2; ++order) {
        btCollisionObject* o0 = order == 0 ? &a : &b;
        btCollisionObject* o1 = order == 0 ? &b : &a;
        const std::vector<btManifoldPoint> want = bullet.Collide(o0, o1);
        const std::vector<btManifoldPoint> got = ours.Collide(o0, o1);
        ASSERT_EQ(got.size(), want.size()) << "pose " << n << " variant " << variant;
        if (want.empty()) continue;
        ASSERT_EQ(got.size(), 1u);
        ASSERT_EQ(ours.last_body0, bullet.last_body0);
        const btManifoldPoint& p = got[0];
        const btManifoldPoint& q = want[0];
        const bool a_is_body_a = ours.last_body0 == &a;
        EXPECT_LT(p.getPositionWorldOnA().distance(p.getPositionWorldOnB() +
                                                   p.m_normalWorldOnB * p.getDistance()),
                  1e-12);
        if (deep) {
          EXPECT_NEAR(p.getDistance(), q.getDistance(), 1e-12);
          EXPECT_LT(p.m_normalWorldOnB.distance(q.m_normalWorldOnB), 1e-12);
          EXPECT_LT(p.getPositionWorldOnB().distance(q.getPositionWorldOnB()), 1e-12);
        } else {
          // (A compound's child is placed by a product of transforms, off by rounding: GJK
          // may then stop elsewhere within its tolerance, so compare to it, the normal to
          // what a curved contact allows.)
          const CylinderCylinderClosest c = Solve(*s.a, X_WA, *s.b, X_WB);
          EXPECT_NEAR(p.getDistance(), c.distance, kDistanceTol);
          EXPECT_LE(p.getDistance(), q.getDistance() + kDistanceTol);
          EXPECT_NEAR(p.getDistance(), q.getDistance(), kBulletTol);
          // Bullet's normal is on body B, towards A; A's point on A's surface.
          const btVector3 a_to_b = a_is_body_a ? -p.m_normalWorldOnB : p.m_normalWorldOnB;
          EXPECT_LT(a_to_b.distance(c.normal_W), 1e-3);
          const btVector3 on_a = a_is_body_a ? p.getPositionWorldOnA() : p.getPositionWorldOnB();
          EXPECT_NEAR(on_a.dot(a_to_b), Reach(*s.a, X_WA, a_to_b), 1e-6);
        }
        ++compared;
        if (HasFailure()) {
          ADD_FAILURE() << "pose " << n << " variant " << variant << " order " << order;
          return;
        }
      }
    }
  }
  EXPECT_GT(compared, 700);
}

// The palm's cap on the object's side: the contact line's two ends (the lowest generator,
// clipped to the cap's disc and the object's length), at their exact gaps and with the cap's
// normal (closed form), whichever body comes first and with the palm as a compound's child.
TEST(CylinderCylinderCollisionTest, CapOnSidePatchIsTheClippedLine) {
  std::mt19937_64 rng(25);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double ra = 0.0445;
  const double ha = 0.03;
  const double rb = 0.035;
  const double hb = 0.06;
  // Core sizes as given: the margins lie outside (btCylinderShape keeps the half extents).
  const Shapes s(ra + kPalmMargin, ha + kPalmMargin, 2, rb + kObjectMargin, hb + kObjectMargin, 2);
  ASSERT_NEAR(s.a->getHalfExtentsWithoutMargin().z(), ha, 1e-15);
  int checked = 0;
  for (int n = 0; n < 200; ++n) {
    // In A's frame: B's axis in the cap's plane at angle psi to x, tilted out of it by phi,
    // its lowest generator's middle over (x0, y0), gap0 above the cap's surface there.
    const double psi = M_PI * unit(rng);
    const double phi = 2e-3 * unit(rng);
    const double gap0 = 0.0004 * unit(rng) - 0.0004;
    const double x0 = 0.02 * unit(rng);
    const double y0 = 0.02 * unit(rng);
    const btVector3 u(std::cos(psi) * std::cos(phi), std::sin(psi) * std::cos(phi), std::sin(phi));
    const btVector3 side = btVector3(0, 0, 1).cross(u).normalized();
    const btVector3 up = u.cross(side);
    const btVector3 foot(x0, y0, ha + kMargins + gap0);
    const btVector3 centre = foot + up * rb;
    const btMatrix3x3 R(side.x(), up.x(), u.x(), side.y(), up.y(), u.y(), side.z(), up.z(), u.z());
    const btTransform X_WA = RandomPose(rng, 0.1);
    const btTransform X_WB = X_WA * btTransform(R, centre);
    // Closed form: foot + t u with |(foot + t u)_xy| <= ra and |t| <= hb.
    const double qa = u.x() * u.x() + u.y() * u.y();
    const double qb = foot.x() * u.x() + foot.y() * u.y();
    const double qc = foot.x() * foot.x() + foot.y() * foot.y() - ra * ra;
    const double root = std::sqrt(qb * qb - qa * qc);
    const double t0 = std::max(-hb, (-qb - root) / qa);
    const double t1 = std::min(hb, (-qb + root) / qa);
    ASSERT_GT(t1 - t0, 0.01);
    std::array<btVector3, 2> want_on_a;
    std::array<double, 2> want_gap{};
    for (std::size_t end = 0; end < 2; ++end) {
      const btVector3 q = foot + u * (end == 0 ? t0 : t1);
      want_gap[end] = q.z() - ha - kMargins;
      want_on_a[end] = X_WA(btVector3(q.x(), q.y(), ha + kPalmMargin));
    }
    // The closest point is the lower end, or where the disc clips the line, next to it on the
    // rim (B tilted by phi, so up to about phi^2 rb / 2 = 7e-8 m closer): exact either way.
    const CylinderCylinderClosest c = Solve(*s.a, X_WA, *s.b, X_WB);
    Check{}(*s.a, X_WA, *s.b, X_WB, c, "cap");
    EXPECT_LE(c.distance, std::min(want_gap[0], want_gap[1]) + kDistanceTol);
    EXPECT_GE(c.distance, std::min(want_gap[0], want_gap[1]) - 1e-6);
    const btVector3 cap_normal_W = X_WA.getBasis().getColumn(2);
    for (int variant = 0; variant < 2; ++variant) {
      btCompoundShape compound_a(false);
      const btTransform X_ChildOffset = RandomPose(rng, 0.02);
      compound_a.addChildShape(X_ChildOffset, s.a.get());
      PlacedObject a(s.a.get(), X_WA);
      PlacedObject b(s.b.get(), X_WB);
      if (variant == 1) {
        a.setCollisionShape(&compound_a);
        a.setWorldTransform(X_WA * X_ChildOffset.inverse());
      }
      for (int order = 0; order < 2; ++order) {
        Pair ours(true, /*patches=*/true);
        btCollisionObject* o0 = order == 0 ? &a : &b;
        btCollisionObject* o1 = order == 0 ? &b : &a;
        const std::vector<btManifoldPoint> got = ours.Collide(o0, o1);
        ASSERT_GE(got.size(), 1u) << "pose " << n;
        ASSERT_LE(got.size(), 2u) << "pose " << n;
        const bool a_is_body_a = ours.last_body0 == &a;
        for (const btManifoldPoint& p : got) {
          const btVector3 on_a = a_is_body_a ? p.getPositionWorldOnA() : p.getPositionWorldOnB();
          const btVector3 a_to_b = a_is_body_a ? -p.m_normalWorldOnB : p.m_normalWorldOnB;
          EXPECT_LT(a_to_b.distance(cap_normal_W), 1e-12) << "pose " << n;
          const std::size_t end = on_a.distance(want_on_a[0]) < on_a.distance(want_on_a[1]) ? 0 : 1;
          EXPECT_LT(on_a.distance(want_on_a[end]), 1e-12) << "pose " << n;
          EXPECT_NEAR(p.getDistance(), want_gap[end], 1e-12) << "pose " << n;
        }
        if (got.size() == 2u) {
          EXPECT_GT(got[0].getPositionWorldOnB().distance(got[1].getPositionWorldOnB()), 0.01);
          ++checked;
        }
        if (HasFailure()) {
          ADD_FAILURE() << "pose " << n << " variant " << variant << " order " << order;
          return;
        }
      }
    }
  }
  EXPECT_GT(checked, 600);  // mostly both ends are within reach
}

// The object's cap on the palm's side (B's cap, A's side: the patch the other way round).
TEST(CylinderCylinderCollisionTest, CapOnSidePatchWorksTheOtherWayRound) {
  // A the long one, B the flat one (core sizes as given, the margins outside).
  const Shapes s(0.035 + kPalmMargin, 0.06 + kPalmMargin, 2, 0.0445 + kObjectMargin,
                 0.03 + kObjectMargin, 2);
  const btTransform X_WA(btQuaternion(btVector3(0, 1, 0), M_PI / 2), btVector3(0, 0, 0));
  // A's axis along x, B's along z: B's bottom cap on A's top generator.
  const double gap = -0.0003;
  const btTransform X_WB(btQuaternion::getIdentity(),
                         btVector3(0.01, 0.005, 0.035 + kMargins + 0.03 + gap));
  Pair ours(true, /*patches=*/true);
  PlacedObject a(s.a.get(), X_WA);
  PlacedObject b(s.b.get(), X_WB);
  const std::vector<btManifoldPoint> got = ours.Collide(&a, &b);
  ASSERT_EQ(got.size(), 2u);
  // A's top generator (y = 0) clipped to B's disc (radius 44.5 mm round (0.01, 0.005)).
  const double half_chord = std::sqrt(0.0445 * 0.0445 - 0.005 * 0.005);
  std::vector<double> xs;
  for (const btManifoldPoint& p : got) {
    EXPECT_NEAR(p.getDistance(), gap, 1e-12);
    EXPECT_LT(p.m_normalWorldOnB.distance(btVector3(0, 0, -1)), 1e-12);  // on B, towards A
    EXPECT_NEAR(p.getPositionWorldOnA().y(), 0.0, 1e-12);
    EXPECT_NEAR(p.getPositionWorldOnA().z(), 0.035 + kPalmMargin, 1e-12);
    xs.push_back(p.getPositionWorldOnA().x());
  }
  std::sort(xs.begin(), xs.end());
  EXPECT_NEAR(xs[0], 0.01 - half_chord, 1e-12);
  EXPECT_NEAR(xs[1], std::min(0.06, 0.01 + half_chord), 1e-12);
}

}  // namespace
}  // namespace graspd::sim::detail
