// graspd/plugins/common/hand_placement.cpp: PlaceHand (see the header for the method).
#include "plugins/common/hand_placement.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "server/hand/alignment.h"
#include "server/hand/kinematics.h"
#include "server/hand/target_pose.h"

namespace graspd::styles {
namespace {

using hand::Finger;
using hand::kFingers;

// Iterations stop once the largest miss improves by less than this (m).
constexpr double kMinImprovement_m = 1e-7;
// A contact triangle whose area is below this fraction of its longest side squared is a line.
constexpr double kDegenerateAreaRatio = 1e-6;

struct Circle {
  Eigen::Vector3d centre;
  double radius = 0.0;
};

// Circumcircle of a triangle; false when the points are (nearly) collinear.
bool Circumcircle(const std::array<Eigen::Vector3d, 3>& p, Circle& out) {
  const Eigen::Vector3d a = p[1] - p[0];
  const Eigen::Vector3d b = p[2] - p[0];
  const Eigen::Vector3d axb = a.cross(b);
  const double longest2 = std::max({a.squaredNorm(), b.squaredNorm(), (p[2] - p[1]).squaredNorm()});
  if (axb.norm() <= kDegenerateAreaRatio * longest2 || longest2 == 0.0) return false;
  const Eigen::Vector3d to_centre =
      (b.squaredNorm() * axb.cross(a) + a.squaredNorm() * b.cross(axb)) / (2.0 * axb.squaredNorm());
  out.centre = p[0] + to_centre;
  out.radius = to_centre.norm();
  return true;
}

std::array<Eigen::Vector3d, 3> Fingertips(const hand::HandKinematics& k) {
  return {k[Finger::kF1].fingertip.Euclidean(), k[Finger::kF2].fingertip.Euclidean(),
          k[Finger::kF3].fingertip.Euclidean()};
}

// Heights of the contact plane above H's origin that the initial scan tries (m): the BH8's
// fingertips reach from about Dw + 0 (curled in) to Dw + 0.1 above the finger-joint plane.
constexpr double kScanHeightLow_m = 0.06;
constexpr double kScanHeightHigh_m = 0.20;
constexpr int kScanHeights = 8;

// Joints that reach p_H as well as the hand can from where it is, with the spread solved or
// fixed.
hand::HandState SolveJoints(const hand::BarrettHandModel& model,
                            const std::array<Eigen::Vector3d, 3>& p_H,
                            const PlacementOptions& options, double& max_miss_m) {
  hand::TargetOptions target_options;
  target_options.reach_tolerance_m = options.reach_tolerance_m;
  if (options.fix_spread) {
    std::array<double, 3> proximal{};
    max_miss_m = 0.0;
    hand::FingerTarget finger_target;
    for (Finger f : kFingers) {
      hand::SolveFingerTargetAtSpread(model, f, p_H[hand::Index(f)], options.spread_rad,
                                      target_options, finger_target);
      proximal[hand::Index(f)] = finger_target.proximal;
      max_miss_m = std::max(max_miss_m, finger_target.miss_m);
    }
    return hand::CoupledHandState(model, options.spread_rad, proximal);
  }
  hand::HandTarget target;
  hand::SolveHandTarget(model, p_H, target_options, target);
  max_miss_m = target.max_miss_m;
  return target.state;
}

// The initial joints: the palm parallel to the contact plane with the contact circle's centre
// on the palm axis and P3 on +y (F3's side), on the side that keeps the triangle's orientation
// (F1, F2, F3 run counter-clockwise about +z), at the height (scanned) where the exact inverse
// misses least.
hand::HandState InitialJoints(const hand::BarrettHandModel& model,
                              const std::array<Eigen::Vector3d, 3>& p_O, const Circle& circle,
                              const PlacementOptions& options) {
  const Eigen::Vector3d z = (p_O[1] - p_O[0]).cross(p_O[2] - p_O[0]).normalized();
  Eigen::Vector3d y = p_O[2] - circle.centre;
  y = (y - y.dot(z) * z).normalized();
  Eigen::Matrix3d R_OH;
  R_OH << y.cross(z), y, z;
  hand::HandState best_state;
  double best_miss = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kScanHeights; ++i) {
    const double h =
        kScanHeightLow_m + (kScanHeightHigh_m - kScanHeightLow_m) * i / (kScanHeights - 1);
    const Eigen::Vector3d origin_O = circle.centre - h * z;
    std::array<Eigen::Vector3d, 3> p_H;
    for (int k = 0; k < 3; ++k)
      p_H[k] = R_OH.transpose() * (p_O[k] - origin_O);
    double miss = 0.0;
    const hand::HandState state = SolveJoints(model, p_H, options, miss);
    if (miss < best_miss) {
      best_miss = miss;
      best_state = state;
    }
  }
  return best_state;
}

void CheckFinite(const std::array<Eigen::Vector3d, 3>& v, const char* what) {
  for (const Eigen::Vector3d& x : v) {
    if (!x.allFinite())
      throw std::invalid_argument(std::string("PlaceHand: ") + what + " not finite");
  }
}

}  // namespace

bool IsBetterPlacement(const HandPlacement& a, const HandPlacement& b) {
  if (a.valid != b.valid) return a.valid;
  if (a.reachable != b.reachable) return a.reachable;
  if (a.reachable) return a.pad_alignment > b.pad_alignment;
  return a.max_miss_m < b.max_miss_m;
}

