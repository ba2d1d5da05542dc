// Tests of server/sim/detail/box_cylinder_collision.h: the box/cylinder narrow phase against
// Bullet's own GJK + EPA (which it replaces) on random poses, cold and warm-started, in both
// body orders and as a compound's child, and its line patch against the closed form.
#include "server/sim/detail/box_cylinder_collision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <vector>

#include "server/sim/detail/convex_gjk.h"
#include "tests/sim/narrow_phase_test_support.h"

namespace graspd::sim::detail {
namespace {

// The shapes of the cylinder lift: a finger link (1 mm margin) and the 35 mm cylinder
// (0.5 mm margin), each core exact.
constexpr double kBoxMargin = 0.001;
constexpr double kCylinderMargin = 0.0005;
constexpr double kMargins = kBoxMargin + kCylinderMargin;
// Contacts are kept within this distance (the lift's breaking threshold is about 0.7 mm).
constexpr double kReach = 0.002;

// Distances agree to this (m): the algorithm's GJK tolerance is 1e-10 m.
constexpr double kDistanceTol = 1e-9;
// A point lies on its surface (is the support point along the normal) to this (m).
constexpr double kOnSurfaceTol = 1e-9;
// On a flat feature (the normal is a box face's) the normals agree to this (rad).
constexpr double kFlatNormalTol = 1e-6;

// A box and a cylinder (its axis along its frame's up axis, z unless told).
struct Shapes {
  btBoxShape box;
  std::unique_ptr<btCylinderShape> owned;
  btCylinderShape& cylinder;
  Shapes(const btVector3& half, double radius, double half_height, int up = 2)
      : box(half), owned(MakeCylinder(radius, half_height, up, kCylinderMargin)), cylinder(*owned) {
    box.setMargin(kBoxMargin);
  }
};

// Places the cylinder along direction u from the box so that Bullet's distance is `target`.
btTransform PlaceCylinderAt(const Shapes& s, const btTransform& X_WBox, const btTransform& X_WCyl,
                            const btVector3& u, double target) {
  return PlaceAt(s.box, X_WBox, s.cylinder, X_WCyl, u, target);
}

// How far a point lies outside the box's core (0 inside).
double OutsideBoxCore(const btBoxShape& box, const btTransform& X_WBox, const btVector3& p_W) {
  const btVector3 p = X_WBox.invXform(p_W);
  const btVector3& e = box.getHalfExtentsWithoutMargin();
  const btVector3 q(std::clamp(p.x(), -e.x(), e.x()), std::clamp(p.y(), -e.y(), e.y()),
                    std::clamp(p.z(), -e.z(), e.z()));
  return p.distance(q);
}
// Bullet's own answer is not exact: on a curved feature its GJK (3.24, double) stops on a
// degenerate simplex, here up to about 0.15 mm off (the certificate below shows which is
// right). So against Bullet the answer must be at least as good (never a larger distance,
// never a normal that separates less) and describe the same contact (within this).
constexpr double kBulletTol = 5e-4;

// Checks one answer: certified exact to kDistanceTol, and against Bullet's.
struct Check {
  double worst_vs_bullet = 0.0;
  // A cold run from an arbitrary axis may use up its iterations on a curved rim before it
  // certifies the distance; it then says kOverlap and the algorithm asks Bullet (the
  // contract). Where allowed, such deferrals are counted (and must stay rare), not failed;
  // every answer given must still be exact. (One pose of 2100 does so in the unoptimised
  // build, whose rounding differs; none in the release build.)
  bool may_defer = false;
  int checked = 0;
  int deferred = 0;
  void operator()(const Shapes& s, const btTransform& X_WBox, const btTransform& X_WCyl,
                  const BoxCylinderClosest& c, const char* what) {
    const Reference r = Bullet(s.cylinder, X_WCyl, s.box, X_WBox);  // B = box: box -> cylinder
    EXPECT_TRUE(r.has) << what;
    ++checked;
    if (may_defer && c.status == BoxCylinderClosest::Status::kOverlap &&
        c.iterations > gjk::kMaxIterations) {
      ++deferred;
      return;
    }
    EXPECT_EQ(c.status, BoxCylinderClosest::Status::kContact)
        << what << " d=" << r.distance << " after " << c.iterations << " support queries";
    if (c.status != BoxCylinderClosest::Status::kContact) return;
    EXPECT_NEAR(c.normal_W.length(), 1.0, 1e-12) << what;
    // The certificate. Lower bound: the separation of the two surfaces along the normal (from
    // the shapes' exact supports) can be no more than their distance. Upper bound: the distance
    // of the two witness points, once each is checked to lie in its core.
    const auto separation = [&](const btVector3& n) {
      return -Reach(s.cylinder, X_WCyl, -n) - Reach(s.box, X_WBox, n);
    };
    const double lower = separation(c.normal_W);
    const btVector3 on_cyl = c.on_first_W + c.normal_W * c.distance;
    const btVector3 core_box = c.on_first_W - c.normal_W * kBoxMargin;
    const btVector3 core_cyl = on_cyl + c.normal_W * kCylinderMargin;
    EXPECT_LT(OutsideBoxCore(s.box, X_WBox, core_box), 1e-12) << what;
    EXPECT_LT(OutsideCylinderCore(s.cylinder, X_WCyl, core_cyl), 1e-12) << what;
    const double upper = core_cyl.distance(core_box) - kMargins;
    EXPECT_NEAR(upper, c.distance, 1e-12) << what;
    EXPECT_LE(upper - lower, kDistanceTol) << what;
    // Both points are their shape's extreme along the normal.
    EXPECT_NEAR(c.on_first_W.dot(c.normal_W), Reach(s.box, X_WBox, c.normal_W), kOnSurfaceTol)
        << what;
    EXPECT_NEAR(on_cyl.dot(-c.normal_W), Reach(s.cylinder, X_WCyl, -c.normal_W), kOnSurfaceTol)
        << what;
    // Against Bullet: as good, and close.
    EXPECT_LE(c.distance, r.distance + kDistanceTol) << what;
    EXPECT_GE(lower, separation(r.normal) - kDistanceTol) << what;
    EXPECT_NEAR(c.distance, r.distance, kBulletTol) << what;
    worst_vs_bullet = std::max(worst_vs_bullet, std::abs(c.distance - r.distance));
  }
};

// Random poses, each solved cold: separated within reach, touching, and overlapping within
// the margins (the cores still apart), for a cylinder along each axis of its frame: z (the
// lift's btCylinderShapeZ) with every tenth pose exactly touching, then x and y (Bullet's
// btCylinderShapeX and btCylinderShape). Each stream of poses is drawn from its own seed, so
// that the axes' poses do not depend on one another's count.
TEST(BoxCylinderCollisionTest, MatchesBulletOnRandomPosesForEveryCylinderAxis) {
  struct Stream {
    unsigned seed;
    std::vector<int> ups;  // the cylinder's axes, one after the other
    int poses;             // per axis
    int touching_every;    // every so many poses exactly touching (0: none)
  };
  const char* const kAxisName[] = {"x", "y", "z"};
  Check check;
  check.may_defer = true;
  for (const Stream& stream : {Stream{11, {2}, 1500, 10}, Stream{17, {0, 1}, 300, 0}}) {
    std::mt19937_64 rng(stream.seed);
    std::uniform_real_distribution<double> extent(0.003, 0.03);
    std::uniform_real_distribution<double> gap(-0.9 * kMargins, kReach);
    std::normal_distribution<double> g(0.0, 1.0);
    for (int up : stream.ups) {
      for (int n = 0; n < stream.poses; ++n) {
        const Shapes s(btVector3(extent(rng), extent(rng), extent(rng)), 0.035, 0.06, up);
        const btTransform X_WBox = RandomPose(rng, 0.1);
        const btVector3 u = btVector3(g(rng), g(rng), g(rng)).normalized();
        const bool touching = stream.touching_every > 0 && n % stream.touching_every == 0;
        const double target = touching ? 0.0 : gap(rng);
        const btTransform X_WCyl = PlaceCylinderAt(s, X_WBox, RandomPose(rng, 0.0), u, target);
        btVector3 axis(0, 1, 0);
        const BoxCylinderClosest c =
            BoxCylinderDistance(s.box, X_WBox, s.cylinder, X_WCyl, kReach + 1e-3, &axis);
        check(s, X_WBox, X_WCyl, c, kAxisName[up]);
        if (HasFailure()) {
          ADD_FAILURE() << "up " << up << " pose " << n;
          return;
        }
      }
    }
  }
  RecordProperty("worst_distance_vs_bullet_m", std::to_string(check.worst_vs_bullet));
  EXPECT_LE(500 * check.deferred, check.checked)
      << check.deferred << " of " << check.checked << " cold runs deferred to Bullet";
}

// Faces laid against the cylinder (the grasp's usual contact): the closest points are a flat
// feature and the normal must be the face's, not merely close.
TEST(BoxCylinderCollisionTest, FaceContactsHaveTheFaceNormal) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> gap(-0.9 * kMargins, kReach);
  std::uniform_real_distribution<double> tilt(-0.3, 0.3);
  for (int n = 0; n < 300; ++n) {
    const Shapes s(btVector3(0.012, 0.02, 0.005), 0.035, 0.06);
    const btTransform X_WBox = RandomPose(rng, 0.1);
    // The cylinder's side or cap over the box's +z face.
    // (Exactly: any tilt moves the closest points to a box edge, off the flat feature.)
    btMatrix3x3 R;
    R.setEulerZYX(0.0, n % 3 == 0 ? (n % 2 == 0 ? 0.0 : M_PI) : M_PI / 2, 10 * tilt(rng));
    const btTransform X_BoxCyl(R, btVector3(0, 0, 0));
    const btVector3 up = X_WBox.getBasis().getColumn(2);
    const btTransform X_WCyl = PlaceCylinderAt(s, X_WBox, X_WBox * X_BoxCyl, up, gap(rng));
    btVector3 axis(0, 1, 0);
    const BoxCylinderClosest c =
        BoxCylinderDistance(s.box, X_WBox, s.cylinder, X_WCyl, kReach + 1e-3, &axis);
    Check{}(s, X_WBox, X_WCyl, c, "face");
    EXPECT_LT(c.normal_W.angle(up), kFlatNormalTol);
    if (HasFailure()) {
      ADD_FAILURE() << "pose " << n;
      return;
    }
  }
}

// A sequence of slightly moving poses, each warm-started from the last axis, as the algorithm
// runs step after step (the cylinder rolls and slides over the box, in and out of reach).
TEST(BoxCylinderCollisionTest, WarmStartedSequenceMatchesBullet) {
  std::mt19937_64 rng(13);
  std::normal_distribution<double> g(0.0, 1.0);
  int contacts = 0;
  Check check;
  for (int run = 0; run < 20; ++run) {
    const Shapes s(btVector3(0.01, 0.025, 0.006), 0.035, 0.06);
    btTransform X_WBox = RandomPose(rng, 0.1);
    const btVector3 u = btVector3(g(rng), g(rng), g(rng)).normalized();
    btTransform X_WCyl = PlaceCylinderAt(s, X_WBox, RandomPose(rng, 0.0), u, 0.0);
    btVector3 axis = X_WBox.invXform(X_WCyl.getOrigin());
    const btVector3 drift = btVector3(g(rng), g(rng), g(rng)) * 2e-5;
    const btVector3 spin = btVector3(g(rng), g(rng), g(rng)) * 2e-4;
    for (int step = 0; step < 100; ++step) {
      // Both bodies move together (the axis, kept in the box's frame, moves with it) and the
      // cylinder drifts and turns a little relative to the box.
      const btTransform M(btQuaternion(btVector3(0, 0, 1), 1e-2), btVector3(1e-3, 0, 0));
      X_WBox = M * X_WBox;
      const btQuaternion dq(spin.normalized(), spin.length());
      X_WCyl = M * btTransform(X_WCyl.getBasis() * btMatrix3x3(dq),
                               X_WCyl.getOrigin() + drift * std::sin(0.1 * step));
      const Reference r = Bullet(s.cylinder, X_WCyl, s.box, X_WBox);
      const BoxCylinderClosest c =
          BoxCylinderDistance(s.box, X_WBox, s.cylinder, X_WCyl, kReach, &axis);
      if (r.distance > kReach + 1e-6 || r.distance < -kMargins + 1e-5) {
        EXPECT_NE(c.status, BoxCylinderClosest::Status::kContact)
            << "run " << run << " step " << step << " d=" << r.distance;
        continue;
      }
      if (r.distance > kReach - 1e-6) continue;  // at the edge of reach either answer holds
      check(s, X_WBox, X_WCyl, c, "warm");
      ++contacts;
      if (HasFailure()) {
        ADD_FAILURE() << "run " << run << " step " << step;
        return;
      }
    }
  }
  EXPECT_GT(contacts, 500);  // the sequences do stay in contact mostly
}

// Beyond the margins the cores overlap: the algorithm hands the pair to Bullet's EPA.
TEST(BoxCylinderCollisionTest, OverlappingCoresAreLeftToBullet) {
  const Shapes s(btVector3(0.01, 0.02, 0.005), 0.035, 0.06);
  btTransform X_WBox = btTransform::getIdentity();
  btTransform X_WCyl(btQuaternion(btVector3(1, 0, 0), M_PI / 2),
                     btVector3(0, 0, 0.005 + 0.035 - 0.003));
  btVector3 axis(0, 1, 0);
  const BoxCylinderClosest c =
      BoxCylinderDistance(s.box, X_WBox, s.cylinder, X_WCyl, kReach, &axis);
  EXPECT_EQ(c.status, BoxCylinderClosest::Status::kOverlap);
}

// --- The algorithm in a dispatcher, against Bullet's convex-convex algorithm ---------------

using Pair = DispatcherPair<BoxCylinderCollisionAlgorithm>;

// Our manifold point against Bullet's (only approximate, see kBulletTol), against the core
// query's answer (exactly), and with each point on its own body's surface: a swap of the
// bodies would flip the normal or put a point on the other surface.
void ExpectSamePoint(const btManifoldPoint& ours, const btManifoldPoint& bullet,
                     const btCollisionObject& a, const btCollisionObject& b, bool box_is_a,
                     const Shapes& s, const btTransform& X_WBox, const btTransform& X_WCyl,
                     bool deep, const char* what) {
  const double tol = deep ? 1e-12 : kBulletTol;  // deep: Bullet's own computation
  EXPECT_NEAR(ours.getDistance(), bullet.getDistance(), tol) << what;
  EXPECT_LE(ours.getDistance(), bullet.getDistance() + kDistanceTol) << what;
  EXPECT_LT(ours.m_normalWorldOnB.distance(bullet.m_normalWorldOnB), deep ? 1e-12 : 0.1) << what;
  if (deep) {
    EXPECT_LT(ours.getPositionWorldOnA().distance(bullet.getPositionWorldOnA()), 1e-12) << what;
    EXPECT_LT(ours.getPositionWorldOnB().distance(bullet.getPositionWorldOnB()), 1e-12) << what;
  }
  // (Else the points may differ by millimetres where a box face or edge is nearly parallel to
  // the cylinder's side, Bullet's being the less accurate: they are checked below instead.)
  // Bullet's conventions: A = B + normal * distance, local points in each body's frame.
  EXPECT_LT(ours.getPositionWorldOnA().distance(ours.getPositionWorldOnB() +
                                                ours.m_normalWorldOnB * ours.getDistance()),
            1e-12)
      << what;
  EXPECT_LT(a.getWorldTransform()(ours.m_localPointA).distance(ours.getPositionWorldOnA()), 1e-12)
      << what;
  EXPECT_LT(b.getWorldTransform()(ours.m_localPointB).distance(ours.getPositionWorldOnB()), 1e-12)
      << what;
  if (deep) return;
  // The normal on B points towards A; the cores lie a margin inside each surface point.
  const btVector3 on_box = box_is_a ? ours.getPositionWorldOnA() : ours.getPositionWorldOnB();
  const btVector3 on_cyl = box_is_a ? ours.getPositionWorldOnB() : ours.getPositionWorldOnA();
  const btVector3 box_to_cyl = box_is_a ? -ours.m_normalWorldOnB : ours.m_normalWorldOnB;
  EXPECT_LT(OutsideBoxCore(s.box, X_WBox, on_box - box_to_cyl * kBoxMargin), 1e-12) << what;
  EXPECT_LT(OutsideCylinderCore(s.cylinder, X_WCyl, on_cyl + box_to_cyl * kCylinderMargin), 1e-12)
      << what;
  btVector3 axis(0, 1, 0);
  const BoxCylinderClosest c =
      BoxCylinderDistance(s.box, X_WBox, s.cylinder, X_WCyl, kReach, &axis);
  EXPECT_NEAR(c.distance, ours.getDistance(), 1e-10) << what;
  EXPECT_LT(c.normal_W.distance(box_to_cyl), 1e-3) << what;  // curved: see Check
}

// Whichever body comes first, and whether the box or the cylinder is a compound's child (the
// palm), the manifold holds the point Bullet's own algorithm puts there, in the same order.
TEST(BoxCylinderCollisionTest, ManifoldMatchesBulletInEveryOrder) {
  std::mt19937_64 rng(14);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> gap(-0.9 * kMargins, 0.0004);
  const Shapes s(btVector3(0.01, 0.025, 0.006), 0.035, 0.06);
  Pair bullet(false);
  Pair ours(true);
  int compared = 0;
  for (int n = 0; n < 200; ++n) {
    const btTransform X_WBox = RandomPose(rng, 0.1);
    const btVector3 u = btVector3(g(rng), g(rng), g(rng)).normalized();
    // Every fourth pose is deep (the fallback path).
    const double target = n % 4 == 0 ? -0.004 : gap(rng);
    const btTransform X_WCyl = PlaceCylinderAt(s, X_WBox, RandomPose(rng, 0.0), u, target);
    // As a compound's child at an offset, the other body a plain object.
    const btTransform X_ChildOffset = RandomPose(rng, 0.02);
    btCompoundShape compound_box(false);
    compound_box.addChildShape(X_ChildOffset, const_cast<btBoxShape*>(&s.box));
    btCompoundShape compound_cyl(false);
    compound_cyl.addChildShape(X_ChildOffset, const_cast<btCylinderShape*>(&s.cylinder));
    for (int variant = 0; variant < 3; ++variant) {
      PlacedObject box(&s.box, X_WBox);
      PlacedObject cylinder(&s.cylinder, X_WCyl);
      if (variant == 1) {
        box.setCollisionShape(&compound_box);
        box.setWorldTransform(X_WBox * X_ChildOffset.inverse());
      } else if (variant == 2) {
        cylinder.setCollisionShape(&compound_cyl);
        cylinder.setWorldTransform(X_WCyl * X_ChildOffset.inverse());
      }
      for (int order = 0; order < 2; ++order) {
        btCollisionObject* o0 = order == 0 ? &box : &cylinder;
        btCollisionObject* o1 = order == 0 ? &cylinder : &box;
        const std::vector<btManifoldPoint> want = bullet.Collide(o0, o1);
        const std::vector<btManifoldPoint> got = ours.Collide(o0, o1);
        ASSERT_EQ(got.size(), want.size()) << "pose " << n << " variant " << variant;
        if (want.empty()) continue;
        ASSERT_EQ(want.size(), 1u);
        // The manifold's body A is the one it was created for first: a compound's child is
        // always handed over first.
        const btCollisionObject* a = ours.last_body0;
        ASSERT_EQ(a, bullet.last_body0);
        const btCollisionObject* b = a == o0 ? o1 : o0;
        ExpectSamePoint(got[0], want[0], *a, *b, a == &box, s, X_WBox, X_WCyl, n % 4 == 0,
                        "manifold");
        EXPECT_EQ(got[0].getDistance() < 0, want[0].getDistance() < 0);
        ++compared;
        if (HasFailure()) {
          ADD_FAILURE() << "pose " << n << " variant " << variant << " order " << order;
          return;
        }
      }
    }
  }
  EXPECT_GT(compared, 1000);
}

// A box face along the cylinder's side: the contact line's two ends, clipped to the face, at
// their exact gaps (closed form), in either body order; moved on, the manifold keeps just the
// current two, each carrying the impulse of the point it replaces.
TEST(BoxCylinderCollisionTest, SidePatchIsTheClippedContactLine) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const btVector3 e(0.012, 0.02, 0.005);  // core half extents (margins added below)
  const double r = 0.035;
  const double h = 0.06;
  const Shapes s(e + btVector3(kBoxMargin, kBoxMargin, kBoxMargin), r + kCylinderMargin,
                 h + kCylinderMargin);
  for (int n = 0; n < 200; ++n) {
    // In the box's frame: the cylinder's axis in the face's plane at angle psi to x, tilted out
    // of it by phi about its perpendicular in the plane, its lowest generator over (x0, y0).
    const double psi = M_PI * unit(rng);
    const double phi = 1e-3 * unit(rng);
    const double gap0 = 0.0002 * (unit(rng) + 0.5);  // the gap under the generator's middle
    const double x0 = 0.01 * unit(rng);
    const double y0 = 0.01 * unit(rng);
    const btVector3 a(std::cos(psi) * std::cos(phi), std::sin(psi) * std::cos(phi), std::sin(phi));
    const btVector3 side = btVector3(0, 0, 1).cross(a).normalized();
    const btVector3 up = a.cross(side);  // in the cross-section, away from the face
    ASSERT_GT(up.z(), 0);
    const btVector3 foot(x0, y0, e.z() + kMargins + gap0);  // the generator's middle
    const btVector3 centre = foot + up * r;
    const btMatrix3x3 R(side.x(), up.x(), a.x(), side.y(), up.y(), a.y(), side.z(), up.z(), a.z());
    const btTransform X_BoxCyl(R, centre);
    const btTransform X_WBox = RandomPose(rng, 0.1);
    const btTransform X_WCyl = X_WBox * X_BoxCyl;
    // The closed form: the generator foot + t a, clipped to |x| <= ex, |y| <= ey.
    double t0 = -h;
    double t1 = h;
    for (int i = 0; i < 2; ++i) {
      if (std::abs(a[i]) < 1e-12) continue;
      double lo = (-e[i] - foot[i]) / a[i];
      double hi = (e[i] - foot[i]) / a[i];
      if (lo > hi) std::swap(lo, hi);
      t0 = std::max(t0, lo);
      t1 = std::min(t1, hi);
    }
    if (t1 - t0 < 1e-3) continue;  // the generator misses the face
    std::vector<btVector3> ends_on_box;
    std::vector<double> ends_gap;
    for (double t : {t0, t1}) {
      const btVector3 q = foot + a * t;
      ends_gap.push_back(q.z() - e.z() - kMargins);
      ends_on_box.push_back(X_WBox(btVector3(q.x(), q.y(), e.z() + kBoxMargin)));
    }
    PlacedObject box(&s.box, X_WBox);
    PlacedObject cylinder(&s.cylinder, X_WCyl);
    const btVector3 face_normal_W = X_WBox.getBasis().getColumn(2);
    for (int order = 0; order < 2; ++order) {
      Pair ours(true, /*patches=*/true);
      btCollisionObject* o0 = order == 0 ? &box : &cylinder;
      btCollisionObject* o1 = order == 0 ? &cylinder : &box;
      const std::vector<btManifoldPoint> got = ours.Collide(o0, o1);
      if (got.size() != 2u) {
        btVector3 axis(0, 1, 0);
        const BoxCylinderClosest c =
            BoxCylinderDistance(s.box, X_WBox, s.cylinder, X_WCyl, 0.01, &axis);
        const ContactPatch patch = BoxCylinderSidePatch(s.box, X_WBox, s.cylinder, X_WCyl, c);
        std::printf("closest d=%.9g n_Box=(%g %g %g) patch=%d ends %.9g %.9g t0=%g t1=%g gap0=%g\n",
                    c.distance, (c.normal_W * X_WBox.getBasis()).x(),
                    (c.normal_W * X_WBox.getBasis()).y(), (c.normal_W * X_WBox.getBasis()).z(),
                    patch.count, patch.points[0].distance, patch.points[1].distance, t0, t1, gap0);
      }
      ASSERT_EQ(got.size(), 2u) << "pose " << n << " order " << order;
      for (const btManifoldPoint& p : got) {
        const btVector3 on_box = order == 0 ? p.getPositionWorldOnA() : p.getPositionWorldOnB();
        const btVector3 normal_up = order == 0 ? -p.m_normalWorldOnB : p.m_normalWorldOnB;
        EXPECT_LT(normal_up.angle(face_normal_W), 1e-12);
        int match = on_box.distance(ends_on_box[0]) < on_box.distance(ends_on_box[1]) ? 0 : 1;
        EXPECT_LT(on_box.distance(ends_on_box[static_cast<std::size_t>(match)]), 1e-12);
        EXPECT_NEAR(p.getDistance(), ends_gap[static_cast<std::size_t>(match)], 1e-12);
      }
      EXPECT_GT(got[0].getPositionWorldOnB().distance(got[1].getPositionWorldOnB()), 1e-3);
    }
  }
}

