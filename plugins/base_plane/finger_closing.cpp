// graspd/plugins/base_plane/finger_closing.cpp: CloseFinger.
#include "plugins/base_plane/finger_closing.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "server/hand/hand_state.h"
#include "server/hand/kinematics.h"

namespace graspd::styles {
namespace {

constexpr int kProbes = 5;

struct Probes {
  std::array<Eigen::Vector3d, kProbes> p_O;
  std::array<Eigen::Vector3d, kProbes> inner_normal_O;  // of the link each probe is on
};

// The grasp-side probe points of `finger` at proximal angle t (coupled), in O.
Probes ProbesAt(const hand::BarrettHandModel& model, hand::Finger finger, double spread, double t,
                const Eigen::Isometry3d& X_OH) {
  hand::HandState state;
  state.spread = spread;
  state.proximal[hand::Index(finger)] = t;
  state.distal[hand::Index(finger)] = model.drivetrain().CouplingRatio() * t;
  hand::FingerKinematics k;
  hand::ComputeFingerKinematics(model, state, finger, k);
  const double d3 = model.kinematics().d3;
  const Eigen::Vector3d x1 = k.proximal_joint.Euclidean();
  const Eigen::Vector3d x2 = k.distal_joint.Euclidean();
  const Eigen::Vector3d x3 = k.distal_link_end.Euclidean();
  const Eigen::Vector3d distal_inner =
      hand::FingertipFrame(model, finger, k).RotationMatrix().col(2);
  // The proximal link's inner face normal: across the link, in the finger plane, on the side
  // the distal pad faces (the relative distal angle stays below 90 deg).
  const Eigen::Vector3d along = (x2 - x1).normalized();
  Eigen::Vector3d proximal_inner = k.proximal_axis.Direction().cross(along).normalized();
  if (proximal_inner.dot(distal_inner) < 0.0) proximal_inner = -proximal_inner;

  Probes probes;
  const Eigen::Vector3d p_H[kProbes] = {
      k.fingertip.Euclidean(), x2 + d3 * distal_inner, 0.5 * (x2 + x3) + d3 * distal_inner,
      0.5 * (x1 + x2) + d3 * proximal_inner, x2 + d3 * proximal_inner};
  const Eigen::Vector3d n_H[kProbes] = {distal_inner, distal_inner, distal_inner, proximal_inner,
                                        proximal_inner};
  for (int i = 0; i < kProbes; ++i) {
    probes.p_O[i] = X_OH * p_H[i];
    probes.inner_normal_O[i] = X_OH.linear() * n_H[i];
  }
  return probes;
}

struct Nearest {
  double distance = std::numeric_limits<double>::infinity();
  int probe = 0;
};

// The smallest signed distance over the probes. Outside the bounding sphere the distance to it
// is a lower bound on the true one and costs no query (good enough while it is positive).
Nearest NearestProbe(const geometry::ObjectModel& object, const Probes& probes, int& queries) {
  const geometry::BoundingSphere& bs = object.bounding_sphere();
  Nearest best;
  for (int i = 0; i < kProbes; ++i) {
    const double outside = (probes.p_O[i] - bs.p_OC).norm() - bs.radius_m;
    const double d = outside > 0.0 ? outside : (++queries, object.SignedDistance(probes.p_O[i]));
    if (d < best.distance) best = {d, i};
  }
  return best;
}

}  // namespace

FingerClosing CloseFinger(const geometry::ObjectModel& object, const hand::BarrettHandModel& model,
                          hand::Finger finger, double spread, const Eigen::Isometry3d& X_OH,
                          const ClosingOptions& options) {
  const hand::JointLimits& lim = model.limits();
  const hand::KinematicParameters& kp = model.kinematics();
  // Speed bound of any probe (m/rad): radius about J2 times the distal link's rate (4/3 of the
  // proximal's, coupled), padded.
  const double speed =
      (1.0 + model.drivetrain().CouplingRatio()) * (kp.a2 + kp.a3 + 2.0 * kp.d3) + 1e-3;
  FingerClosing out;
  out.closest_m = std::numeric_limits<double>::infinity();
  double t = lim.proximal_lower;
  double previous = t;
  Nearest nearest = NearestProbe(object, ProbesAt(model, finger, spread, t, X_OH), out.queries);
  if (nearest.distance <= 0.0) {
    out.blocked_at_open = true;
    out.proximal_rad = t;
    out.closest_m = nearest.distance;
    return out;
  }
  while (true) {
    out.closest_m = std::min(out.closest_m, nearest.distance);
    if (nearest.distance <= 0.0) break;
    if (t >= lim.proximal_upper) {
      out.proximal_rad = lim.proximal_upper;
      return out;  // closed fully without touching
    }
    previous = t;
    t = std::min(lim.proximal_upper, t + std::max(options.min_step_rad, nearest.distance / speed));
    nearest = NearestProbe(object, ProbesAt(model, finger, spread, t, X_OH), out.queries);
  }
  // The contact lies in (previous, t]: bisect.
  double lo = previous, hi = t;
  for (int i = 0; i < options.bisection_steps; ++i) {
    const double mid = 0.5 * (lo + hi);
    const Nearest n = NearestProbe(object, ProbesAt(model, finger, spread, mid, X_OH), out.queries);
    if (n.distance <= 0.0) {
      hi = mid;
      nearest = n;
    } else {
      lo = mid;
    }
  }
  const Probes at = ProbesAt(model, finger, spread, hi, X_OH);
  const geometry::SurfaceQuery q = object.ClosestPoint(at.p_O[nearest.probe]);
  ++out.queries;
  out.touched = true;
  out.proximal_rad = hi;
  out.p_O = q.p_OS;
  out.n_O = q.n_O.normalized();
  out.pad_normal_O = at.inner_normal_O[nearest.probe];
  out.closest_m = 0.0;
  return out;
}

}  // namespace graspd::styles
