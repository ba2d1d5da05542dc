// graspd/server/sim/detail/phase_motion.cpp: palm paths and object loads per phase.
#include "server/sim/detail/phase_motion.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <variant>

namespace graspd::sim::detail {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

}  // namespace

double SmoothStep(double u) {
  const double x = std::clamp(u, 0.0, 1.0);
  return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}

double PhaseDuration(const Phase& phase) {
  return std::visit(Overloaded{[](const ClosePhase& p) { return p.max_duration_s; },
                               [](const auto& p) { return p.duration_s; }},
                    phase);
}

Eigen::Isometry3d PalmPose(const Phase& phase, const Eigen::Isometry3d& X_WH_start, double tau) {
  return std::visit(
      Overloaded{
          [&](const ApproachPhase& p) {
            const double s = SmoothStep(tau / p.duration_s);
            return Eigen::Isometry3d(X_WH_start * Eigen::Translation3d(0.0, 0.0, p.distance_m * s));
          },
          [&](const LiftPhase& p) {
            const double s = SmoothStep(tau / p.duration_s);
            return Eigen::Isometry3d(Eigen::Translation3d(p.distance_m * s * p.direction_W) *
                                     X_WH_start);
          },
          [&](const ShakePhase& p) {
            // The envelope rises over the first period and falls over the last one.
            const double period = 1.0 / p.frequency_hz;
            const double envelope =
                SmoothStep(tau / period) * SmoothStep((p.duration_s - tau) / period);
            const double x =
                p.amplitude_m * envelope * std::sin(2.0 * std::numbers::pi * p.frequency_hz * tau);
            return Eigen::Isometry3d(Eigen::Translation3d(x * p.axis_W) * X_WH_start);
          },
          [&](const auto&) { return X_WH_start; }},
      phase);
}

ObjectLoad PhaseLoad(const Phase& phase, const TrialProtocol& protocol, double mass_kg,
                     const Eigen::Matrix3d& R_WH, double tau) {
  const Eigen::Vector3d down = -protocol.gravity_m_s2 * Eigen::Vector3d::UnitZ();
  ObjectLoad load;
  std::visit(Overloaded{[&](const ApproachPhase&) {
                          if (protocol.gravity_while_closing) load.gravity_W = down;
                        },
                        [&](const ClosePhase&) {
                          if (protocol.gravity_while_closing) load.gravity_W = down;
                        },
                        [&](const GravityPhase& p) {
                          load.gravity_W = protocol.gravity_m_s2 * (R_WH * p.direction_H);
                        },
                        [&](const TugPhase& p) {
                          if (p.with_gravity) load.gravity_W = down;
                          const double ramp = p.ramp_s > 0.0 ? std::min(1.0, tau / p.ramp_s) : 1.0;
                          load.force_W = ramp * p.load_factor * mass_kg * protocol.gravity_m_s2 *
                                         (R_WH * p.direction_H);
                        },
                        [&](const auto&) { load.gravity_W = down; }},
             phase);
  return load;
}

void VelocityBetween(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double h,
                     Eigen::Vector3d& v_W, Eigen::Vector3d& omega_W) {
  v_W = (b.translation() - a.translation()) / h;
  if (b.linear() == a.linear()) {  // every preset phase translates the palm
    omega_W.setZero();
    return;
  }
  const Eigen::AngleAxisd turn(Eigen::Matrix3d(b.linear() * a.linear().transpose()));
  omega_W = turn.axis() * (turn.angle() / h);
}

}  // namespace graspd::sim::detail
