// graspd/server/hand/drivetrain.cpp: couplings, TorqueSwitch, encoder conversions.
#include "server/hand/drivetrain.h"

#include <algorithm>
#include <cmath>

namespace graspd::hand {

double CountsPerMotorRevolution(const BarrettHandModel& model, EncoderType encoder) {
  return encoder == EncoderType::kBh8_262 ? model.encoders().bh8_262_counts_per_revolution
                                          : model.encoders().bh8_280_282_counts_per_revolution;
}

double MotorAngleFromCounts(const BarrettHandModel& model, EncoderType encoder, double counts) {
  return counts * (2.0 * M_PI / CountsPerMotorRevolution(model, encoder));
}

double CountsFromMotorAngle(const BarrettHandModel& model, EncoderType encoder,
                            double motor_angle) {
  return motor_angle * (CountsPerMotorRevolution(model, encoder) / (2.0 * M_PI));
}

double SpreadPerCount(const BarrettHandModel& model, EncoderType encoder) {
  return MotorAngleFromCounts(model, encoder, 1.0) / model.drivetrain().spread_ratio;
}

double ProximalPerCount(const BarrettHandModel& model, EncoderType encoder) {
  return MotorAngleFromCounts(model, encoder, 1.0) / model.drivetrain().proximal_ratio;
}

double CoupledDistalPerCount(const BarrettHandModel& model, EncoderType encoder) {
  return MotorAngleFromCounts(model, encoder, 1.0) * model.drivetrain().CoupledDistalRate();
}

double SpreadFromMotor(const BarrettHandModel& model, double spread_motor_angle) {
  return spread_motor_angle / model.drivetrain().spread_ratio;
}

double SpreadMotorFromSpread(const BarrettHandModel& model, double spread) {
  return spread * model.drivetrain().spread_ratio;
}

FingerJointAngles CoupledJointsFromMotor(const BarrettHandModel& model, double motor_angle) {
  const Drivetrain& d = model.drivetrain();
  return {motor_angle / d.proximal_ratio, motor_angle * d.CoupledDistalRate()};
}

double FingerMotorAngle(const BarrettHandModel& model, const HandState& state, Finger finger) {
  const int k = Index(finger);
  const Drivetrain& d = model.drivetrain();
  if (!state.breakaway[k]) return state.proximal[k] * d.proximal_ratio;
  return (state.proximal[k] + state.distal[k]) * d.distal_drive_ratio;
}

void DriveSpread(const BarrettHandModel& model, double spread_motor_angle, HandState& state) {
  state.spread = std::clamp(SpreadFromMotor(model, spread_motor_angle), model.limits().spread_lower,
                            model.limits().spread_upper);
}

void DriveFinger(const BarrettHandModel& model, Finger finger, double motor_angle,
                 bool proximal_blocked, HandState& state) {
  const int k = Index(finger);
  const Drivetrain& d = model.drivetrain();
  const JointLimits& l = model.limits();
  double& proximal = state.proximal[k];
  double& distal = state.distal[k];
  bool& broken = state.breakaway[k];

  if (!broken) {
    const double coupled = motor_angle / d.proximal_ratio;
    // Blocked by contact, or by the proximal stop while still closing: the clutch slips.
    const bool at_stop = coupled > l.proximal_upper;
    if (!proximal_blocked && !at_stop) {
      proximal = std::max(coupled, l.proximal_lower);
      distal = std::clamp(motor_angle * d.CoupledDistalRate(), l.distal_lower, l.distal_upper);
      return;
    }
    broken = true;
    if (at_stop && !proximal_blocked) proximal = l.proximal_upper;
  }
  // Re-engagement: the motor has come back past where the finger broke away (at that point both
  // rules give the same joints, so a finger blocked where it stands stays broken away).
  if (motor_angle < d.proximal_ratio * proximal) {
    broken = false;
    proximal = std::max(motor_angle / d.proximal_ratio, l.proximal_lower);
    distal = std::clamp(motor_angle * d.CoupledDistalRate(), l.distal_lower, l.distal_upper);
    return;
  }
  distal =
      std::clamp(motor_angle * d.BreakawayDistalRate() - proximal, l.distal_lower, l.distal_upper);
}

}  // namespace graspd::hand
