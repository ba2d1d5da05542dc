// graspd/server/sim/hand_articulation.cpp: the BH8 link tree from the hand model (its frames
// and boxes from hand::ComputeHandLinkLayout).
#include "server/sim/hand_articulation.h"

#include <cmath>

#include "server/common/check.h"
#include "server/common/strings.h"
#include "server/hand/kinematics.h"

namespace graspd::sim {
namespace {

using hand::Finger;

// A box given by its ranges along the axes of its frame F; returns it in F coordinates.
CollisionBox BoxFromRanges(const hand::LinkBoxRanges& ranges) {
  CollisionBox box;
  box.p_BC = 0.5 * (ranges.lo + ranges.hi);
  box.half_extents = 0.5 * (ranges.hi - ranges.lo);
  return box;
}

Eigen::Vector3d BoxInertia(double mass, const Eigen::Vector3d& half) {
  const Eigen::Vector3d full = 2.0 * half;
  return mass / 12.0 *
         Eigen::Vector3d(full.y() * full.y() + full.z() * full.z(),
                         full.x() * full.x() + full.z() * full.z(),
                         full.x() * full.x() + full.y() * full.y());
}

// Puts the body frame at the centre of the first (main) box, with L's axes, and re-expresses
// every box in it.
void PlaceBody(LinkDescription& link) {
  const Eigen::Vector3d p_LB = link.boxes.front().p_BC;
  link.X_HB = link.X_HL * Eigen::Translation3d(p_LB);
  for (CollisionBox& box : link.boxes)
    box.p_BC -= p_LB;
  link.inertia_B = BoxInertia(link.mass_kg, link.boxes.front().half_extents);
}

}  // namespace

HandArticulation HandArticulation::FromModel(const hand::BarrettHandModel& model,
                                             const HandBodySettings& settings) {
  hand::CheckLinkShapeSettings(settings, "HandBodySettings");
  GRASPD_CHECK_ARG(std::isfinite(settings.rotor_inertia_kg_m2) && settings.rotor_inertia_kg_m2 >= 0,
                   "HandBodySettings.rotor_inertia_kg_m2 must be finite and >= 0");
  GRASPD_CHECK_ARG(
      std::isfinite(settings.margin_m) && settings.margin_m > 0.0 && settings.margin_m <= 0.001,
      Cat("HandBodySettings.margin_m = ", settings.margin_m, ": must lie in (0, 0.001] m"));
  return HandArticulation(model, settings);
}

HandArticulation::HandArticulation(const hand::BarrettHandModel& model,
                                   const HandBodySettings& settings)
    : model_(model), settings_(settings) {
  const hand::HandBodies& bodies = model.bodies();
  const hand::JointLimits& limits = model.limits();
  const hand::Drivetrain& drive = model.drivetrain();
  const double rotor = settings.rotor_inertia_kg_m2;
  const hand::HandLinkLayout layout = hand::ComputeHandLinkLayout(model, settings);
  // The frame and boxes of a moving link, whose boxes lie along L's axes.
  const auto place = [&](LinkDescription& link, HandLink which) {
    const hand::LinkLayout& from = layout.links[static_cast<std::size_t>(which)];
    link.link = which;
    link.X_HL = from.X_HL_home;
    link.boxes.clear();
    for (const hand::LinkBoxRanges& box : from.boxes)
      link.boxes.push_back(BoxFromRanges(box));
  };

  // Palm: B = H; the base cylinder and F3's fixed clevis (F3 has no spread joint).
  LinkDescription& palm = links_[0];
  palm.link = HandLink::kPalm;
  palm.mass_kg = bodies.palm_mass;
  palm.cylinder_radius_m = layout.palm_cylinder_radius_m;
  palm.cylinder_half_height_m = layout.palm_cylinder_half_height_m;
  palm.p_HCylinder = layout.p_HCylinder;
  {
    const double r = bodies.palm_radius, h = settings.palm_height_m, m = bodies.palm_mass;
    const double ixx = m * (3.0 * r * r + h * h) / 12.0;
    palm.inertia_B = Eigen::Vector3d(ixx, ixx, 0.5 * m * r * r);
  }
  for (const hand::LinkBoxRanges& ranges : layout.links[0].boxes) {
    // F3's clevis is part of the palm body (B = H), axis-aligned in H.
    const CollisionBox clevis = BoxFromRanges(ranges);
    CollisionBox fixed = clevis;
    fixed.p_BC = ranges.X_LF * clevis.p_BC;
    fixed.half_extents = (ranges.X_LF.linear() * clevis.half_extents).cwiseAbs();
    palm.boxes.push_back(fixed);
  }

  for (Finger f : hand::kFingers) {
    const hand::FingerGeometry& g = model.finger(f);
    const HandLink proximal = hand::ProximalLink(f), distal = hand::DistalLink(f);

    if (g.has_spread) {
      const HandLink knuckle = hand::KnuckleLink(f);
      LinkDescription& kn = links_[static_cast<int>(knuckle)];
      place(kn, knuckle);
      kn.parent = HandLink::kPalm;
      kn.finger = f;
      kn.p_HJ = g.spread_point;
      kn.axis_H = g.spread_axis.Direction().normalized();
      kn.lower = limits.spread_lower;
      kn.upper = limits.spread_upper;
      kn.mass_kg = bodies.knuckle.mass;
      kn.armature_kg_m2 = rotor * drive.spread_ratio * drive.spread_ratio;
      PlaceBody(kn);
    }

    LinkDescription& prox = links_[static_cast<int>(proximal)];
    place(prox, proximal);
    prox.parent = g.has_spread ? hand::KnuckleLink(f) : HandLink::kPalm;
    prox.finger = f;
    prox.p_HJ = g.proximal_joint.Euclidean();
    prox.axis_H = g.proximal_axis.Direction().normalized();
    prox.lower = limits.proximal_lower;
    prox.upper = limits.proximal_upper;
    prox.mass_kg = bodies.proximal_link.mass;
    prox.armature_kg_m2 = rotor * drive.proximal_ratio * drive.proximal_ratio;
    PlaceBody(prox);

    LinkDescription& dist = links_[static_cast<int>(distal)];
    place(dist, distal);
    dist.parent = proximal;
    dist.finger = f;
    dist.p_HJ = g.distal_joint.Euclidean();
    dist.axis_H = g.distal_axis.Direction().normalized();
    dist.lower = limits.distal_lower;
    dist.upper = limits.distal_upper;
    dist.mass_kg = bodies.distal_link.mass;
    dist.armature_kg_m2 = rotor * drive.distal_drive_ratio * drive.distal_drive_ratio;
    PlaceBody(dist);
  }

  for (const LinkDescription& link : links_) {
    GRASPD_INVARIANT(link.mass_kg > 0.0, Cat(HandLinkName(link.link), " has no mass"));
  }
}

double HandArticulation::palm_surface_z() const {
  return hand::PalmSurfaceZ(model_, settings_);
}

double HandArticulation::JointAngle(HandLink link, const hand::HandState& state) {
  switch (link) {
    case HandLink::kPalm:
      return 0.0;
    case HandLink::kF1Knuckle:
    case HandLink::kF2Knuckle:
      return state.spread;
    case HandLink::kF1Proximal:
      return state.proximal[0];
    case HandLink::kF1Distal:
      return state.distal[0];
    case HandLink::kF2Proximal:
      return state.proximal[1];
    case HandLink::kF2Distal:
      return state.distal[1];
    case HandLink::kF3Proximal:
      return state.proximal[2];
    case HandLink::kF3Distal:
      return state.distal[2];
  }
  return 0.0;
}

std::array<Eigen::Isometry3d, kHandLinkCount> CgaLinkPoses(const HandArticulation& hand,
                                                           const hand::HandState& state) {
  hand::HandKinematics kin;
  hand::ComputeHandKinematics(hand.model(), state, kin);
  std::array<Eigen::Isometry3d, kHandLinkCount> out;
  out[0] = Eigen::Isometry3d::Identity();
  for (int i = 1; i < kHandLinkCount; ++i) {
    const LinkDescription& link = hand.links()[static_cast<std::size_t>(i)];
    const hand::FingerKinematics& fk = kin[link.finger];
    const int level = hand::LinkLevel(link.link);
    out[static_cast<std::size_t>(i)] =
        fk.link_motor[static_cast<std::size_t>(level)].ToIsometry() * link.X_HL;
  }
  return out;
}

}  // namespace graspd::sim