// A box edge along the cylinder's side (a finger link rolled onto its edge): the edge's two
// ends, clipped to the box, each at its own gap and normal (closed form: a point's distance
// to the axis line), in either body order.
TEST(BoxCylinderCollisionTest, EdgePatchIsTheClippedEdge) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const btVector3 e(0.012, 0.006, 0.005);  // core half extents; the edge runs along x
  const double r = 0.035;
  const Shapes s(e + btVector3(kBoxMargin, kBoxMargin, kBoxMargin), r + kCylinderMargin,
                 0.06 + kCylinderMargin);
  Pair ours(true, /*patches=*/true);
  int checked = 0;
  for (int n = 0; n < 200; ++n) {
    // The cylinder's axis beside the (+y, +z) edge, at angle beta between the two faces'
    // normals (so the edge is nearest), skewed by up to 1 mrad.
    const double beta = 0.85 + 0.6 * unit(rng);
    const btVector3 out(0, std::cos(beta), std::sin(beta));
    const double gap = 0.0002 * (unit(rng) + 0.5);
    const btVector3 edge_mid(0.004 * unit(rng), e.y(), e.z());
    const btVector3 centre = edge_mid + out * (r + kMargins + gap);
    const btVector3 skew = btVector3(0, unit(rng), unit(rng)) * 1e-3;
    const btVector3 a = (btVector3(1, 0, 0) + skew).normalized();
    const btVector3 side = a.cross(out).normalized();
    const btVector3 up = side.cross(a);
    const btMatrix3x3 R(side.x(), up.x(), a.x(), side.y(), up.y(), a.y(), side.z(), up.z(), a.z());
    const btTransform X_WBox = RandomPose(rng, 0.1);
    const btTransform X_WCyl = X_WBox * btTransform(R, centre);
    // The closed form, in the box's frame.
    std::array<btVector3, 2> want_on_box;
    std::array<btVector3, 2> want_normal;
    std::array<double, 2> want_distance{};
    for (std::size_t end = 0; end < 2; ++end) {
      const btVector3 q(end == 0 ? -e.x() : e.x(), e.y(), e.z());
      const double to_axis = (q - centre).cross(a).length();
      const btVector3 foot = centre + a * (q - centre).dot(a);
      want_normal[end] = X_WBox.getBasis() * (foot - q).normalized();
      want_distance[end] = to_axis - r - kMargins;
      want_on_box[end] = X_WBox(q) + want_normal[end] * kBoxMargin;
    }
    PlacedObject box(&s.box, X_WBox);
    PlacedObject cylinder(&s.cylinder, X_WCyl);
    for (int order = 0; order < 2; ++order) {
      btCollisionObject* o0 = order == 0 ? &box : &cylinder;
      btCollisionObject* o1 = order == 0 ? &cylinder : &box;
      const std::vector<btManifoldPoint> got = ours.Collide(o0, o1);
      ASSERT_EQ(got.size(), 2u) << "pose " << n << " order " << order;
      for (const btManifoldPoint& p : got) {
        const btVector3 on_box = order == 0 ? p.getPositionWorldOnA() : p.getPositionWorldOnB();
        const btVector3 box_to_cyl = order == 0 ? -p.m_normalWorldOnB : p.m_normalWorldOnB;
        const std::size_t end =
            on_box.distance(want_on_box[0]) < on_box.distance(want_on_box[1]) ? 0 : 1;
        EXPECT_LT(on_box.distance(want_on_box[end]), 1e-12) << "pose " << n;
        EXPECT_LT(box_to_cyl.distance(want_normal[end]), 1e-12) << "pose " << n;
        EXPECT_NEAR(p.getDistance(), want_distance[end], 1e-12) << "pose " << n;
      }
      EXPECT_GT(got[0].getPositionWorldOnB().distance(got[1].getPositionWorldOnB()), 0.02);
      ++checked;
    }
    if (HasFailure()) return;
  }
  EXPECT_EQ(checked, 400);
}

