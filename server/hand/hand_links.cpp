// graspd/server/hand/hand_links.cpp: the BH8 link names, mappings, frames and box ranges.
#include "server/hand/hand_links.h"

#include <cmath>

#include "server/common/check.h"
#include "server/common/strings.h"

namespace graspd::hand {
namespace {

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

HandLink KnuckleLink(Finger finger) {
  switch (finger) {
    case Finger::kF1:
      return HandLink::kF1Knuckle;
    case Finger::kF2:
      return HandLink::kF2Knuckle;
    case Finger::kF3:
      return HandLink::kPalm;
  }
  return HandLink::kPalm;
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

void CheckLinkShapeSettings(const LinkShapeSettings& settings, std::string_view owner) {
  const auto check_length = [owner](double value, const char* name) {
    GRASPD_CHECK_ARG(
        std::isfinite(value) && value > 0.0,
        Cat(owner, ".", name, " = ", value, ": must be a positive finite length in metres"));
  };
  check_length(settings.palm_height_m, "palm_height_m");
  GRASPD_CHECK_ARG(std::isfinite(settings.palm_surface_above_joints_m),
                   Cat(owner, ".palm_surface_above_joints_m must be finite"));
  check_length(settings.clevis_inner_length_m, "clevis_inner_length_m");
  check_length(settings.clevis_depth_m, "clevis_depth_m");
  GRASPD_CHECK_ARG(
      std::isfinite(settings.link_behind_joint_m) && settings.link_behind_joint_m >= 0.0,
      Cat(owner, ".link_behind_joint_m must be finite and >= 0"));
}

double PalmSurfaceZ(const BarrettHandModel& model, const LinkShapeSettings& settings) {
  return model.kinematics().dw + settings.palm_surface_above_joints_m;
}

HandLinkLayout ComputeHandLinkLayout(const BarrettHandModel& model,
                                     const LinkShapeSettings& settings) {
  const KinematicParameters& k = model.kinematics();
  const HandBodies& bodies = model.bodies();
  const double prox_half_thickness = 0.5 * bodies.proximal_link.thickness;

  HandLinkLayout out;
  for (int i = 0; i < kHandLinkCount; ++i)
    out.links[static_cast<std::size_t>(i)].link = static_cast<HandLink>(i);
  out.palm_cylinder_radius_m = bodies.palm_radius;
  out.palm_cylinder_half_height_m = 0.5 * settings.palm_height_m;
  out.p_HCylinder =
      Eigen::Vector3d(0.0, 0.0, PalmSurfaceZ(model, settings) - 0.5 * settings.palm_height_m);

  LinkLayout& palm = out.links[0];
  for (Finger f : kFingers) {
    const FingerGeometry& g = model.finger(f);
    const Eigen::Vector3d x1 = g.proximal_joint.Euclidean();
    const Eigen::Vector3d x2 = g.distal_joint.Euclidean();
    const Eigen::Vector3d x3 = g.distal_link_end.Euclidean();

    // The knuckle's clevis, in a frame K at the spread point with x = u and z = the spread
    // axis (+Z for F3, which has no spread axis).
    const Eigen::Vector3d clevis_z = g.has_spread ? g.spread_direction : Eigen::Vector3d::UnitZ();
    const Eigen::Isometry3d X_HK = Frame(g.spread_point, g.radial, clevis_z);
    const double sz = clevis_z.z();  // +1 or -1: the clevis's H-z range in K coordinates
    const double z_lo = sz > 0 ? -settings.clevis_depth_m : -prox_half_thickness;
    const double z_hi = sz > 0 ? prox_half_thickness : settings.clevis_depth_m;
    LinkBoxRanges clevis;
    clevis.lo =
        Eigen::Vector3d(k.a1 - settings.clevis_inner_length_m, -0.5 * bodies.knuckle.width, z_lo);
    clevis.hi = Eigen::Vector3d(k.a1 + prox_half_thickness, 0.5 * bodies.knuckle.width, z_hi);
    if (g.has_spread) {
      LinkLayout& kn = out.links[static_cast<std::size_t>(KnuckleLink(f))];
      kn.X_HL_home = X_HK;
      kn.boxes = {clevis};
    } else {
      clevis.X_LF = X_HK;  // fixed to the palm, whose L is H
      palm.boxes.push_back(clevis);
    }

    LinkLayout& prox = out.links[static_cast<std::size_t>(ProximalLink(f))];
    prox.X_HL_home = Frame(x1, x2 - x1, g.proximal_axis.Direction());
    LinkBoxRanges prox_box;
    prox_box.lo = Eigen::Vector3d(-settings.link_behind_joint_m, -prox_half_thickness,
                                  -0.5 * bodies.proximal_link.width);
    prox_box.hi = Eigen::Vector3d(bodies.proximal_link.length, prox_half_thickness,
                                  0.5 * bodies.proximal_link.width);
    prox.boxes = {prox_box};

    LinkLayout& dist = out.links[static_cast<std::size_t>(DistalLink(f))];
    dist.X_HL_home = Frame(x2, x3 - x2, g.distal_axis.Direction());
    LinkBoxRanges dist_box;
    dist_box.lo =
        Eigen::Vector3d(-settings.link_behind_joint_m, -0.5 * bodies.distal_link.thickness,
                        -0.5 * bodies.distal_link.width);
    dist_box.hi = Eigen::Vector3d(bodies.distal_link.length, 0.5 * bodies.distal_link.thickness,
                                  0.5 * bodies.distal_link.width);
    dist.boxes = {dist_box};
  }
  return out;
}

}  // namespace graspd::hand
