// graspd/server/hand/drivetrain.h: the BH8's motors, couplings, TorqueSwitch and encoders.
//
// Motors. Each finger has one motor; a fourth turns the spread of F1 and F2. Motor angles are
// the motor shaft's angle in radians, zero at the encoder zero. With the ratios of
// BarrettHandModel::drivetrain() (motor : joint; 17.5, 125 and 93.75 on the BH8):
//   spread         = spread_motor / 17.5
//   proximal       = motor / 125                        (until breakaway)
//   proximal + distal = motor / 93.75                   (the distal drive sets the distal
//                                                        link's angle to the palm, always)
// hence before breakaway distal = motor (1/93.75 - 1/125) = motor / 375 = proximal / 3.
//
// TorqueSwitch. When the proximal link is blocked (by the object or its stop) and the drive
// torque exceeds the clutch threshold, the proximal gear free-wheels on the worm shaft: the
// proximal link stays where it is (its worm drive is not back-drivable) and the distal link
// keeps closing at 1/93.75 = 4/375 per motor unit. Opening screws the gear back onto its
// washers; graspd models re-engagement at the motor angle where the finger broke away
// (motor = 125 * proximal), where both rules give the same joint angles, so the joint angles
// are a continuous function of the motor angle along any motion.
//
// Encoders count motor revolutions: the serial BH8-262 has 360 counts per revolution (one per
// motor degree), so its conversions are the paper's 2/35, 1/125 and 1/375 degrees per count for
// spread, proximal and coupled distal; the puck-driven BH8-280/282 has 4096 counts per
// revolution. The paper writes those coefficients in degrees and drops the pi/180 when it puts
// them into its motors (eqs. 32-34, 40, 57); every function here returns radians.
#pragma once

#include "server/hand/barrett_hand_model.h"
#include "server/hand/hand_state.h"

namespace graspd::hand {

enum class EncoderType {
  kBh8_262,      // serial BH8-262: 360 counts per motor revolution
  kBh8_280_282,  // BH8-280 / BH8-282 pucks: 4096 counts per motor revolution
};

double CountsPerMotorRevolution(const BarrettHandModel& model, EncoderType encoder);
// Motor shaft angle (rad) from encoder counts, and back.
double MotorAngleFromCounts(const BarrettHandModel& model, EncoderType encoder, double counts);
double CountsFromMotorAngle(const BarrettHandModel& model, EncoderType encoder, double motor_angle);

// Joint radians per encoder count. For the BH8-262 these are the paper's 2/35, 1/125 and
// 1/375 degrees, in radians.
double SpreadPerCount(const BarrettHandModel& model, EncoderType encoder);
double ProximalPerCount(const BarrettHandModel& model, EncoderType encoder);
double CoupledDistalPerCount(const BarrettHandModel& model, EncoderType encoder);

// Joint angles from motor angles (no limits applied).
double SpreadFromMotor(const BarrettHandModel& model, double spread_motor_angle);
double SpreadMotorFromSpread(const BarrettHandModel& model, double spread);
struct FingerJointAngles {
  double proximal = 0.0, distal = 0.0;
};
FingerJointAngles CoupledJointsFromMotor(const BarrettHandModel& model, double motor_angle);

// The motor angle that gives finger k's current joint angles: 125 proximal before breakaway,
// 93.75 (proximal + distal) after it.
double FingerMotorAngle(const BarrettHandModel& model, const HandState& state, Finger finger);

// Sets the spread joint from the spread motor, clamped to the spread limits.
void DriveSpread(const BarrettHandModel& model, double spread_motor_angle, HandState& state);

// Moves finger k's motor to `motor_angle` and updates its joints and TorqueSwitch flag:
//  * coupled: proximal = motor / 125, distal = motor / 375. If `proximal_blocked` (the caller,
//    e.g. the simulator, found the proximal link stopped by contact), or the proximal link has
//    reached its upper limit, the TorqueSwitch breaks away instead: proximal stays at its
//    current value;
//  * broken away: proximal is held and distal = motor / 93.75 - proximal, until the motor comes
//    back below 125 * proximal, where the finger re-engages and is coupled again.
// Angles are clamped to the joint limits (a motor driving a joint into its stop stalls there).
void DriveFinger(const BarrettHandModel& model, Finger finger, double motor_angle,
                 bool proximal_blocked, HandState& state);

}  // namespace graspd::hand
