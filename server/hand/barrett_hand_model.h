// graspd/server/hand/barrett_hand_model.h: the immutable parameters of a Barrett BH8 hand and
// the home-pose geometry of its three fingers, precomputed once in CGA (paper eqs. 21-31).
//
// What it is. A BarrettHandModel is loaded once (from server/hand/data/barrett_bh8.json, which
// is compiled into the library, or from any file of that format), validated once, and then
// never changes: one model is shared by every thread, and all per-trial data (joint angles,
// TorqueSwitch flags) lives in HandState (hand_state.h). Nothing in it allocates after
// construction.
//
// Frame. Everything is expressed in the palm frame of the BH8 manual, which the manual and
// ../shared/oracle/bh8_fk_cases.json call W and which the rest of graspd calls the hand frame H
// (server/common/frames.h): origin on the palm axis, Dw below the plane of the finger joint
// axes; +Z out of the palm toward the grasp side; F3 on +Y; the spread axes of F1 and F2 at
// (-Aw, 0) and (+Aw, 0); at spread 0, F1 and F2 point to -Y (opposing F3).
//
// Parameters (the manual's Table 9 symbols; SI: metres, radians):
//   Aw  palm axis -> F1/F2 spread axis      A1  spread axis -> proximal joint J2
//   A2  J2 -> distal joint J3               A3  J3 -> distal link end along the link (x3)
//   D3  link end -> fingertip frame origin, toward the grasp side
//   Dw  W origin -> plane of the finger joints
//   Phi2, Phi3  home offsets of J2 and J3: at the encoder zero the line J2 -> J3 is raised Phi2
//               above the finger plane and the distal link a further Phi3.
// Joint variables (HandState): spread Theta_k1 in [0, pi] (F1 and F2 turn in mirror by the
// same angle, one motor; F3 has no spread), proximal Theta_k2 in [0, 140 deg], distal Theta_k3
// in [0, 48 deg] RELATIVE to the proximal link; all zero at the encoder zero (hand open),
// positive closes toward +Z.
//
// Home geometry (FingerGeometry). For each finger k the paper's construction is done once in
// W: the "totally extended" finger (eqs. 21-23: x1o, x2o, x3o on the finger's radial line u_k,
// the fingertip D3 above x3o), its axis lines (eqs. 24-26: L1 the spread axis, L2o and L3o the
// joint axes), then the home motors M2o = cos(Phi2/2) - sin(Phi2/2) L2o and M3o (eqs. 27-28)
// move it to the encoder zero (eqs. 29-31). The paper's e1, e2, e3 map to the finger's joint
// axis w_k, its radial direction u_k and +Z; its "Aw e1" term is the finger's spread-axis
// point. Every axis is oriented so that a positive joint angle turns right-handed about it
// (cga/motor.h), which fixes the signs for all three fingers at once:
//   F1: spread axis through (-Aw, 0, Dw) along -Z, u = -Y, w = -X
//   F2: spread axis through (+Aw, 0, Dw) along +Z, u = -Y, w = -X   (mirror of F1)
//   F3: no spread joint (its knuckle is fixed at (0, 0, Dw)), u = +Y, w = +X.
//
// Invariants (checked on construction, std::invalid_argument otherwise): every number finite;
// A1, A2, A3 > 0; Aw, D3 >= 0; each joint limit lower < upper; drivetrain ratios > 0 with
// proximal_ratio > distal_drive_ratio (so the coupled distal joint closes); encoder counts > 0.
#pragma once

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "server/cga/line.h"
#include "server/cga/motor.h"
#include "server/cga/point.h"

