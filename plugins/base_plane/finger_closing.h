// graspd/plugins/base_plane/finger_closing.h: closing one BH8 finger along its coupled curve
// until it touches the object (style two, paper sec. 7.2: the palm is on the object and the
// fingers wrap it).
//
// What. With the palm at X_OH and the spread fixed, the finger's proximal angle t runs from
// its lower limit upward with the coupled distal = t / 3 (before breakaway, hand_state.h).
// Probe points on the finger's grasp side (the fingertip pad origin; the distal link's inner
// face at its joint and middle; the proximal link's inner face at its middle and end; the
// inner faces taken D3 from the link axes, the BH8's pad offset) are tested with the object's
// signed distance. The first t at which a probe reaches the surface (distance <= 0) is found by
// conservative advancement (the step is the smallest probe distance over a bound on the probes'
// speed, so no contact is stepped over, but at least min_step_rad) and then bisection.
// The contact is the surface point nearest the touching probe, with the outward normal there.
// A finger that touches at t = lower limit was inside the object with the hand open: the
// approach itself collides (`blocked_at_open`).
//
// Frames and units: O object, H palm; metres, radians. Thread-safe.
#pragma once

#include <Eigen/Geometry>

#include "server/geometry/object_model.h"
#include "server/hand/barrett_hand_model.h"

namespace graspd::styles {

struct ClosingOptions {
  double min_step_rad = 0.02;
  int bisection_steps = 8;
};

struct FingerClosing {
  bool touched = false;
  bool blocked_at_open = false;
  double proximal_rad = 0.0;  // where it stopped (upper limit if it never touched)
  Eigen::Vector3d p_O = Eigen::Vector3d::Zero();           // contact on the surface
  Eigen::Vector3d n_O = Eigen::Vector3d::Zero();           // outward normal there
  Eigen::Vector3d pad_normal_O = Eigen::Vector3d::Zero();  // inner normal of the touching link
  double closest_m = 0.0;  // smallest probe distance met (the miss when it never touched)
  int queries = 0;         // signed-distance queries made
};

FingerClosing CloseFinger(const geometry::ObjectModel& object, const hand::BarrettHandModel& model,
                          hand::Finger finger, double spread, const Eigen::Isometry3d& X_OH,
                          const ClosingOptions& options = {});

}  // namespace graspd::styles
