// graspd/plugins/common/hand_placement.h: where the hand goes, and with which joints, so that
// its three fingertips touch three given contact points (paper sec. 8 and 8.1, eq. 58).
//
// What. PlaceHand takes contacts P1, P2, P3 in the object frame O (meant for F1, F2, F3) with
// their outward normals and returns the palm pose M_OH, coupled joint angles, how far the
// fingertips miss, and how well the fingertip pads face the surface.
//
// Math. The pose and the joints depend on each other (eq. 58 needs the fingertips, which need
// the joints, which sec. 8 computes in the hand frame, which needs the pose), so the two are
// solved alternately from an initial guess:
//   guess   the palm parallel to the contact plane, the contact circle's centre on the palm
//           axis, P3 on +y (F3's side); the height of the contact plane above the palm is
//           scanned and the joints of the exact inverse (SolveHandTarget, or per finger at a
//           given spread: the parallel style's 0) at the height that misses least start the
//           iteration. (A guess from the triangle alone, beta0 = half the angle P1 c P2 and one
//           proximal angle matching the circle radii, assumes every knuckle on the palm axis;
//           on the BH8 they are 25 mm off it, and for objects under ~50 mm that guess started
//           on the wrong branch, so the height scan replaced it.)
//   repeat  forward kinematics -> AlignHandToContacts (eq. 58 + least-squares rigid fit)
//           -> contacts in H -> exact inverse (SolveHandTarget, or per finger at the fixed
//           spread) -> new joints; keep the best state and stop when the largest miss no
//           longer improves by kMinImprovement_m. The alternation converges linearly: for
//           contacts the hand can reach the miss is usually below 0.2 mm after the default 8
//           rounds (a tenth of the styles' 2 mm reach tolerance).
// A rigid motion cannot mirror a triangle, so the two sides of the contact plane on which the
// palm may sit correspond to the two labellings (P1, P2) -> (F1, F2) and (F2, F1). Both are
// tried; the better one is returned and `finger_contact` says which contact each finger got.
// "Better": reachable first; among reachable ones the larger pad alignment, otherwise the
// smaller miss.
//
// Pad alignment. For finger k, cos of the angle between the fingertip pad's inward normal (z of
// FingertipFrame, mapped to O) and -n_k, the direction the finger should push. 1 is a pad flat
// on the surface; <= 0 means the finger would touch with its back or side. pad_alignment is the
// smallest of the three.
//
// Frames and units: O object, H palm (the hand model's W); metres, radians. Thread-safe (reads
// the model only).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <span>

#include "server/cga/motor.h"
#include "server/hand/barrett_hand_model.h"
#include "server/hand/hand_state.h"

namespace graspd::styles {

struct PlacementOptions {
  double reach_tolerance_m = 0.002;  // largest miss of a reachable placement
  int max_iterations = 8;            // pose/joint alternations
  bool fix_spread = false;           // keep spread_rad instead of guessing and solving it
  double spread_rad = 0.0;           // the fixed spread
  bool try_mirror = true;            // also try F1 and F2 swapped (the palm's other side)
};

struct HandPlacement {
  bool valid = false;  // false when the contacts do not form a triangle
  cga::Motor M_OH;
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();  // the same pose as a matrix
  hand::HandState state;                                   // coupled joints
  std::array<int, 3> finger_contact{0, 1, 2};  // finger k (F1, F2, F3) touches contact [k]
  std::array<Eigen::Vector3d, 3> fingertip_O{};
  std::array<double, 3> miss_m{};  // |fingertip_O[k] - P[finger_contact[k]]|
  double max_miss_m = std::numeric_limits<double>::infinity();
  bool reachable = false;           // max_miss_m <= reach_tolerance_m
  std::array<double, 3> pad_cos{};  // per finger, see the header
  double pad_alignment = -1.0;      // min of pad_cos
  int iterations = 0;
};

// Contacts p_O[i] with outward normals n_O[i], i = 0, 1, 2 meant for F1, F2, F3.
// Never throws for a degenerate triangle (valid = false); throws std::invalid_argument only
// when an input is not finite.
HandPlacement PlaceHand(const hand::BarrettHandModel& model,
                        const std::array<Eigen::Vector3d, 3>& p_O,
                        const std::array<Eigen::Vector3d, 3>& n_O,
                        const PlacementOptions& options = {});

// The best placement over several labellings: labellings[j][k] is the contact finger k takes.
// Every labelling is first placed with `screen_iterations` alternations and ranked by
// pad_alignment - kScreenMissWeight * max_miss_m; the best `finalists` are then placed fully
// and compared with IsBetterPlacement. (Three_point gives all six labellings of a symmetric
// triple: each contact as F3, each side of the contact plane.)
HandPlacement PlaceHandOverLabellings(const hand::BarrettHandModel& model,
                                      const std::array<Eigen::Vector3d, 3>& p_O,
                                      const std::array<Eigen::Vector3d, 3>& n_O,
                                      const PlacementOptions& options,
                                      std::span<const std::array<int, 3>> labellings,
                                      int screen_iterations = 1, int finalists = 1);
inline constexpr double kScreenMissWeight = 50.0;  // 1/m: 2 cm of miss costs one unit of pad cos

// The six labellings of three contacts, and the two that keep contact 2 on F3.
inline constexpr std::array<std::array<int, 3>, 6> kAllLabellings = {
    {{0, 1, 2}, {1, 0, 2}, {1, 2, 0}, {2, 1, 0}, {2, 0, 1}, {0, 2, 1}}};
inline constexpr std::array<std::array<int, 3>, 2> kThirdOnF3Labellings = {{{0, 1, 2}, {1, 0, 2}}};

// One labelling only: finger k takes contact k (no mirror).
HandPlacement PlaceHandAsLabelled(const hand::BarrettHandModel& model,
                                  const std::array<Eigen::Vector3d, 3>& p_O,
                                  const std::array<Eigen::Vector3d, 3>& n_O,
                                  const PlacementOptions& options);

// Whether a is the better placement of the two (the rule in the header).
bool IsBetterPlacement(const HandPlacement& a, const HandPlacement& b);

}  // namespace graspd::styles
