// graspd/server/hand/hand_state.cpp: construction and validation of joint states.
#include "server/hand/hand_state.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "server/common/check.h"

namespace graspd::hand {
namespace {

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

void CheckJoint(double value, double lower, double upper, const std::string& name) {
  GRASPD_CHECK_ARG(std::isfinite(value),
                   "HandState: " + name + " must be finite (got " + Number(value) + ")");
  GRASPD_CHECK_ARG(value >= lower && value <= upper, "HandState: " + name + " = " + Number(value) +
                                                         " rad is outside [" + Number(lower) +
                                                         ", " + Number(upper) + "] rad");
}

}  // namespace

HandState CoupledHandState(const BarrettHandModel& model, double spread,
                           const std::array<double, 3>& proximal) {
  const double ratio = model.drivetrain().CouplingRatio();
  HandState state;
  state.spread = spread;
  state.proximal = proximal;
  for (int k = 0; k < 3; ++k)
    state.distal[k] = ratio * proximal[k];
  return state;
}

bool IsWithinLimits(const BarrettHandModel& model, const HandState& state, double tolerance) {
  const JointLimits& l = model.limits();
  auto inside = [tolerance](double v, double lower, double upper) {
    return v >= lower - tolerance && v <= upper + tolerance;  // false for NaN
  };
  if (!inside(state.spread, l.spread_lower, l.spread_upper)) return false;
  for (int k = 0; k < 3; ++k) {
    if (!inside(state.proximal[k], l.proximal_lower, l.proximal_upper)) return false;
    if (!inside(state.distal[k], l.distal_lower, l.distal_upper)) return false;
  }
  return true;
}

void CheckHandState(const BarrettHandModel& model, const HandState& state,
                    double coupling_tolerance) {
  const JointLimits& l = model.limits();
  CheckJoint(state.spread, l.spread_lower, l.spread_upper, "spread");
  const double ratio = model.drivetrain().CouplingRatio();
  for (Finger f : kFingers) {
    const int k = Index(f);
    const std::string name(FingerName(f));
    CheckJoint(state.proximal[k], l.proximal_lower, l.proximal_upper, name + " proximal");
    CheckJoint(state.distal[k], l.distal_lower, l.distal_upper, name + " distal");
    if (!state.breakaway[k]) {
      GRASPD_CHECK_ARG(std::fabs(state.distal[k] - ratio * state.proximal[k]) <= coupling_tolerance,
                       "HandState: " + name + " is coupled (no breakaway) but distal " +
                           Number(state.distal[k]) +
                           " rad != proximal / 3 = " + Number(ratio * state.proximal[k]) + " rad");
    }
  }
}

}  // namespace graspd::hand
