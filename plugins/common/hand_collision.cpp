// graspd/plugins/common/hand_collision.cpp: CheckHandCollision.
#include "plugins/common/hand_collision.h"

#include <cmath>
#include <numbers>

#include "server/common/strings.h"
#include "server/hand/kinematics.h"
#include "server/kinematic/hand_clearance.h"

namespace graspd::styles {
namespace {

constexpr const char* kLinkNames[3] = {"knuckle", "proximal link", "distal link"};

struct Probe {
  const geometry::ObjectModel& object;
  const Eigen::Isometry3d& X_OH;
  Eigen::Vector3d centre_O;
  double reach2;  // squared bounding-sphere radius plus tolerance
  HandCollision result;

  void Test(const Eigen::Vector3d& p_H, const std::string_view where) {
    const Eigen::Vector3d p_O = X_OH * p_H;
    if ((p_O - centre_O).squaredNorm() > reach2) return;
    const double d = object.SignedDistance(p_O);
    if (d < result.deepest_m) {
      result.deepest_m = d;
      result.where = std::string(where);
    }
  }
};

}  // namespace

std::vector<Eigen::Vector3d> PalmDiskPoints_H(const hand::BarrettHandModel& model, int rings,
                                              int points_per_ring) {
  const double z = model.kinematics().dw;
  const double radius = model.bodies().palm_radius;
  std::vector<Eigen::Vector3d> points{{0.0, 0.0, z}};
  for (int r = 1; r <= rings; ++r) {
    const double rho = radius * r / rings;
    for (int i = 0; i < points_per_ring; ++i) {
      // Rings staggered by half a step so that the points do not line up radially.
      const double a = 2.0 * std::numbers::pi * (i + 0.5 * (r % 2)) / points_per_ring;
      points.emplace_back(rho * std::cos(a), rho * std::sin(a), z);
    }
  }
  return points;
}

HandCollision CheckHandCollision(const geometry::ObjectModel& object,
                                 const hand::BarrettHandModel& model, const hand::HandState& state,
                                 const Eigen::Isometry3d& X_OH,
                                 const HandCollisionOptions& options) {
  const geometry::BoundingSphere& sphere = object.bounding_sphere();
  const double reach = sphere.radius_m + options.tolerance_m;
  Probe probe{object, X_OH, sphere.p_OC, reach * reach, {}};

  if (options.check_palm) {
    for (const Eigen::Vector3d& p :
         PalmDiskPoints_H(model, options.palm_rings, options.palm_points_per_ring)) {
      probe.Test(p, "palm");
    }
  }
  hand::HandKinematics k;
  hand::ComputeHandKinematics(model, state, k);
  const int n = std::max(2, options.points_per_link);
  for (hand::Finger f : hand::kFingers) {
    const hand::FingerKinematics& fk = k[f];
    const Eigen::Vector3d chain[4] = {model.finger(f).spread_point, fk.proximal_joint.Euclidean(),
                                      fk.distal_joint.Euclidean(), fk.distal_link_end.Euclidean()};
    for (int link = 0; link < 3; ++link) {
      const std::string where = Cat(hand::FingerName(f), " ", kLinkNames[link]);
      for (int i = 0; i < n; ++i) {
        // The knuckle's first point is on the palm disk, tested above.
        if (link == 0 && i == 0) continue;
        const double u = static_cast<double>(i) / (n - 1);
        probe.Test((1.0 - u) * chain[link] + u * chain[link + 1], where);
      }
    }
  }
  probe.result.colliding = probe.result.deepest_m < -options.tolerance_m;
  return probe.result;
}

struct ApproachChecker::Parts {
  std::shared_ptr<const kinematic::KinematicHand> hand;
  std::shared_ptr<const kinematic::CollisionObject> object;
};

ApproachChecker::ApproachChecker(const geometry::ObjectModel& object,
                                 const hand::BarrettHandModel& model)
    : parts_(std::make_unique<Parts>()) {
  parts_->hand = kinematic::KinematicHand::Create(model);
  // Non-owning: the request owns the object for longer than the checker lives.
  parts_->object = kinematic::CollisionObject::Create(
      std::shared_ptr<const geometry::ObjectModel>(std::shared_ptr<void>(), &object));
}

ApproachChecker::~ApproachChecker() = default;

HandCollision ApproachChecker::Check(double spread_rad, const Eigen::Isometry3d& X_OH,
                                     const HandCollisionOptions& options) const {
  hand::HandState open;
  open.spread = spread_rad;
  kinematic::ClearanceOptions clearance;
  clearance.compute_distance = false;  // overlap and depth only: microseconds on a mesh
  clearance.links[static_cast<std::size_t>(kinematic::HandLink::kPalm)] = options.check_palm;
  const kinematic::HandClearance c =
      kinematic::ComputeHandClearance(*parts_->hand, *parts_->object, open, X_OH, clearance);
  HandCollision out;
  if (c.colliding) {
    out.deepest_m = -c.penetration_m;
    out.where = std::string(kinematic::HandLinkName(c.deepest_link));
  }
  out.colliding = c.colliding && c.penetration_m > options.tolerance_m;
  return out;
}

}  // namespace graspd::styles
