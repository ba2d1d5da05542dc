// graspd/server/kinematic/hand_links.cpp: the BH8 link shapes from the hand model (the
// construction of sim::HandArticulation, without its masses and Bullet frames).
#include "server/kinematic/hand_links.h"

#include <cmath>

#include "server/common/check.h"
#include "server/common/strings.h"

namespace graspd::kinematic {
namespace {

using hand::Finger;

void CheckLength(double value, const char* name) {
  GRASPD_CHECK_ARG(std::isfinite(value) && value > 0.0,
                   Cat("LinkGeometrySettings.", name, " = ", value,
                       ": must be a positive finite length in metres"));
}

// A right-handed frame with origin o, z along `z` and x along `x` made orthogonal to it.
Eigen::Isometry3d Frame(const Eigen::Vector3d& o, const Eigen::Vector3d& x,
                        const Eigen::Vector3d& z) {
  const Eigen::Vector3d zu = z.normalized();
  const Eigen::Vector3d xu = (x - x.dot(zu) * zu).normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = xu;
  X.linear().col(1) = zu.cross(xu);
  X.linear().col(2) = zu;
  X.translation() = o;
  return X;
}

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

std::string_view HandLinkName(HandLink link) {
  switch (link) {
    case HandLink::kPalm:
      return "palm";
    case HandLink::kF1Knuckle:
      return "F1 knuckle";
    case HandLink::kF1Proximal:
      return "F1 proximal";
    case HandLink::kF1Distal:
      return "F1 distal";
    case HandLink::kF2Knuckle:
      return "F2 knuckle";
    case HandLink::kF2Proximal:
      return "F2 proximal";
    case HandLink::kF2Distal:
      return "F2 distal";
    case HandLink::kF3Proximal:
      return "F3 proximal";
    case HandLink::kF3Distal:
      return "F3 distal";
  }
  return "unknown link";
}

HandLink ProximalLink(Finger finger) {
  switch (finger) {
    case Finger::kF1:
      return HandLink::kF1Proximal;
    case Finger::kF2:
      return HandLink::kF2Proximal;
    case Finger::kF3:
      return HandLink::kF3Proximal;
  }
  return HandLink::kF3Proximal;
}

HandLink DistalLink(Finger finger) {
  return static_cast<HandLink>(static_cast<int>(ProximalLink(finger)) + 1);
}

Finger FingerOf(HandLink link) {
  switch (link) {
    case HandLink::kF1Knuckle:
    case HandLink::kF1Proximal:
    case HandLink::kF1Distal:
      return Finger::kF1;
    case HandLink::kF2Knuckle:
    case HandLink::kF2Proximal:
    case HandLink::kF2Distal:
      return Finger::kF2;
    default:
      return Finger::kF3;
  }
}

int LinkLevel(HandLink link) {
  switch (link) {
    case HandLink::kF1Proximal:
    case HandLink::kF2Proximal:
    case HandLink::kF3Proximal:
      return 1;
    case HandLink::kF1Distal:
    case HandLink::kF2Distal:
    case HandLink::kF3Distal:
      return 2;
    default:
      return 0;
  }
}

HandLinkGeometry HandLinkGeometry::FromModel(const hand::BarrettHandModel& model,
                                             const LinkGeometrySettings& settings) {
  CheckLength(settings.palm_height_m, "palm_height_m");
  GRASPD_CHECK_ARG(std::isfinite(settings.palm_surface_above_joints_m),
                   "LinkGeometrySettings.palm_surface_above_joints_m must be finite");
  CheckLength(settings.clevis_inner_length_m, "clevis_inner_length_m");
  CheckLength(settings.clevis_depth_m, "clevis_depth_m");
  GRASPD_CHECK_ARG(
      std::isfinite(settings.link_behind_joint_m) && settings.link_behind_joint_m >= 0.0,
      "LinkGeometrySettings.link_behind_joint_m must be finite and >= 0");
  return HandLinkGeometry(model, settings);
}

HandLinkGeometry::HandLinkGeometry(const hand::BarrettHandModel& model,
                                   const LinkGeometrySettings& settings)
    : model_(model), settings_(settings) {
  const hand::KinematicParameters& k = model.kinematics();
  const hand::HandBodies& bodies = model.bodies();
  const double prox_half_thickness = 0.5 * bodies.proximal_link.thickness;

  LinkGeometry& palm = links_[0];
  palm.link = HandLink::kPalm;
  {
    LinkShape cylinder;
    cylinder.kind = ShapeKind::kCylinder;
    cylinder.radius_m = bodies.palm_radius;
    cylinder.half_height_m = 0.5 * settings.palm_height_m;
    const double top = k.dw + settings.palm_surface_above_joints_m;
    cylinder.X_LS.translation() = Eigen::Vector3d(0.0, 0.0, top - cylinder.half_height_m);
    cylinder.bounding_radius_m = std::hypot(cylinder.radius_m, cylinder.half_height_m);
    palm.shapes.push_back(cylinder);
  }

  for (Finger f : hand::kFingers) {
    const hand::FingerGeometry& g = model.finger(f);
    const Eigen::Vector3d x1 = g.proximal_joint.Euclidean();
    const Eigen::Vector3d x2 = g.distal_joint.Euclidean();
    const Eigen::Vector3d x3 = g.distal_link_end.Euclidean();

    // The clevis, in a frame K at the spread point with x = u and z = the spread axis (+Z for
    // F3): the same ranges as HandArticulation's.
    const Eigen::Vector3d clevis_z = g.has_spread ? g.spread_direction : Eigen::Vector3d::UnitZ();
    const Eigen::Isometry3d X_HK = Frame(g.spread_point, g.radial, clevis_z);
    const double sz = clevis_z.z();
    const double z_lo = sz > 0 ? -settings.clevis_depth_m : -prox_half_thickness;
    const double z_hi = sz > 0 ? prox_half_thickness : settings.clevis_depth_m;
    const Eigen::Vector3d clevis_lo(k.a1 - settings.clevis_inner_length_m,
                                    -0.5 * bodies.knuckle.width, z_lo);
    const Eigen::Vector3d clevis_hi(k.a1 + prox_half_thickness, 0.5 * bodies.knuckle.width, z_hi);
    if (g.has_spread) {
      const HandLink knuckle = f == Finger::kF1 ? HandLink::kF1Knuckle : HandLink::kF2Knuckle;
      LinkGeometry& kn = links_[static_cast<std::size_t>(knuckle)];
      kn.link = knuckle;
      kn.X_HL_home = X_HK;
      kn.shapes = {BoxFromRanges(Eigen::Isometry3d::Identity(), clevis_lo, clevis_hi)};
    } else {
      palm.shapes.push_back(BoxFromRanges(X_HK, clevis_lo, clevis_hi));
    }

    LinkGeometry& prox = links_[static_cast<std::size_t>(ProximalLink(f))];
    prox.link = ProximalLink(f);
    prox.X_HL_home = Frame(x1, x2 - x1, g.proximal_axis.Direction());
    prox.shapes = {
        BoxFromRanges(Eigen::Isometry3d::Identity(),
                      Eigen::Vector3d(-settings.link_behind_joint_m, -prox_half_thickness,
                                      -0.5 * bodies.proximal_link.width),
                      Eigen::Vector3d(bodies.proximal_link.length, prox_half_thickness,
                                      0.5 * bodies.proximal_link.width))};

    LinkGeometry& dist = links_[static_cast<std::size_t>(DistalLink(f))];
    dist.link = DistalLink(f);
    dist.X_HL_home = Frame(x2, x3 - x2, g.distal_axis.Direction());
    dist.shapes = {BoxFromRanges(
        Eigen::Isometry3d::Identity(),
        Eigen::Vector3d(-settings.link_behind_joint_m, -0.5 * bodies.distal_link.thickness,
                        -0.5 * bodies.distal_link.width),
        Eigen::Vector3d(bodies.distal_link.length, 0.5 * bodies.distal_link.thickness,
                        0.5 * bodies.distal_link.width))};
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