namespace graspd::hand {

// The three fingers; F1 and F2 spread in mirror, F3 is fixed to the palm.
enum class Finger : int { kF1 = 0, kF2 = 1, kF3 = 2 };
inline constexpr std::array<Finger, 3> kFingers = {Finger::kF1, Finger::kF2, Finger::kF3};
constexpr int Index(Finger finger) {
  return static_cast<int>(finger);
}
// "F1", "F2", "F3".
std::string_view FingerName(Finger finger);

// The manual's Table 9 symbols (see the header comment). Metres and radians.
struct KinematicParameters {
  double aw = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0, d3 = 0.0, dw = 0.0;
  double phi2 = 0.0, phi3 = 0.0;
};

// Joint ranges in radians; distal is relative to the proximal link.
struct JointLimits {
  double spread_lower = 0.0, spread_upper = 0.0;
  double proximal_lower = 0.0, proximal_upper = 0.0;
  double distal_lower = 0.0, distal_upper = 0.0;
};

// Motor angle : joint angle ratios (dimensionless). The distal drive sets the distal link's
// angle to the palm (proximal + distal) at motor / distal_drive_ratio.
struct Drivetrain {
  double spread_ratio = 0.0;        // 17.5
  double proximal_ratio = 0.0;      // 125
  double distal_drive_ratio = 0.0;  // 93.75

  // Relative distal angle per motor radian: before breakaway 1/93.75 - 1/125 = 1/375, after it
  // 1/93.75 = 4/375 (the proximal link has stopped).
  double CoupledDistalRate() const { return 1.0 / distal_drive_ratio - 1.0 / proximal_ratio; }
  double BreakawayDistalRate() const { return 1.0 / distal_drive_ratio; }
  // distal / proximal before breakaway: 125 / 93.75 - 1 = 1/3.
  double CouplingRatio() const { return proximal_ratio / distal_drive_ratio - 1.0; }
};

// Encoder counts per motor revolution of the two hand generations.
struct EncoderParameters {
  double bh8_262_counts_per_revolution = 0.0;      // 360
  double bh8_280_282_counts_per_revolution = 0.0;  // 4096
};

// A link approximated by a box: mass (kg) and extents (m): length from its joint along the
// link, width along the joint axis, thickness across both.
struct LinkBody {
  double mass = 0.0, length = 0.0, width = 0.0, thickness = 0.0;
};

struct HandBodies {
  double palm_radius = 0.0;  // m, the base cylinder
  double palm_mass = 0.0;    // kg
  double finger_mass = 0.0;  // kg, one whole finger as measured by Barrett
  LinkBody knuckle, proximal_link, distal_link;
};

struct BarrettHandParameters {
  std::string preset;       // the preset's name ("bh8_282", "paper", ...)
  std::string description;  // and where its numbers come from
  KinematicParameters kinematics;
  JointLimits limits;
  Drivetrain drivetrain;
  EncoderParameters encoders;
  HandBodies bodies;
};

// One finger at the encoder zero (all joint angles 0), in W; see the header comment. Lines are
// unit (L^2 = -1) and oriented so that a positive angle turns right-handed about them.
struct FingerGeometry {
  Finger finger = Finger::kF1;
  bool has_spread = false;  // false for F3
  // Unit vectors: spread-axis direction s (zero for F3), radial direction u, joint-axis
  // direction w = u x Z, and the point a where the spread axis meets the finger plane z = Dw.
  Eigen::Vector3d spread_direction = Eigen::Vector3d::Zero();
  Eigen::Vector3d radial = Eigen::Vector3d::Zero();
  Eigen::Vector3d joint_axis = Eigen::Vector3d::Zero();
  Eigen::Vector3d spread_point = Eigen::Vector3d::Zero();