HandPlacement PlaceHandAsLabelled(const hand::BarrettHandModel& model,
                                  const std::array<Eigen::Vector3d, 3>& p_O,
                                  const std::array<Eigen::Vector3d, 3>& n_O,
                                  const PlacementOptions& options) {
  CheckFinite(p_O, "contact point");
  CheckFinite(n_O, "contact normal");
  HandPlacement best;
  Circle contact_circle;
  if (!Circumcircle(p_O, contact_circle)) return best;

  hand::HandState state = InitialJoints(model, p_O, contact_circle, options);
  hand::HandKinematics k;
  for (int it = 0; it < std::max(1, options.max_iterations); ++it) {
    hand::ComputeHandKinematics(model, state, k);
    const std::array<Eigen::Vector3d, 3> tips = Fingertips(k);
    Circle tip_circle;
    if (!Circumcircle(tips, tip_circle)) break;  // the fingertips collapsed onto a line
    const hand::HandObjectAlignment fit = hand::AlignHandToContacts(tips, p_O);
    const double miss = *std::max_element(fit.residual_m.begin(), fit.residual_m.end());
    const bool improved = miss < best.max_miss_m - kMinImprovement_m;
    if (improved || !best.valid) {
      best.valid = true;
      best.M_OH = fit.M_OH;
      best.state = state;
      best.miss_m = fit.residual_m;
      best.max_miss_m = miss;
      best.iterations = it + 1;
    }
    if (!improved || miss <= kMinImprovement_m) break;

    // The contacts seen from the hand, and the joints that reach them from this pose.
    const cga::Motor M_HO = fit.M_OH.Reverse();
    std::array<Eigen::Vector3d, 3> p_H;
    for (int i = 0; i < 3; ++i)
      p_H[i] = M_HO(cga::Point::FromEuclidean(p_O[i])).Euclidean();
    double solve_miss = 0.0;
    state = SolveJoints(model, p_H, options, solve_miss);
  }
  if (!best.valid) return best;

  best.X_OH = best.M_OH.ToIsometry();
  best.reachable = best.max_miss_m <= options.reach_tolerance_m;
  hand::ComputeHandKinematics(model, best.state, k);
  const Eigen::Matrix3d R_OH = best.X_OH.linear();
  best.pad_alignment = 1.0;
  for (Finger f : kFingers) {
    const int i = hand::Index(f);
    best.fingertip_O[i] = best.X_OH * k[f].fingertip.Euclidean();
    const Eigen::Vector3d pad_normal_H =
        hand::FingertipFrame(model, f, k[f]).RotationMatrix().col(2);
    best.pad_cos[i] = (R_OH * pad_normal_H).dot(-n_O[i].normalized());
    best.pad_alignment = std::min(best.pad_alignment, best.pad_cos[i]);
  }
  return best;
}

HandPlacement PlaceHandOverLabellings(const hand::BarrettHandModel& model,
                                      const std::array<Eigen::Vector3d, 3>& p_O,
                                      const std::array<Eigen::Vector3d, 3>& n_O,
                                      const PlacementOptions& options,
                                      std::span<const std::array<int, 3>> labellings,
                                      int screen_iterations, int finalists) {
  auto place = [&](const std::array<int, 3>& l, int iterations) {
    PlacementOptions o = options;
    o.max_iterations = iterations;
    HandPlacement h = PlaceHandAsLabelled(model, {p_O[l[0]], p_O[l[1]], p_O[l[2]]},
                                          {n_O[l[0]], n_O[l[1]], n_O[l[2]]}, o);
    h.finger_contact = l;
    return h;
  };
  struct Screened {
    double key;
    std::size_t index;
  };
  std::vector<Screened> screened;
  for (std::size_t j = 0; j < labellings.size(); ++j) {
    const HandPlacement h = place(labellings[j], screen_iterations);
    if (!h.valid) continue;
    screened.push_back({h.pad_alignment - kScreenMissWeight * h.max_miss_m, j});
  }
  std::stable_sort(screened.begin(), screened.end(),
                   [](const Screened& a, const Screened& b) { return a.key > b.key; });
  HandPlacement best;
  for (int f = 0; f < finalists && f < static_cast<int>(screened.size()); ++f) {
    HandPlacement h = place(labellings[screened[f].index], options.max_iterations);
    if (IsBetterPlacement(h, best)) best = h;
  }
  return best;
}

HandPlacement PlaceHand(const hand::BarrettHandModel& model,
                        const std::array<Eigen::Vector3d, 3>& p_O,
                        const std::array<Eigen::Vector3d, 3>& n_O,
                        const PlacementOptions& options) {
  HandPlacement best = PlaceHandAsLabelled(model, p_O, n_O, options);
  if (!options.try_mirror) return best;
  HandPlacement mirrored =
      PlaceHandAsLabelled(model, {p_O[1], p_O[0], p_O[2]}, {n_O[1], n_O[0], n_O[2]}, options);
  mirrored.finger_contact = {1, 0, 2};
  return IsBetterPlacement(mirrored, best) ? mirrored : best;
}

}  // namespace graspd::styles
