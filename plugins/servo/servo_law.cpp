// graspd/plugins/servo/servo_law.cpp: the four steps of the sec. 9 servo (servo_law.h).
#include "plugins/servo/servo_law.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "server/hand/hand_state.h"
#include "server/hand/kinematics.h"

namespace graspd::servo {
namespace {

// A finger whose distal angle is this far from proximal / 3 has broken away (its TorqueSwitch
// let the proximal link stop): the motor then moves the distal joint alone.
constexpr double kBreakawayTolerance_rad = 1e-3;

hand::HandState ToState(const hand::BarrettHandModel& model, const plugin::JointTargets& j) {
  hand::HandState s;
  s.spread = j.spread_rad;
  const double ratio = model.drivetrain().CouplingRatio();
  for (std::size_t k = 0; k < 3; ++k) {
    s.proximal[k] = j.proximal_rad[k];
    s.distal[k] = j.distal_rad[k];
    s.breakaway[k] =
        std::abs(j.distal_rad[k] - ratio * j.proximal_rad[k]) > kBreakawayTolerance_rad;
  }
  return s;
}

double Clamp(double v, double lo, double hi, double margin) {
  return std::clamp(v, lo + margin, std::max(lo + margin, hi - margin));
}

// The admissible interval of a motor rate u whose joints turn at u * k[j] (k[j] > 0) from
// angles a[j] within [lo[j], hi[j]] during dt; it always contains 0, and moves only inward
// from a joint already outside its range.
void MotorRateBounds(std::span<const double> a, std::span<const double> k,
                     std::span<const double> lo, std::span<const double> hi, double dt,
                     double& u_min, double& u_max) {
  u_min = -std::numeric_limits<double>::infinity();
  u_max = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < a.size(); ++j) {
    if (k[j] <= 0.0) continue;
    u_max = std::min(u_max, std::max(0.0, (hi[j] - a[j]) / (k[j] * dt)));
    u_min = std::max(u_min, std::min(0.0, (lo[j] - a[j]) / (k[j] * dt)));
  }
}

}  // namespace

double PoseError(const cga::Motor& M_HO_target, const cga::Motor& M_HO_estimated,
                 const ServoParameters& parameters) {
  const cga::Motor M_OtOe = (M_HO_target.Reverse() * M_HO_estimated).Normalized();
  // A turn by exactly pi about any axis has a logarithm (Log throws only at 2 pi, R = -1, which
  // a normalised motor with R's scalar part taken >= 0 never is: M and -M are the same motion).
  const cga::Motor M = M_OtOe.rotor_part().s < 0.0 ? cga::Motor::FromCoefficients([&] {
    std::array<double, 8> c = M_OtOe.coefficients();
    for (double& x : c)
      x = -x;
    return c;
  }())
                                                   : M_OtOe;
  const cga::Line B = M.Log();
  const double turn = 2.0 * B.Direction().norm() / parameters.angle_scale_rad;
  const double shift = 2.0 * B.Moment().norm() / parameters.length_scale_m;
  return std::sqrt(turn * turn + shift * shift);
}

int ChooseTarget(std::span<const plugin::ControllerTarget> targets,
                 const cga::Motor& M_HO_estimated, int current, const ServoParameters& parameters,
                 std::span<double> errors) {
  if (targets.empty()) throw std::invalid_argument("ChooseTarget: no target to choose from");
  int best = 0;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    errors[i] = PoseError(targets[i].M_HO, M_HO_estimated, parameters);
    if (errors[i] < errors[static_cast<std::size_t>(best)]) best = static_cast<int>(i);
  }
  if (current >= 0 && current < static_cast<int>(targets.size()) &&
      errors[static_cast<std::size_t>(current)] <=
          errors[static_cast<std::size_t>(best)] + parameters.switch_hysteresis) {
    return current;
  }
  return best;
}

plugin::JointTargets BlendJoints(const hand::BarrettHandModel& hand,
                                 const plugin::JointTargets& target,
                                 const plugin::JointTargets& actual, double eps,
                                 const ServoParameters& parameters) {
  const hand::JointLimits& lim = hand.limits();
  const double m = parameters.joint_limit_margin_rad;
  const double ratio = hand.drivetrain().CouplingRatio();
  // Eq. 59's weight of the target. e^{-eps^2} underflows to 0 for eps > 27: the hand waits.
  const double w = std::isfinite(eps) ? std::exp(-eps * eps) : 0.0;
  plugin::JointTargets d;
  const double spread_w = parameters.blend_spread ? w : 1.0;
  d.spread_rad = Clamp(spread_w * target.spread_rad + (1.0 - spread_w) * actual.spread_rad,
                       lim.spread_lower, lim.spread_upper, m);
  for (std::size_t k = 0; k < 3; ++k) {
    const double p_t = target.proximal_rad[k] + parameters.squeeze_rad;
    const double d_t = target.distal_rad[k] + ratio * parameters.squeeze_rad;
    d.proximal_rad[k] = Clamp(w * p_t + (1.0 - w) * actual.proximal_rad[k], lim.proximal_lower,
                              lim.proximal_upper, m);
    d.distal_rad[k] =
        Clamp(w * d_t + (1.0 - w) * actual.distal_rad[k], lim.distal_lower, lim.distal_upper, m);
  }
  return d;
}

