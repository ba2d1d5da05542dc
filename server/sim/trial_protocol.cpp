// graspd/server/sim/trial_protocol.cpp: protocol presets and validation.
#include "server/sim/trial_protocol.h"

#include <cmath>
#include <iterator>

#include "server/common/check.h"
#include "server/common/strings.h"
#include "server/sim/sim_settings.h"

namespace graspd::sim {
namespace {

constexpr double kMaxPhaseDuration_s = 60.0;
constexpr double kUnitTolerance = 1e-6;

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

std::vector<Phase> Grasp() {
  return {ApproachPhase{}, ClosePhase{}};
}

std::vector<Phase> Lifted() {
  std::vector<Phase> phases = Grasp();
  phases.emplace_back(LiftPhase{});
  phases.emplace_back(HoldPhase{});
  return phases;
}

class Checker {
 public:
  Checker(std::size_t index, std::string_view kind) : index_(index), kind_(kind) {}
  void Duration(double value, const char* field) const {
    GRASPD_CHECK_ARG(
        std::isfinite(value) && value > 0.0 && value <= kMaxPhaseDuration_s,
        Cat(Where(field), " = ", value, ": must lie in (0, ", kMaxPhaseDuration_s, "] s"));
  }
  void NonNegative(double value, const char* field) const {
    GRASPD_CHECK_ARG(std::isfinite(value) && value >= 0.0,
                     Cat(Where(field), " = ", value, ": must be finite and >= 0"));
  }
  void Positive(double value, const char* field) const {
    GRASPD_CHECK_ARG(std::isfinite(value) && value > 0.0,
                     Cat(Where(field), " = ", value, ": must be finite and > 0"));
  }
  void Unit(const Eigen::Vector3d& v, const char* field) const {
    GRASPD_CHECK_ARG(
        v.allFinite() && std::abs(v.norm() - 1.0) <= kUnitTolerance,
        Cat(Where(field), " = (", v.x(), ", ", v.y(), ", ", v.z(), "): must be a unit vector"));
  }

 private:
  std::string Where(const char* field) const {
    return Cat("protocol.phases[", index_, "] (", kind_, ").", field);
  }
  std::size_t index_;
  std::string_view kind_;
};

void CheckThreshold(double value, const char* field) {
  GRASPD_CHECK_ARG(std::isfinite(value) && value > 0.0,
                   Cat("protocol.thresholds.", field, " = ", value, ": must be finite and > 0"));
}

}  // namespace

std::string_view PhaseKindName(const Phase& phase) {
  return std::visit(Overloaded{[](const ApproachPhase&) { return std::string_view("approach"); },
                               [](const ClosePhase&) { return std::string_view("close"); },
                               [](const LiftPhase&) { return std::string_view("lift"); },
                               [](const HoldPhase&) { return std::string_view("hold"); },
                               [](const ShakePhase&) { return std::string_view("shake"); },
                               [](const GravityPhase&) { return std::string_view("gravity"); },
                               [](const TugPhase&) { return std::string_view("tug"); }},
                    phase);
}

TrialProtocol LiftProtocol() {
  TrialProtocol p;
  p.name = "lift";
  p.phases = Lifted();
  return p;
}

TrialProtocol ShakeProtocol(double amplitude_m, double frequency_hz, double duration_s) {
  TrialProtocol p;
  p.name = "shake";
  p.phases = Lifted();
  const Eigen::Vector3d axes[] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()};
  for (const Eigen::Vector3d& axis : axes) {
    ShakePhase shake;
    shake.axis_W = axis;
    shake.amplitude_m = amplitude_m;
    shake.frequency_hz = frequency_hz;
    shake.duration_s = duration_s / static_cast<double>(std::size(axes));
    p.phases.emplace_back(shake);
  }
  return p;
}

TrialProtocol Gravity6Protocol(double duration_s) {
  TrialProtocol p;
  p.name = "gravity6";
  p.phases = Grasp();
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      GravityPhase g;
      g.direction_H = sign * Eigen::Vector3d::Unit(axis);
      g.duration_s = duration_s;
      p.phases.emplace_back(g);
    }
  }
  return p;
}

TrialProtocol TugProtocol(double load_factor, double duration_s) {
  TrialProtocol p;
  p.name = "tug";
  p.phases = Lifted();
  const Eigen::Vector3d directions[] = {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(),
                                        Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY(),
                                        Eigen::Vector3d::UnitZ()};
  for (const Eigen::Vector3d& d : directions) {
    TugPhase tug;
    tug.direction_H = d;
    tug.load_factor = load_factor;
    tug.duration_s = duration_s;
    p.phases.emplace_back(tug);
  }
  return p;
}

