// graspd/server/sim/hand_articulation.cpp: the BH8 link tree from the hand model.
#include "server/sim/hand_articulation.h"

#include <cmath>

#include "server/common/check.h"
#include "server/common/strings.h"
#include "server/hand/kinematics.h"

namespace graspd::sim {
namespace {

using hand::Finger;

void CheckLength(double value, const char* name) {
  GRASPD_CHECK_ARG(
      std::isfinite(value) && value > 0.0,
      Cat("HandBodySettings.", name, " = ", value, ": must be a positive finite length in metres"));
}

// A right-handed frame with origin o, x along `x` and z along `z` (z is kept, x is made
// orthogonal to it).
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

// A box given by its ranges along the reference frame L's axes; returns it in L coordinates.
CollisionBox BoxFromRanges(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  CollisionBox box;
  box.p_BC = 0.5 * (lo + hi);
  box.half_extents = 0.5 * (hi - lo);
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

HandLink KnuckleOf(Finger f) {
  return f == Finger::kF1 ? HandLink::kF1Knuckle : HandLink::kF2Knuckle;
}
HandLink ProximalOf(Finger f) {
  switch (f) {
    case Finger::kF1:
      return HandLink::kF1Proximal;
    case Finger::kF2:
      return HandLink::kF2Proximal;
    case Finger::kF3:
      return HandLink::kF3Proximal;
  }
  return HandLink::kF3Proximal;
}
HandLink DistalOf(Finger f) {
  return static_cast<HandLink>(static_cast<int>(ProximalOf(f)) + 1);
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

HandArticulation HandArticulation::FromModel(const hand::BarrettHandModel& model,
                                             const HandBodySettings& settings) {
  CheckLength(settings.palm_height_m, "palm_height_m");
  GRASPD_CHECK_ARG(std::isfinite(settings.palm_surface_above_joints_m),
                   "HandBodySettings.palm_surface_above_joints_m must be finite");
  CheckLength(settings.clevis_inner_length_m, "clevis_inner_length_m");
  CheckLength(settings.clevis_depth_m, "clevis_depth_m");
  GRASPD_CHECK_ARG(std::isfinite(settings.link_behind_joint_m) && settings.link_behind_joint_m >= 0,
                   "HandBodySettings.link_behind_joint_m must be finite and >= 0");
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
  const hand::KinematicParameters& k = model.kinematics();
  const hand::HandBodies& bodies = model.bodies();
  const hand::JointLimits& limits = model.limits();
  const double prox_half_thickness = 0.5 * bodies.proximal_link.thickness;
  const hand::Drivetrain& drive = model.drivetrain();
  const double rotor = settings.rotor_inertia_kg_m2;

  // Palm: B = H; the base cylinder and F3's fixed clevis (F3 has no spread joint).
  LinkDescription& palm = links_[0];
  palm.link = HandLink::kPalm;
  palm.mass_kg = bodies.palm_mass;
  palm.cylinder_radius_m = bodies.palm_radius;
  palm.cylinder_half_height_m = 0.5 * settings.palm_height_m;
  const double top = palm_surface_z();
  palm.p_HCylinder = Eigen::Vector3d(0.0, 0.0, top - 0.5 * settings.palm_height_m);
  {
    const double r = bodies.palm_radius, h = settings.palm_height_m, m = bodies.palm_mass;
    const double ixx = m * (3.0 * r * r + h * h) / 12.0;
    palm.inertia_B = Eigen::Vector3d(ixx, ixx, 0.5 * m * r * r);
  }

  for (Finger f : hand::kFingers) {
    const hand::FingerGeometry& g = model.finger(f);
    const Eigen::Vector3d x1 = g.proximal_joint.Euclidean();
    const Eigen::Vector3d x2 = g.distal_joint.Euclidean();
    const Eigen::Vector3d x3 = g.distal_link_end.Euclidean();

    // The knuckle's clevis, in a frame at the spread point with x = u and z = the spread axis
    // (+Z for F3, which has no spread axis).
    const Eigen::Vector3d clevis_z = g.has_spread ? g.spread_direction : Eigen::Vector3d::UnitZ();
    const Eigen::Isometry3d X_HK = Frame(g.spread_point, g.radial, clevis_z);
    const double sz = clevis_z.z();  // +1 or -1: the clevis's H-z range in K coordinates
    const double z_lo = sz > 0 ? -settings.clevis_depth_m : -prox_half_thickness;
    const double z_hi = sz > 0 ? prox_half_thickness : settings.clevis_depth_m;
    const CollisionBox clevis = BoxFromRanges(
        Eigen::Vector3d(k.a1 - settings.clevis_inner_length_m, -0.5 * bodies.knuckle.width, z_lo),
        Eigen::Vector3d(k.a1 + prox_half_thickness, 0.5 * bodies.knuckle.width, z_hi));

    if (g.has_spread) {
      LinkDescription& kn = links_[static_cast<int>(KnuckleOf(f))];
      kn.link = KnuckleOf(f);
      kn.parent = HandLink::kPalm;
      kn.finger = f;
      kn.X_HL = X_HK;
      kn.p_HJ = g.spread_point;
      kn.axis_H = g.spread_axis.Direction().normalized();
      kn.lower = limits.spread_lower;
      kn.upper = limits.spread_upper;
      kn.mass_kg = bodies.knuckle.mass;
      kn.armature_kg_m2 = rotor * drive.spread_ratio * drive.spread_ratio;
      kn.boxes = {clevis};
      PlaceBody(kn);
    } else {
      // F3's clevis is part of the palm body (B = H).
      CollisionBox fixed = clevis;
      const Eigen::Vector3d c = X_HK * clevis.p_BC;
      fixed.p_BC = c;
      fixed.half_extents = (X_HK.linear() * clevis.half_extents).cwiseAbs();
      palm.boxes.push_back(fixed);
    }

    LinkDescription& prox = links_[static_cast<int>(ProximalOf(f))];
    prox.link = ProximalOf(f);
    prox.parent = g.has_spread ? KnuckleOf(f) : HandLink::kPalm;
    prox.finger = f;
    prox.X_HL = Frame(x1, x2 - x1, g.proximal_axis.Direction());
    prox.p_HJ = x1;
    prox.axis_H = g.proximal_axis.Direction().normalized();
    prox.lower = limits.proximal_lower;
    prox.upper = limits.proximal_upper;
    prox.mass_kg = bodies.proximal_link.mass;
    prox.armature_kg_m2 = rotor * drive.proximal_ratio * drive.proximal_ratio;
    prox.boxes = {BoxFromRanges(Eigen::Vector3d(-settings.link_behind_joint_m, -prox_half_thickness,
                                                -0.5 * bodies.proximal_link.width),
                                Eigen::Vector3d(bodies.proximal_link.length, prox_half_thickness,
                                                0.5 * bodies.proximal_link.width))};
    PlaceBody(prox);

    LinkDescription& dist = links_[static_cast<int>(DistalOf(f))];
    dist.link = DistalOf(f);
    dist.parent = ProximalOf(f);
    dist.finger = f;
    dist.X_HL = Frame(x2, x3 - x2, g.distal_axis.Direction());
    dist.p_HJ = x2;
    dist.axis_H = g.distal_axis.Direction().normalized();
    dist.lower = limits.distal_lower;
    dist.upper = limits.distal_upper;
    dist.mass_kg = bodies.distal_link.mass;
    dist.armature_kg_m2 = rotor * drive.distal_drive_ratio * drive.distal_drive_ratio;
    dist.boxes = {BoxFromRanges(
        Eigen::Vector3d(-settings.link_behind_joint_m, -0.5 * bodies.distal_link.thickness,
                        -0.5 * bodies.distal_link.width),
        Eigen::Vector3d(bodies.distal_link.length, 0.5 * bodies.distal_link.thickness,
                        0.5 * bodies.distal_link.width))};
    PlaceBody(dist);
  }

  for (const LinkDescription& link : links_) {
    GRASPD_INVARIANT(link.mass_kg > 0.0, Cat(HandLinkName(link.link), " has no mass"));
  }
}

double HandArticulation::palm_surface_z() const {
  return model_.kinematics().dw + settings_.palm_surface_above_joints_m;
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
    int level = 0;  // knuckle
    switch (link.link) {
      case HandLink::kF1Proximal:
      case HandLink::kF2Proximal:
      case HandLink::kF3Proximal:
        level = 1;
        break;
      case HandLink::kF1Distal:
      case HandLink::kF2Distal:
      case HandLink::kF3Distal:
        level = 2;
        break;
      default:
        level = 0;
    }
    out[static_cast<std::size_t>(i)] =
        fk.link_motor[static_cast<std::size_t>(level)].ToIsometry() * link.X_HL;
  }
  return out;
}

}  // namespace graspd::sim
