// graspd/server/kinematic/hand_links.cpp: the BH8 link shapes from the hand model's link
// layout (server/hand/hand_links.h, shared with sim::HandArticulation).
#include "server/kinematic/hand_links.h"

#include <cmath>

#include "server/common/check.h"
#include "server/common/strings.h"

namespace graspd::kinematic {
namespace {

// A box given by its ranges along the axes of the frame it is placed in (X_AF).
LinkShape BoxFromRanges(const Eigen::Isometry3d& X_AF, const Eigen::Vector3d& lo,
                        const Eigen::Vector3d& hi) {
  LinkShape box;
  box.kind = ShapeKind::kBox;
  box.X_LS = X_AF * Eigen::Translation3d(0.5 * (lo + hi));
  box.half_extents = 0.5 * (hi - lo);
  box.bounding_radius_m = box.half_extents.norm();
  return box;
}

// Largest distance from p_LJ of any corner of the link's shapes (a cylinder by its bounding
// box, which holds it).
double ReachFrom(const std::vector<LinkShape>& shapes, const Eigen::Vector3d& p_LJ) {
  double reach = 0.0;
  for (const LinkShape& s : shapes) {
    const Eigen::Vector3d half = s.kind == ShapeKind::kBox
                                     ? s.half_extents
                                     : Eigen::Vector3d(s.radius_m, s.radius_m, s.half_height_m);
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner((c & 1) ? half.x() : -half.x(), (c & 2) ? half.y() : -half.y(),
                                   (c & 4) ? half.z() : -half.z());
      reach = std::max(reach, (s.X_LS * corner - p_LJ).norm());
    }
  }
  return reach;
}

}  // namespace

HandLinkGeometry HandLinkGeometry::FromModel(const hand::BarrettHandModel& model,
                                             const LinkGeometrySettings& settings) {
  hand::CheckLinkShapeSettings(settings, "LinkGeometrySettings");
  return HandLinkGeometry(model, settings);
}

HandLinkGeometry::HandLinkGeometry(const hand::BarrettHandModel& model,
                                   const LinkGeometrySettings& settings)
    : model_(model), settings_(settings) {
  const hand::HandLinkLayout layout = hand::ComputeHandLinkLayout(model, settings);
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const hand::LinkLayout& from = layout.links[i];
    LinkGeometry& to = links_[i];
    to.link = from.link;
    to.X_HL_home = from.X_HL_home;
    if (from.link == HandLink::kPalm) {
      LinkShape cylinder;
      cylinder.kind = ShapeKind::kCylinder;
      cylinder.radius_m = layout.palm_cylinder_radius_m;
      cylinder.half_height_m = layout.palm_cylinder_half_height_m;
      cylinder.X_LS.translation() = layout.p_HCylinder;
      cylinder.bounding_radius_m = std::hypot(cylinder.radius_m, cylinder.half_height_m);
      to.shapes.push_back(cylinder);
    }
    for (const hand::LinkBoxRanges& box : from.boxes)
      to.shapes.push_back(BoxFromRanges(box.X_LF, box.lo, box.hi));
  }

  for (LinkGeometry& link : links_) {
    // L's origin is the joint each moving link turns about (J2, J3, the spread point).
    link.p_LJ = Eigen::Vector3d::Zero();
    link.reach_from_joint_m = ReachFrom(link.shapes, link.p_LJ);
    for (const LinkShape& s : link.shapes) {
      GRASPD_INVARIANT(s.kind == ShapeKind::kCylinder ? s.radius_m > 0 && s.half_height_m > 0
                                                      : (s.half_extents.array() > 0.0).all(),
                       Cat(HandLinkName(link.link), " has an empty shape"));
    }
  }
}

void ComputeLinkPoses(const HandLinkGeometry& geometry, const hand::HandKinematics& kinematics,
                      LinkPoses& X_HL) {
  X_HL[0] = Eigen::Isometry3d::Identity();
  for (int i = 1; i < kHandLinkCount; ++i) {
    const auto link = static_cast<HandLink>(i);
    const hand::FingerKinematics& fk = kinematics[FingerOf(link)];
    X_HL[static_cast<std::size_t>(i)] =
        fk.link_motor[static_cast<std::size_t>(LinkLevel(link))].ToIsometry() *
        geometry.link(link).X_HL_home;
  }
}

LinkPoses ComputeLinkPoses(const HandLinkGeometry& geometry, const hand::HandState& state) {
  hand::HandKinematics kinematics;
  hand::ComputeHandKinematics(geometry.model(), state, kinematics);
  LinkPoses X_HL;
  ComputeLinkPoses(geometry, kinematics, X_HL);
  return X_HL;
}

}  // namespace graspd::kinematic