Eigen::Matrix<double, 9, 1> FingertipPositions(const hand::BarrettHandModel& hand,
                                               const plugin::JointTargets& joints) {
  hand::HandKinematics kin;
  hand::ComputeHandKinematics(hand, ToState(hand, joints), kin);
  Eigen::Matrix<double, 9, 1> x;
  for (hand::Finger f : hand::kFingers) {
    x.segment<3>(3 * hand::Index(f)) = kin[f].fingertip.Euclidean();
  }
  return x;
}

plugin::JointTargets JointVelocities(const hand::BarrettHandModel& hand,
                                     const plugin::JointTargets& desired,
                                     const plugin::JointTargets& actual, double dt_s,
                                     const ServoParameters& parameters) {
  plugin::JointTargets rate;
  if (!(dt_s > 0.0)) return rate;
  const hand::HandState state = ToState(hand, actual);
  hand::HandKinematics kin;
  hand::ComputeHandKinematics(hand, state, kin);
  hand::HandJacobians jac;
  hand::ComputeHandJacobians(hand, state, kin, jac);
  Eigen::Matrix<double, 9, 1> x_a;
  for (hand::Finger f : hand::kFingers) {
    x_a.segment<3>(3 * hand::Index(f)) = kin[f].fingertip.Euclidean();
  }
  const Eigen::Matrix<double, 9, 1> dx = FingertipPositions(hand, desired) - x_a;

  // Damped least squares on the 4 motors: (J^T J + lambda^2 I) u = J^T dx / dt.
  const Eigen::Matrix<double, 9, 4>& J = jac.motors;
  const double l2 = parameters.dls_damping_m * parameters.dls_damping_m;
  const Eigen::Matrix4d A = J.transpose() * J + l2 * Eigen::Matrix4d::Identity();
  Eigen::Vector4d u = A.ldlt().solve(J.transpose() * dx) / dt_s;

  // Joint rates per motor radian per second (drivetrain.h).
  const hand::Drivetrain& dr = hand.drivetrain();
  const double k_spread = 1.0 / dr.spread_ratio;
  std::array<double, 3> k_prox{}, k_dist{};
  for (std::size_t k = 0; k < 3; ++k) {
    k_prox[k] = state.breakaway[k] ? 0.0 : 1.0 / dr.proximal_ratio;
    k_dist[k] = state.breakaway[k] ? dr.BreakawayDistalRate() : dr.CoupledDistalRate();
  }

  // One common factor for the speed limits: keeps the descent direction.
  double scale = 1.0;
  auto limit = [&scale](double joint_rate, double max_rate) {
    if (std::abs(joint_rate) > max_rate) scale = std::min(scale, max_rate / std::abs(joint_rate));
  };
  limit(u(0) * k_spread, parameters.max_spread_speed_rad_s);
  for (std::size_t k = 0; k < 3; ++k) {
    limit(u(static_cast<int>(k) + 1) * k_prox[k], parameters.max_proximal_speed_rad_s);
    limit(u(static_cast<int>(k) + 1) * k_dist[k], parameters.max_distal_speed_rad_s);
  }
  u *= scale;

  // Then each motor is cut so that none of its joints passes a limit within dt.
  const hand::JointLimits& lim = hand.limits();
  const double m = parameters.joint_limit_margin_rad;
  double lo = 0.0, hi = 0.0;
  {
    const std::array<double, 1> a{actual.spread_rad}, k{k_spread};
    const std::array<double, 1> l{lim.spread_lower + m}, h{lim.spread_upper - m};
    MotorRateBounds(a, k, l, h, dt_s, lo, hi);
    u(0) = std::clamp(u(0), lo, hi);
  }
  for (std::size_t f = 0; f < 3; ++f) {
    const std::array<double, 2> a{actual.proximal_rad[f], actual.distal_rad[f]};
    const std::array<double, 2> k{k_prox[f], k_dist[f]};
    const std::array<double, 2> l{lim.proximal_lower + m, lim.distal_lower + m};
    const std::array<double, 2> h{lim.proximal_upper - m, lim.distal_upper - m};
    MotorRateBounds(a, k, l, h, dt_s, lo, hi);
    const int i = static_cast<int>(f) + 1;
    u(i) = std::clamp(u(i), lo, hi);
  }

  rate.spread_rad = u(0) * k_spread;
  for (std::size_t k = 0; k < 3; ++k) {
    rate.proximal_rad[k] = u(static_cast<int>(k) + 1) * k_prox[k];
    rate.distal_rad[k] = u(static_cast<int>(k) + 1) * k_dist[k];
  }
  return rate;
}

plugin::ControlOutput ServoStep(const plugin::ControlInput& input, int current_target,
                                const ServoParameters& parameters) {
  plugin::ControlOutput out;
  std::array<double, 64> small{};
  std::vector<double> large;
  std::span<double> errors;
  if (input.targets.size() <= small.size()) {
    errors = std::span<double>(small.data(), input.targets.size());
  } else {
    large.resize(input.targets.size());
    errors = large;
  }
  out.chosen_target =
      ChooseTarget(input.targets, input.M_HO_estimated, current_target, parameters, errors);
  const plugin::ControllerTarget& target =
      input.targets[static_cast<std::size_t>(out.chosen_target)];
  out.pose_error = errors[static_cast<std::size_t>(out.chosen_target)];
  out.joints_desired =
      BlendJoints(*input.hand, target.joints, input.joints_actual, out.pose_error, parameters);
  out.joint_velocity_rad_s =
      JointVelocities(*input.hand, out.joints_desired, input.joints_actual, input.dt_s, parameters);
  return out;
}

}  // namespace graspd::servo
