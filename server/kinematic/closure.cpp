// graspd/server/kinematic/closure.cpp: CloseHand, finger by finger, by conservative
// advancement and bisection on the joint angle.
#include "server/kinematic/closure.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "server/common/check.h"
#include "server/common/strings.h"
#include "server/hand/kinematics.h"

namespace graspd::kinematic {
namespace {

using hand::Finger;

constexpr std::size_t kExact = KinematicHand::kExact;

// The contact of a link at X_OL if it touches: within `tol` for primitives (FCL's exact
// distance and closest points), within the contact margin for meshes (FCL's contact point of
// the grown link; FCL's mesh distance would cost 0.1-0.5 ms). Overlapping links are not
// contacts.
std::optional<ClosureContact> TouchOf(const KinematicHand& hand, const CollisionObject& object,
                                      HandLink link, const Eigen::Isometry3d& X_OL, double tol) {
  Eigen::Vector3d p_O_link;
  double distance = 0.0;
  if (object.has_exact_penetration()) {
    const LinkClearance c = ComputeLinkClearance(hand, object, link, X_OL, false);
    if (c.colliding || c.distance_m > tol) return std::nullopt;
    p_O_link = c.p_O_link;
    distance = c.distance_m;
  } else {
    if (LinkCollides(hand, object, link, X_OL, kExact)) return std::nullopt;
    const std::optional<Eigen::Vector3d> p =
        LinkContactPoint(hand, object, link, X_OL, KinematicHand::kContactLevel);
    if (!p) return std::nullopt;
    p_O_link = *p;
    distance = KinematicHand::kMargins[KinematicHand::kContactLevel];  // a bound, see closure.h
  }
  ClosureContact out;
  out.link = link;
  out.p_O_link = p_O_link;
  out.distance_m = distance;
  const geometry::SurfaceQuery s = object.object().ClosestPoint(p_O_link);
  out.p_OC = s.p_OS;
  Eigen::Vector3d n = -s.n_O;
  if (!(n.norm() > 0.0)) n = s.p_OS - p_O_link;
  out.n_O = n.normalized();
  return out;
}

// One finger moving with the palm held at X_OH.
class FingerMotion {
 public:
  FingerMotion(const KinematicHand& hand, const CollisionObject& object,
               const Eigen::Isometry3d& X_OH, double spread, Finger finger)
      : hand_(hand), object_(object), X_OH_(X_OH), finger_(finger) {
    state_.spread = spread;
  }

  // Poses in O of the proximal and distal links at these joint angles.
  void Place(const std::pair<double, double>& joints) {
    const auto k = static_cast<std::size_t>(hand::Index(finger_));
    state_.proximal[k] = joints.first;
    state_.distal[k] = joints.second;
    hand::ComputeFingerKinematics(hand_.model(), state_, finger_, kinematics_);
    X_O_[0] = X_OH_ * kinematics_.link_motor[1].ToIsometry() *
              hand_.geometry().link(ProximalLink(finger_)).X_HL_home;
    X_O_[1] = X_OH_ * kinematics_.link_motor[2].ToIsometry() *
              hand_.geometry().link(DistalLink(finger_)).X_HL_home;
  }

  HandLink link(int j) const { return j == 0 ? ProximalLink(finger_) : DistalLink(finger_); }
  const Eigen::Isometry3d& X_O(int j) const { return X_O_[static_cast<std::size_t>(j)]; }

  // Whether the moving links (both, or the distal only) grown by kMargins[level] overlap the
  // object at these joint angles; `which` receives an overlapping link (the distal one first).
  bool Collides(const std::pair<double, double>& joints, bool proximal_moves, std::size_t level,
                HandLink* which = nullptr) {
    Place(joints);
    for (int j = 1; j >= (proximal_moves ? 0 : 1); --j) {
      ++queries_;
      if (LinkCollides(hand_, object_, link(j), X_O(j), level)) {
        if (which != nullptr) *which = link(j);
        return true;
      }
    }
    return false;
  }

  int queries() const { return queries_; }