// Sliding along the line, the patch replaces the manifold's points: two, never four, and
// those matched to earlier points keep their impulses (the solver's warm start).
TEST(BoxCylinderCollisionTest, PatchReplacesTheManifoldsPoints) {
  const btVector3 e(0.012, 0.02, 0.005);
  const Shapes s(e + btVector3(kBoxMargin, kBoxMargin, kBoxMargin), 0.035 + kCylinderMargin,
                 0.06 + kCylinderMargin);
  PlacedObject box(&s.box, btTransform::getIdentity());
  PlacedObject cylinder(&s.cylinder, btTransform::getIdentity());  // moved below
  Pair ours(true, /*patches=*/true);
  btCollisionAlgorithm* algorithm = nullptr;
  for (int step = 0; step < 50; ++step) {
    // Axis along y, lying across the face, creeping along x and sinking slightly.
    const double x = -0.005 + 2e-4 * step;
    const double z = e.z() + kMargins + 0.035 + 0.0002 - 1e-5 * step;
    cylinder.setWorldTransform(
        btTransform(btQuaternion(btVector3(1, 0, 0), M_PI / 2), btVector3(x, 0, z)));
    const std::vector<btManifoldPoint> got = ours.Collide(&box, &cylinder, &algorithm);
    ASSERT_EQ(got.size(), 2u) << "step " << step;
    for (const btManifoldPoint& p : got) {
      EXPECT_NEAR(p.getPositionWorldOnA().x(), x, 1e-12);
      EXPECT_NEAR(std::abs(p.getPositionWorldOnA().y()), e.y(), 1e-12);
      if (step > 0) {
        EXPECT_EQ(p.m_appliedImpulse, 1.0) << "step " << step;
      }
    }
    // Mark the impulses as the solver would leave them.
    btManifoldArray manifolds;
    algorithm->getAllContactManifolds(manifolds);
    ASSERT_EQ(manifolds.size(), 1);
    for (int i = 0; i < manifolds[0]->getNumContacts(); ++i)
      manifolds[0]->getContactPoint(i).m_appliedImpulse = 1.0;
  }
  algorithm->~btCollisionAlgorithm();
  ours.dispatcher->freeCollisionAlgorithm(algorithm);
}

}  // namespace
}  // namespace graspd::sim::detail