TrialProtocol ProtocolPreset(std::string_view name) {
  if (name == "lift") return LiftProtocol();
  if (name == "shake") return ShakeProtocol();
  if (name == "gravity6") return Gravity6Protocol();
  if (name == "tug") return TugProtocol();
  ThrowInvalidArgument(
      Cat("unknown trial protocol '", name, "': known presets are lift, shake, gravity6, tug"));
}

void ValidateProtocol(const TrialProtocol& protocol) {
  GRASPD_CHECK_ARG(!protocol.phases.empty(), "protocol.phases is empty");
  bool has_close = false;
  for (std::size_t i = 0; i < protocol.phases.size(); ++i) {
    const Phase& phase = protocol.phases[i];
    const Checker c(i, PhaseKindName(phase));
    std::visit(Overloaded{[&](const ApproachPhase& p) {
                            c.NonNegative(p.distance_m, "distance_m");
                            c.Duration(p.duration_s, "duration_s");
                          },
                          [&](const ClosePhase& p) {
                            has_close = true;
                            c.NonNegative(p.proximal_speed_rad_s, "proximal_speed_rad_s");
                            c.Duration(p.max_duration_s, "max_duration_s");
                            c.NonNegative(p.min_duration_s, "min_duration_s");
                          },
                          [&](const LiftPhase& p) {
                            c.NonNegative(p.distance_m, "distance_m");
                            c.Duration(p.duration_s, "duration_s");
                            c.Unit(p.direction_W, "direction_W");
                          },
                          [&](const HoldPhase& p) { c.Duration(p.duration_s, "duration_s"); },
                          [&](const ShakePhase& p) {
                            c.Unit(p.axis_W, "axis_W");
                            c.NonNegative(p.amplitude_m, "amplitude_m");
                            c.Positive(p.frequency_hz, "frequency_hz");
                            c.Duration(p.duration_s, "duration_s");
                          },
                          [&](const GravityPhase& p) {
                            c.Unit(p.direction_H, "direction_H");
                            c.Duration(p.duration_s, "duration_s");
                          },
                          [&](const TugPhase& p) {
                            c.Unit(p.direction_H, "direction_H");
                            c.NonNegative(p.load_factor, "load_factor");
                            c.NonNegative(p.ramp_s, "ramp_s");
                            c.Duration(p.duration_s, "duration_s");
                          }},
               phase);
  }
  GRASPD_CHECK_ARG(has_close, Cat("protocol '", protocol.name, "' has no close phase"));
  GRASPD_CHECK_ARG(
      std::isfinite(protocol.gravity_m_s2) && protocol.gravity_m_s2 >= 0.0,
      Cat("protocol.gravity_m_s2 = ", protocol.gravity_m_s2, ": must be finite and >= 0"));
  GRASPD_CHECK_ARG(
      std::isfinite(protocol.fixture_break_force_n) && protocol.fixture_break_force_n > 0,
      Cat("protocol.fixture_break_force_n = ", protocol.fixture_break_force_n,
          ": must be finite and > 0"));
  const TrialThresholds& t = protocol.thresholds;
  CheckThreshold(t.slip_distance_m, "slip_distance_m");
  CheckThreshold(t.slip_rotation_rad, "slip_rotation_rad");
  CheckThreshold(t.slip_verdict_s, "slip_verdict_s");
  CheckThreshold(t.drop_distance_m, "drop_distance_m");
  CheckThreshold(t.contact_persistence_s, "contact_persistence_s");
  CheckThreshold(t.contact_distance_m, "contact_distance_m");
  CheckThreshold(t.closing_push_limit_m, "closing_push_limit_m");
  CheckThreshold(t.start_penetration_m, "start_penetration_m");
  CheckThreshold(t.stable_speed_m_s, "stable_speed_m_s");
  CheckThreshold(t.stable_angular_speed_rad_s, "stable_angular_speed_rad_s");
  CheckThreshold(t.stable_window_s, "stable_window_s");
  CheckThreshold(t.max_speed_m_s, "max_speed_m_s");
  CheckThreshold(t.max_angular_speed_rad_s, "max_angular_speed_rad_s");
  CheckThreshold(t.max_distance_m, "max_distance_m");
  CheckThreshold(t.max_penetration_m, "max_penetration_m");
  CheckThreshold(t.max_joint_speed_rad_s, "max_joint_speed_rad_s");
  GRASPD_CHECK_ARG(t.max_joint_speed_rad_s <= kJointSpeedClamp_rad_s,
                   Cat("protocol.thresholds.max_joint_speed_rad_s = ", t.max_joint_speed_rad_s,
                       ": must be at most ", kJointSpeedClamp_rad_s,
                       " rad/s (Bullet clamps joint speeds there, so the check could never fire)"));
}

}  // namespace graspd::sim