 private:
  const KinematicHand& hand_;
  const CollisionObject& object_;
  const Eigen::Isometry3d& X_OH_;
  Finger finger_;
  hand::HandState state_;
  hand::FingerKinematics kinematics_;
  std::array<Eigen::Isometry3d, 2> X_O_;
  int queries_ = 0;
};

enum class PhaseEnd { kTouched, kLimit, kOverlapsAtStart };

struct PhaseResult {
  PhaseEnd end = PhaseEnd::kLimit;
  double parameter = 0.0;
  HandLink link = HandLink::kPalm;  // the link that touched (or overlapped at the start)
};

// Advances a joint parameter from `start` to at most `limit` until the moving links touch.
// `at(x)` gives (proximal, distal) for a parameter value; v_max bounds the links' speed (m per
// unit of the parameter). Conservative advancement by collision tests of grown links: clear of
// the links grown by margin m, every point may move m, a step of m / v_max; the coarsest margin
// that is clear sets the step (levels only get finer as the links approach). Within the finest
// margin the links move by that margin per step, checked exactly, and an overlap is bisected.
template <typename At>
PhaseResult Advance(FingerMotion& motion, double start, double limit, bool proximal_moves,
                    double v_max, const ClosureOptions& options, At at) {
  const auto& margins = KinematicHand::kMargins;
  PhaseResult r;
  r.parameter = start;
  if (motion.Collides(at(start), proximal_moves, kExact, &r.link)) {
    r.end = PhaseEnd::kOverlapsAtStart;
    return r;
  }
  std::size_t level = margins.size() - 1;
  for (int it = 0; it < options.max_iterations; ++it) {
    if (r.parameter >= limit) {
      r.end = PhaseEnd::kLimit;
      return r;
    }
    bool clear = false;
    for (;;) {
      if (!motion.Collides(at(r.parameter), proximal_moves, level)) {
        clear = true;
        break;
      }
      if (level == KinematicHand::kFirstSweepLevel) break;
      --level;
    }
    if (clear) {
      r.parameter = std::min(limit, r.parameter + margins[level] / v_max);
      continue;
    }
    // Within the finest margin: a step that sweeps it, tested exactly. (An object part thinner
    // than that margin, lying across the path, could pass between two tests.)
    const double next =
        std::min(limit, r.parameter + margins[KinematicHand::kFirstSweepLevel] / v_max);
    if (!motion.Collides(at(next), proximal_moves, kExact, &r.link)) {
      r.parameter = next;
      continue;
    }
    // [lo, hi]: free at lo, overlapping at hi. Bisect until the sweep is within the tolerance.
    double lo = r.parameter, hi = next;
    while (v_max * (hi - lo) > options.contact_tolerance_m) {
      const double mid = 0.5 * (lo + hi);
      HandLink which = r.link;
      if (motion.Collides(at(mid), proximal_moves, kExact, &which)) {
        hi = mid;
        r.link = which;
      } else {
        lo = mid;
      }
    }
    r.parameter = lo;
    r.end = PhaseEnd::kTouched;
    return r;
  }
  r.end = PhaseEnd::kLimit;  // max_iterations: report where it got to
  return r;
}

void CheckInput(const hand::BarrettHandModel& model, double spread,
                const std::array<double, 3>& preshape, const ClosureOptions& options) {
  const hand::JointLimits& l = model.limits();
  GRASPD_CHECK_ARG(std::isfinite(spread) && spread >= l.spread_lower && spread <= l.spread_upper,
                   Cat("CloseHand: spread_rad = ", spread, ": must lie in [", l.spread_lower, ", ",
                       l.spread_upper, "]"));
  for (int k = 0; k < 3; ++k) {
    const double q = preshape[static_cast<std::size_t>(k)];
    GRASPD_CHECK_ARG(std::isfinite(q) && q >= l.proximal_lower && q <= l.proximal_upper,
                     Cat("CloseHand: preshape_proximal_rad[", k, "] = ", q, ": must lie in [",
                         l.proximal_lower, ", ", l.proximal_upper, "]"));
  }
  const double most = KinematicHand::kMargins[KinematicHand::kContactLevel];
  GRASPD_CHECK_ARG(std::isfinite(options.contact_tolerance_m) && options.contact_tolerance_m > 0 &&
                       options.contact_tolerance_m <= most,
                   Cat("CloseHand: contact_tolerance_m = ", options.contact_tolerance_m,
                       ": must lie in (0, ", most, "] m (the hand's contact margin)"));
  GRASPD_CHECK_ARG(options.max_iterations > 0, "CloseHand: max_iterations must be positive");
}

}  // namespace

std::string_view FingerStatusName(FingerStatus status) {
  switch (status) {
    case FingerStatus::kContact:
      return "contact";
    case FingerStatus::kJointLimit:
      return "joint_limit";
    case FingerStatus::kCollidesAtStart:
      return "collides_at_start";
  }
  return "unknown";
}

KinematicClosure CloseHand(const KinematicHand& hand, const CollisionObject& object,
                           const Eigen::Isometry3d& X_OH, double spread_rad,
                           const std::array<double, 3>& preshape_proximal_rad,
                           const ClosureOptions& options) {
  const hand::BarrettHandModel& model = hand.model();
  CheckInput(model, spread_rad, preshape_proximal_rad, options);
  const hand::JointLimits& limits = model.limits();
  const double coupling = model.drivetrain().CouplingRatio();
  const double tol = options.contact_tolerance_m;

  KinematicClosure out;
  out.state = hand::CoupledHandState(model, spread_rad, preshape_proximal_rad);
  ClearanceOptions start_options;
  // Distances are cheap for primitives only (hand_clearance.h).
  start_options.compute_distance = object.has_exact_penetration();
  out.start_clearance = ComputeHandClearance(hand, object, out.state, X_OH, start_options);

  // The palm and knuckles do not move: touching ones are contacts.
  const LinkPoses X_HL = ComputeLinkPoses(hand.geometry(), out.state);
  for (HandLink link : {HandLink::kPalm, HandLink::kF1Knuckle, HandLink::kF2Knuckle}) {
    if (out.start_clearance.links[static_cast<std::size_t>(link)].colliding) continue;
    const Eigen::Isometry3d X_OL = X_OH * X_HL[static_cast<std::size_t>(link)];
    if (auto touch = TouchOf(hand, object, link, X_OL, tol)) out.contacts.push_back(*touch);
  }

  for (Finger f : hand::kFingers) {
    const auto k = static_cast<std::size_t>(hand::Index(f));
    FingerClosure& fc = out.fingers[k];
    FingerMotion motion(hand, object, X_OH, spread_rad, f);
    const LinkGeometry& prox = hand.geometry().link(ProximalLink(f));
    const LinkGeometry& dist = hand.geometry().link(DistalLink(f));
    const double j2_to_j3 = (dist.X_HL_home.translation() - prox.X_HL_home.translation()).norm();
    // Fastest point per radian of the parameter: coupled (theta turns both links about J2,
    // the distal a further `coupling` about J3) and broken away (the distal alone about J3).
    const double v_coupled =
        std::max(prox.reach_from_joint_m,
                 j2_to_j3 + dist.reach_from_joint_m + coupling * dist.reach_from_joint_m);
    const double v_distal = dist.reach_from_joint_m;

    const double theta0 = preshape_proximal_rad[k];
    const double distal_limit = limits.distal_upper;
    auto coupled = [&](double theta) {
      return std::pair<double, double>(theta, std::min(distal_limit, coupling * theta));
    };
    const PhaseResult a =
        Advance(motion, theta0, limits.proximal_upper, true, v_coupled, options, coupled);
    const double theta = a.parameter;
    double distal = coupled(theta).second;
    if (a.end == PhaseEnd::kOverlapsAtStart) {
      fc.status = FingerStatus::kCollidesAtStart;
      fc.stopped_by = a.link;
    } else if (a.end == PhaseEnd::kTouched && a.link == DistalLink(f)) {
      fc.status = FingerStatus::kContact;
      fc.stopped_by = DistalLink(f);
    } else {
      // TorqueSwitch: the proximal link touched or reached its stop; the distal closes on.
      const bool proximal_touched = a.end == PhaseEnd::kTouched;
      fc.breakaway = true;
      auto broken = [&](double phi) { return std::pair<double, double>(theta, phi); };
      const PhaseResult b = Advance(motion, distal, distal_limit, false, v_distal, options, broken);
      distal = b.parameter;
      if (b.end != PhaseEnd::kLimit) {
        // (a distal link already overlapping at breakaway counts as touching)
        fc.status = FingerStatus::kContact;
        fc.stopped_by = DistalLink(f);
      } else {
        fc.status = proximal_touched ? FingerStatus::kContact : FingerStatus::kJointLimit;
        fc.stopped_by = proximal_touched ? ProximalLink(f) : DistalLink(f);
      }
    }
    fc.proximal_rad = theta;
    fc.distal_rad = distal;
    out.state.proximal[k] = theta;
    out.state.distal[k] = distal;
    out.state.breakaway[k] = fc.breakaway;

    fc.clearance_m = std::numeric_limits<double>::infinity();
    if (fc.status != FingerStatus::kCollidesAtStart) {
      motion.Place({theta, distal});
      for (int j = 0; j < 2; ++j) {
        if (auto touch = TouchOf(hand, object, motion.link(j), motion.X_O(j), tol)) {
          fc.clearance_m = std::min(fc.clearance_m, touch->distance_m);
          out.contacts.push_back(*touch);
        }
      }
      if (fc.status == FingerStatus::kContact) ++out.fingers_in_contact;
    } else {
      fc.clearance_m =
          out.start_clearance.links[static_cast<std::size_t>(fc.stopped_by)].distance_m;
    }
    fc.queries = motion.queries();
  }
  return out;
}

std::vector<metrics::Contact> MetricContacts(const KinematicClosure& closure) {
  std::vector<metrics::Contact> out;
  out.reserve(closure.contacts.size());
  for (const ClosureContact& c : closure.contacts)
    out.push_back({c.p_OC, c.n_O});
  return out;
}

}  // namespace graspd::kinematic