  cga::Line spread_axis;       // L1 (the zero bivector for F3)
  cga::Line proximal_axis;     // L2 = L2o (eq. 25; M2o turns about it, so it does not move)
  cga::Line distal_axis;       // L3 = M2o L3o ~M2o (eq. 31)
  cga::Point proximal_joint;   // x1 = x1o
  cga::Point distal_joint;     // x2 = M2o x2o ~M2o (eq. 29)
  cga::Point distal_link_end;  // x3 = M2o M3o x3o ~M3o ~M2o (eq. 30)
  cga::Point fingertip;        // the fingertip frame origin, moved with x3
  // Products of the home axis lines, L1 L2, L1 L3, L2 L3, L1 L2 L3 (each a motor: a unit line is
  // the half turn -exp(-pi L / 2)), so that the kinematics compose M1 M2 M3 as a weighted sum.
  // For F3 only product_23 is used (the others are the identity).
  cga::Motor product_12, product_13, product_23, product_123;
  // Home offsets between consecutive points (x1 - a, x2 - x1, x3 - x2, fingertip - x2), which
  // the kinematics turn with each link's rotor.
  Eigen::Vector3d proximal_from_spread = Eigen::Vector3d::Zero();
  Eigen::Vector3d distal_from_proximal = Eigen::Vector3d::Zero();
  Eigen::Vector3d link_end_from_distal = Eigen::Vector3d::Zero();
  Eigen::Vector3d fingertip_from_distal = Eigen::Vector3d::Zero();
  // s x (x1 - a) and s x w: both vectors are perpendicular to the spread axis, so the spread
  // turns them as cos(t) v + sin(t) (s x v) (zero for F3).
  Eigen::Vector3d proximal_from_spread_turned = Eigen::Vector3d::Zero();
  Eigen::Vector3d joint_axis_turned = Eigen::Vector3d::Zero();
  // Pose of the manual's fingertip frame T at home: x_T along the distal link, z_T toward the
  // grasp side (the fingertip's inward normal), y_T = -(distal axis).
  cga::Motor fingertip_frame;

  // The extended pose and its home motors, kept for tests of eqs. 21-31.
  cga::Point extended_distal_joint, extended_distal_link_end, extended_fingertip;  // x2o, x3o
  cga::Line extended_distal_axis;                                                  // L3o
  cga::Motor home_proximal, home_distal;                                           // M2o, M3o
};

class BarrettHandModel {
 public:
  static constexpr std::string_view kDefaultPreset = "bh8_282";

  // Validates the parameters and precomputes the home geometry.
  // @throws std::invalid_argument naming the first parameter that breaks an invariant.
  static BarrettHandModel FromParameters(const BarrettHandParameters& parameters);

  // Reads preset `preset` from JSON text in the format of server/hand/data/barrett_bh8.json;
  // `origin` names the text in messages (e.g. its file name).
  // @throws std::invalid_argument if the text is not JSON, a field is missing, has the wrong
  //         type or unit, the preset is unknown (the message lists the known ones), or a value
  //         breaks an invariant.
  static BarrettHandModel FromJson(std::string_view json_text,
                                   std::string_view preset = kDefaultPreset,
                                   std::string_view origin = "<json>");
  // @throws std::invalid_argument as FromJson, and if the file cannot be read.
  static BarrettHandModel FromFile(const std::filesystem::path& path,
                                   std::string_view preset = kDefaultPreset);
  // From the copy of server/hand/data/barrett_bh8.json compiled into the library.
  // @throws std::invalid_argument for an unknown preset.
  static BarrettHandModel Builtin(std::string_view preset = kDefaultPreset);
  // The presets of a data file, and of the built-in one. @throws as FromJson.
  static std::vector<std::string> Presets(std::string_view json_text,
                                          std::string_view origin = "<json>");
  static std::vector<std::string> BuiltinPresets();
  static std::string_view BuiltinJson();

  const BarrettHandParameters& parameters() const { return parameters_; }
  const std::string& preset() const { return parameters_.preset; }
  const KinematicParameters& kinematics() const { return parameters_.kinematics; }
  const JointLimits& limits() const { return parameters_.limits; }
  const Drivetrain& drivetrain() const { return parameters_.drivetrain; }
  const EncoderParameters& encoders() const { return parameters_.encoders; }
  const HandBodies& bodies() const { return parameters_.bodies; }
  const FingerGeometry& finger(Finger finger) const { return fingers_[Index(finger)]; }

 private:
  explicit BarrettHandModel(const BarrettHandParameters& parameters);

  BarrettHandParameters parameters_;
  std::array<FingerGeometry, 3> fingers_;
};

}  // namespace graspd::hand
