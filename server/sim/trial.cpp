// graspd/server/sim/trial.cpp: running one grasp trial and judging it.
#include "server/sim/trial.h"

#include <algorithm>
#include <cmath>
#include <variant>

#include "server/common/check.h"
#include "server/common/strings.h"
#include "server/geometry/seeded_random.h"
#include "server/hand/hand_state.h"
#include "server/sim/detail/phase_motion.h"
#include "server/sim/detail/trial_world.h"

namespace graspd::sim {
namespace {

constexpr double kMm = 1000.0;
constexpr double kFixtureWindow_s = 0.02;
constexpr double kDeg = 180.0 / 3.14159265358979323846;
// Bullet clamps a pair's combined friction to this (btManifoldResult).
constexpr double kBulletMaxFriction = 10.0;
constexpr std::array<HandLink, 3> kProximalLinks = {HandLink::kF1Proximal, HandLink::kF2Proximal,
                                                    HandLink::kF3Proximal};

bool IsClosing(const Phase& phase) {
  return std::holds_alternative<ApproachPhase>(phase) || std::holds_alternative<ClosePhase>(phase);
}

// The first non-finite number of the request's physical inputs, or empty.
std::string NonFiniteInput(const TrialRequest& r) {
  for (double c : r.grasp.M_OH.coefficients()) {
    if (!std::isfinite(c)) return "grasp.M_OH";
  }
  if (!std::isfinite(r.grasp.spread_rad)) return "grasp.spread_rad";
  for (double q : r.grasp.preshape_proximal_rad) {
    if (!std::isfinite(q)) return "grasp.preshape_proximal_rad";
  }
  if (!r.X_WO.matrix().allFinite()) return "X_WO";
  if (!std::isfinite(r.object_friction)) return "object_friction";
  if (!std::isfinite(r.hand_friction)) return "hand_friction";
  if (!std::isfinite(r.torsional_friction_m)) return "torsional_friction_m";
  if (!std::isfinite(r.object_pose_noise.position_m)) return "object_pose_noise.position_m";
  if (!std::isfinite(r.object_pose_noise.rotation_rad)) return "object_pose_noise.rotation_rad";
  return {};
}

void ValidateRequest(const TrialRequest& r) {
  GRASPD_CHECK_ARG(r.hand != nullptr, "TrialRequest.hand is null");
  GRASPD_CHECK_ARG(r.object != nullptr, "TrialRequest.object is null");
  ValidateSolverSettings(r.solver);
  ValidateHandDriveSettings(r.drive);
  ValidateProtocol(r.protocol);
  GRASPD_CHECK_ARG(!(r.object_friction < 0.0),
                   Cat("TrialRequest.object_friction = ", r.object_friction, ": must be >= 0"));
  GRASPD_CHECK_ARG(!(r.hand_friction < 0.0),
                   Cat("TrialRequest.hand_friction = ", r.hand_friction, ": must be >= 0"));
  GRASPD_CHECK_ARG(
      !(r.torsional_friction_m < 0.0),
      Cat("TrialRequest.torsional_friction_m = ", r.torsional_friction_m, ": must be >= 0"));
  GRASPD_CHECK_ARG(
      !(r.object_pose_noise.position_m < 0.0) && !(r.object_pose_noise.rotation_rad < 0.0),
      "TrialRequest.object_pose_noise: position_m and rotation_rad must be >= 0");
  GRASPD_CHECK_ARG(
      std::isfinite(r.trajectory.rate_hz) && r.trajectory.rate_hz >= 0.0,
      Cat("TrialRequest.trajectory.rate_hz = ", r.trajectory.rate_hz, ": must be finite and >= 0"));
  GRASPD_CHECK_ARG(r.trajectory.max_samples >= 1 && r.trajectory.max_samples <= 1000000,
                   Cat("TrialRequest.trajectory.max_samples = ", r.trajectory.max_samples,
                       ": must lie in [1, 1000000]"));
  GRASPD_CHECK_ARG(r.trajectory.max_events >= 1 && r.trajectory.max_events <= 1000000,
                   Cat("TrialRequest.trajectory.max_events = ", r.trajectory.max_events,
                       ": must lie in [1, 1000000]"));
}

// X_WO displaced by the seed's draw (trial.h, object_pose_noise); X_WO itself without noise.
Eigen::Isometry3d PerturbedObjectPose(const TrialRequest& r) {
  const TrialRequest::PoseNoise& noise = r.object_pose_noise;
  if (noise.position_m == 0.0 && noise.rotation_rad == 0.0) return r.X_WO;
  geometry::SeededRandom random(r.seed);
  Eigen::Vector3d t;
  for (int i = 0; i < 3; ++i)
    t(i) = random.Uniform(-noise.position_m, noise.position_m);
  // A uniform axis from a uniform z and azimuth.
  const double z = random.Uniform(-1.0, 1.0);
  const double phi = random.Uniform(0.0, 2.0 * 3.14159265358979323846);
  const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
  const Eigen::Vector3d axis(rho * std::cos(phi), rho * std::sin(phi), z);
  const double angle = random.Uniform(-noise.rotation_rad, noise.rotation_rad);
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  delta.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  delta.translation() = t;
  return r.X_WO * delta;
}

double RotationAngle(const Eigen::Matrix3d& R) {
  const double c = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  return std::acos(c);
}

class TrialRunner {
 public:
  explicit TrialRunner(const TrialRequest& r)
      : r_(r),
        t_(r.protocol.thresholds),
        h_(r.solver.time_step_s),
        control_dt_(r.solver.time_step_s * r.solver.substeps) {}

  TrialResult Run();

 private:
  bool RunPhase(int index);
  bool PhysicsStep(const Phase& phase, const Eigen::Isometry3d& X_start,
                   const Eigen::Matrix3d& R_WH, double tau, int index);
  bool Sane(std::string& why) const;
  void FinishClosing(int index, const detail::ContactScan& scan);
  void Judge(int index, const detail::ContactScan& scan, PhaseSummary& summary);
  void TrackStability(const detail::ContactScan& scan);
  void Fail(Outcome outcome, int index, std::string reason);
  void Event(EventKind kind, int phase, int index, std::string detail);
  void Sample(int phase, int contacts);

  const TrialRequest& r_;
  const TrialThresholds& t_;
  double h_, control_dt_;
  TrialResult result_;
  std::unique_ptr<detail::TrialWorld> world_;
  Eigen::Isometry3d palm_ = Eigen::Isometry3d::Identity();  // X_WH at the current time
  Eigen::Vector3d palm_v_ = Eigen::Vector3d::Zero(), palm_w_ = Eigen::Vector3d::Zero();
  double time_ = 0.0;
  bool failed_ = false;
  bool stop_ = false;          // the trial ends after this control step
  bool slip_pending_ = false;  // slipped; watching whether it turns into a drop
  double slip_deadline_ = 0.0;
  bool closed_ = false;  // the first Close phase has ended
  bool first_contact_ = false;
  bool object_fixed_ = false;
  bool palm_stopped_ = false;  // a guarded approach met the object
  double fixture_load_ = 0.0;  // N, averaged
  double close_start_ = kNotMeasured;
  Eigen::Vector3d start_centre_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d ref_p_HCm_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ref_R_HO_ = Eigen::Matrix3d::Identity();
  double no_contact_time_ = 0.0;
  double stable_time_ = 0.0, stable_since_ = 0.0;
  int samples_taken_ = 0;
};

void TrialRunner::Event(EventKind kind, int phase, int index, std::string detail) {
  Trajectory& tr = result_.trajectory;
  if (static_cast<int>(tr.events.size()) >= r_.trajectory.max_events) {
    tr.truncated = true;
    return;
  }
  tr.events.push_back({time_, kind, phase, index, std::move(detail)});
}

void TrialRunner::Sample(int phase, int contacts) {
  if (r_.trajectory.rate_hz <= 0.0) return;
  if (time_ + 1e-12 < samples_taken_ / r_.trajectory.rate_hz) return;
  while (samples_taken_ / r_.trajectory.rate_hz <= time_ + 1e-12)
    ++samples_taken_;
  Trajectory& tr = result_.trajectory;
  if (static_cast<int>(tr.samples.size()) >= r_.trajectory.max_samples) {
    tr.truncated = true;
    return;
  }
  TrajectorySample s;
  s.t_s = time_;
  s.phase = phase;
  const hand::HandState q = world_->hand().State();
  s.spread_rad = q.spread;
  s.proximal_rad = q.proximal;
  s.distal_rad = q.distal;
  s.p_WH = palm_.translation();
  s.q_WH = Eigen::Quaterniond(palm_.linear());
  const Eigen::Isometry3d X_WO = world_->ObjectPose();
  s.p_WO = X_WO.translation();
  s.q_WO = Eigen::Quaterniond(X_WO.linear());
  s.contact_count = contacts;
  tr.samples.push_back(s);
}

void TrialRunner::Fail(Outcome outcome, int index, std::string reason) {
  // A later drop or blow-up overrides an earlier slip (only when the trial went on after it).
  if (failed_ && !(result_.outcome == Outcome::kSlipped && outcome != Outcome::kSlipped)) return;
  failed_ = true;
  if (outcome != Outcome::kSlipped) stop_ = true;
  result_.outcome = outcome;
  result_.failed_phase = index;
  result_.failure_time_s = time_;
  Event(EventKind::kFailure, index, -1, Cat(OutcomeName(outcome), ": ", reason));
  result_.reason = std::move(reason);
}

bool TrialRunner::Sane(std::string& why) const {
  if (!world_->ObjectFinite()) {
    why = "the object's state is not finite";
    return false;
  }
  if (!world_->hand().IsFinite()) {
    why = "the hand's joint state is not finite";
    return false;
  }
  const double v = world_->ObjectVelocity().norm();
  if (v > t_.max_speed_m_s) {
    why = Cat("the object moves at ", v, " m/s (limit ", t_.max_speed_m_s, ")");
    return false;
  }
  const double w = world_->ObjectAngularVelocity().norm();
  if (w > t_.max_angular_speed_rad_s) {
    why = Cat("the object spins at ", w, " rad/s (limit ", t_.max_angular_speed_rad_s, ")");
    return false;
  }
  const double d = (world_->ObjectCentre() - palm_.translation()).norm();
  if (d > t_.max_distance_m) {
    why = Cat("the object is ", d, " m from the palm (limit ", t_.max_distance_m, ")");
    return false;
  }
  const double q = world_->hand().MaxJointSpeed();
  if (q > t_.max_joint_speed_rad_s) {
    why = Cat("a finger joint turns at ", q, " rad/s (limit ", t_.max_joint_speed_rad_s, ")");
    return false;
  }
  return true;
}

bool TrialRunner::PhysicsStep(const Phase& phase, const Eigen::Isometry3d& X_start,
                              const Eigen::Matrix3d& R_WH, double tau, int index) {
  const Eigen::Isometry3d next = palm_stopped_ ? palm_ : detail::PalmPose(phase, X_start, tau + h_);
  detail::VelocityBetween(palm_, next, h_, palm_v_, palm_w_);
  world_->SetPalmMotion(palm_, palm_v_, palm_w_);
  const detail::ObjectLoad load =
      detail::PhaseLoad(phase, r_.protocol, r_.object->mass_kg(), R_WH, tau);
  world_->SetObjectGravity(load.gravity_W);
  if (!load.force_W.isZero(0.0)) world_->ApplyObjectForce(load.force_W);
  world_->Step();
  ++result_.steps;
  time_ += h_;
  palm_ = next;
  if (r_.cancelled != nullptr && r_.cancelled->load(std::memory_order_relaxed)) {
    Fail(Outcome::kCancelled, index, Cat("cancelled at t = ", time_, " s"));
    return false;
  }
  std::string why;
  if (!Sane(why)) {
    Fail(Outcome::kUnstable, index,
         Cat("simulation unstable in ", PhaseKindName(phase), " (phase ", index, ") at t = ", time_,
             " s: ", why));
    return false;
  }
  return true;
}

void TrialRunner::TrackStability(const detail::ContactScan& scan) {
  if (std::isnan(close_start_) || !std::isnan(result_.metrics.time_to_stable_s)) return;
  const Eigen::Vector3d c = world_->ObjectCentre();
  const Eigen::Vector3d v_palm_at_c = palm_v_ + palm_w_.cross(c - palm_.translation());
  const double v = (world_->ObjectVelocity() - v_palm_at_c).norm();
  const double w = (world_->ObjectAngularVelocity() - palm_w_).norm();
  // Stable: the fingers have stopped closing, at least two links hold the object, and it rests
  // relative to the palm.
  if (scan.links >= 2 && world_->hand().AllClosingStalled() && v < t_.stable_speed_m_s &&
      w < t_.stable_angular_speed_rad_s) {
    if (stable_time_ == 0.0) stable_since_ = time_ - control_dt_;
    stable_time_ += control_dt_;
    if (stable_time_ >= t_.stable_window_s - 1e-12) {
      result_.metrics.time_to_stable_s = std::max(0.0, stable_since_ - close_start_);
    }
  } else {
    stable_time_ = 0.0;
  }
}

void TrialRunner::FinishClosing(int index, const detail::ContactScan& scan) {
  closed_ = true;
  result_.metrics.closing_time_s = time_ - close_start_;
  result_.metrics.closing_contact_links = scan.links;
  Event(EventKind::kClosingDone, index, -1,
        Cat(scan.count, " contact points on ", scan.links, " links"));

  std::vector<SimContact> contacts = scan.contacts;
  if (static_cast<int>(contacts.size()) > metrics::kMaxContacts) {
    std::stable_sort(contacts.begin(), contacts.end(),
                     [](const SimContact& a, const SimContact& b) {
                       return a.normal_force_n > b.normal_force_n;
                     });
    contacts.resize(metrics::kMaxContacts);
  }
  result_.closing_contacts = contacts;

  const Eigen::Isometry3d X_HW = palm_.inverse();
  ref_p_HCm_ = X_HW * world_->ObjectCentre();
  ref_R_HO_ = (X_HW * world_->ObjectPose()).linear();

  const bool pressing = std::any_of(contacts.begin(), contacts.end(),
                                    [](const SimContact& c) { return c.normal_force_n > 0.0; });
  if (!r_.compute_quality) {
    result_.quality_note = "not requested";
  } else if (!pressing) {
    result_.quality_note = "no contact presses on the object when closing ends";
  } else {
    // One contact per touching link: its pressing points' force-weighted centroid and normal.
    // The links' patches are what the grasp is made of; a dozen near-duplicate manifold points
    // would only multiply the wrench hull's cost (qhull, ~N^3) without changing its shape.
    std::array<Eigen::Vector3d, kHandLinkCount> p_sum, n_sum;
    std::array<double, kHandLinkCount> f_sum{};
    for (int i = 0; i < kHandLinkCount; ++i) {
      p_sum[static_cast<std::size_t>(i)].setZero();
      n_sum[static_cast<std::size_t>(i)].setZero();
    }
    for (const SimContact& c : contacts) {
      if (!(c.normal_force_n > 0.0)) continue;
      const auto l = static_cast<std::size_t>(c.link);
      p_sum[l] += c.normal_force_n * c.p_OC;
      n_sum[l] += c.normal_force_n * c.n_O;
      f_sum[l] += c.normal_force_n;
    }
    std::vector<metrics::Contact> mc;
    for (std::size_t l = 0; l < f_sum.size(); ++l) {
      if (f_sum[l] > 0.0 && n_sum[l].norm() > 0.0) {
        mc.push_back({p_sum[l] / f_sum[l], n_sum[l].normalized()});
      }
    }
    metrics::GraspQualityOptions options;
    options.compute_volume = r_.quality_volume;
    options.compute_epsilon_linf = r_.quality_epsilon_linf;
    options.friction.mu = std::min(kBulletMaxFriction, r_.hand_friction * r_.object_friction);
    options.torque.p_OR = r_.object->mass_properties().p_OCm;
    metrics::GraspQualityWorkspace workspace;
    try {
      result_.quality = metrics::EvaluateGraspQuality(mc, options, workspace);
      result_.has_quality = true;
    } catch (const std::exception& e) {
      result_.quality_note = Cat("analytic metrics failed: ", e.what());
    }
  }

  const double pushed = (world_->ObjectCentre() - start_centre_W_).norm();
  if (scan.count == 0) {
    Fail(Outcome::kNotReached, index,
         Cat("no hand link touches the object when closing ends (it moved ", pushed * kMm,
             " mm while the hand closed)"));
    return;
  }
  if (pushed > t_.closing_push_limit_m) {
    Fail(Outcome::kNotReached, index,
         Cat("the hand pushed the object ", pushed * kMm, " mm away while closing (limit ",
             t_.closing_push_limit_m * kMm, " mm)"));
  }
}

void TrialRunner::Judge(int index, const detail::ContactScan& scan, PhaseSummary& summary) {
  const Eigen::Isometry3d X_HW = palm_.inverse();
  const double slip = (X_HW * world_->ObjectCentre() - ref_p_HCm_).norm();
  const double turn = RotationAngle(ref_R_HO_.transpose() * (X_HW * world_->ObjectPose()).linear());
  TrialMetrics& m = result_.metrics;
  m.slip_distance_m = std::max(m.slip_distance_m, slip);
  m.slip_rotation_rad = std::max(m.slip_rotation_rad, turn);
  m.final_slip_m = slip;
  m.final_rotation_rad = turn;
  summary.max_slip_m = std::max(summary.max_slip_m, slip);
  summary.max_rotation_rad = std::max(summary.max_rotation_rad, turn);

  const std::string_view kind = PhaseKindName(r_.protocol.phases[static_cast<std::size_t>(index)]);
  if (scan.count == 0) {
    if (no_contact_time_ == 0.0)
      Event(EventKind::kContactLost, index, -1, "no hand-object contact");
    no_contact_time_ += control_dt_;
  } else {
    no_contact_time_ = 0.0;
  }
  if (slip >= t_.drop_distance_m || no_contact_time_ >= t_.contact_persistence_s - 1e-12) {
    Fail(Outcome::kDropped, index,
         slip >= t_.drop_distance_m
             ? Cat("dropped during ", kind, " (phase ", index, ") at t = ", time_,
                   " s: the object is ", slip * kMm, " mm from where the hand held it (limit ",
                   t_.drop_distance_m * kMm, " mm)")
             : Cat("dropped during ", kind, " (phase ", index, ") at t = ", time_,
                   " s: no hand link has touched the object for ", no_contact_time_, " s"));
    return;  // a dropped object does not come back: Fail ends the trial
  }
  const bool slipped = slip >= t_.slip_distance_m || turn >= t_.slip_rotation_rad;
  if (slipped && !slip_pending_) {
    slip_pending_ = true;
    slip_deadline_ = time_ + t_.slip_verdict_s;
    Fail(Outcome::kSlipped, index,
         Cat("slipped during ", kind, " (phase ", index, ") at t = ", time_, " s: moved ",
             slip * kMm, " mm and turned ", turn * kDeg, " deg relative to the palm (limits ",
             t_.slip_distance_m * kMm, " mm, ", t_.slip_rotation_rad * kDeg, " deg)"));
  }
  // A slip is judged final once it has not become a drop within slip_verdict_s.
  if (slip_pending_ && r_.protocol.stop_at_first_failure && time_ >= slip_deadline_ - 1e-12) {
    stop_ = true;
  }
}

bool TrialRunner::RunPhase(int index) {
  const Phase& phase = r_.protocol.phases[static_cast<std::size_t>(index)];
  const Eigen::Isometry3d X_start = palm_;
  const Eigen::Matrix3d R_WH = X_start.linear();
  const ClosePhase* close = std::get_if<ClosePhase>(&phase);
  const ApproachPhase* approach = std::get_if<ApproachPhase>(&phase);
  palm_stopped_ = false;
  const bool first_close = close != nullptr && !closed_ && std::isnan(close_start_);
  const bool judged = closed_ && !IsClosing(phase);
  Event(EventKind::kPhaseStart, index, -1, std::string(PhaseKindName(phase)));
  PhaseSummary summary;
  summary.kind = std::string(PhaseKindName(phase));
  summary.start_s = time_;
  summary.min_contacts = std::numeric_limits<int>::max();
  if (close != nullptr) {
    world_->hand().StartClosing(close->fingers, close->proximal_speed_rad_s);
    if (first_close) close_start_ = time_;
  }
  if (object_fixed_ && !IsClosing(phase)) {
    world_->ReleaseObject();
    object_fixed_ = false;
  }

  const long control_steps =
      std::max(1L, static_cast<long>(std::ceil(detail::PhaseDuration(phase) / control_dt_ - 1e-9)));
  detail::ContactScan scan;
  std::vector<detail::DriveEvent> drive_events;
  for (long k = 0; k < control_steps && !stop_; ++k) {
    for (int s = 0; s < r_.solver.substeps; ++s) {
      const double tau = static_cast<double>(k) * control_dt_ + s * h_;
      if (!PhysicsStep(phase, X_start, R_WH, tau, index)) {
        result_.phases.push_back(summary);
        return false;
      }
    }
    scan = world_->Scan(t_.contact_distance_m);
    result_.metrics.peak_penetration_m =
        std::max(result_.metrics.peak_penetration_m, scan.max_penetration_m);
    if (scan.max_penetration_m > t_.max_penetration_m) {
      HandLink deepest = HandLink::kPalm;
      for (const SimContact& c : scan.contacts) {
        if (-c.distance_m >= scan.max_penetration_m) deepest = c.link;
      }
      Fail(Outcome::kUnstable, index,
           Cat("simulation unstable in ", summary.kind, " (phase ", index, ") at t = ", time_,
               " s: the ", HandLinkName(deepest), " is ", scan.max_penetration_m * kMm,
               " mm inside the object (limit ", t_.max_penetration_m * kMm, " mm)"));
      result_.phases.push_back(summary);
      return false;
    }
    if (stop_) break;
    if (object_fixed_) {
      // The fixture yields to a sustained push (a force averaged over kFixtureWindow_s), not
      // to the impulse of a finger's impact, which a stiff support absorbs.
      fixture_load_ +=
          (world_->FixtureForce() - fixture_load_) * std::min(1.0, control_dt_ / kFixtureWindow_s);
      if (fixture_load_ > r_.protocol.fixture_break_force_n) {
        world_->ReleaseObject();
        object_fixed_ = false;
        Event(EventKind::kFixtureReleased, index, -1,
              Cat("the fixture gave way: ", fixture_load_, " N on the object (limit ",
                  r_.protocol.fixture_break_force_n, " N)"));
      }
    }
    if (approach != nullptr && approach->stop_at_contact && !palm_stopped_ && scan.count > 0) {
      palm_stopped_ = true;
      Event(EventKind::kApproachStopped, index, static_cast<int>(scan.contacts.front().link),
            Cat("the palm stopped at contact, ",
                (X_start.inverse() * palm_).translation().z() * kMm, " mm into the approach"));
    }
    if (!first_contact_ && scan.count > 0) {
      first_contact_ = true;
      const HandLink link = scan.contacts.front().link;
      Event(EventKind::kFirstContact, index, static_cast<int>(link),
            std::string(HandLinkName(link)));
    }
    std::array<bool, 3> proximal_contact{};
    for (int f = 0; f < 3; ++f) {
      proximal_contact[static_cast<std::size_t>(f)] =
          scan.link_touching[static_cast<std::size_t>(kProximalLinks[static_cast<std::size_t>(f)])];
    }
    drive_events.clear();
    world_->hand().UpdateDrive(control_dt_, proximal_contact, drive_events);
    for (const detail::DriveEvent& e : drive_events) {
      const bool breakaway = e.kind == detail::DriveEvent::Kind::kBreakaway;
      Event(breakaway ? EventKind::kBreakaway : EventKind::kFingerStalled, index, e.finger,
            Cat("F", e.finger + 1, breakaway ? " TorqueSwitch broke away" : " stalled"));
    }
    TrackStability(scan);
    summary.min_contacts = std::min(summary.min_contacts, scan.count);
    if (judged) Judge(index, scan, summary);
    Sample(index, scan.count);
    if (close != nullptr && time_ - summary.start_s >= close->min_duration_s - 1e-12 &&
        world_->hand().AllClosingStalled()) {
      break;
    }
  }
  palm_stopped_ = false;
  summary.end_s = time_;
  summary.completed = !stop_;
  result_.phases.push_back(summary);
  if (first_close && !stop_) FinishClosing(index, scan);
  return !stop_;
}

TrialResult TrialRunner::Run() {
  ValidateRequest(r_);
  if (const std::string bad = NonFiniteInput(r_); !bad.empty()) {
    result_.outcome = Outcome::kUnstable;
    result_.reason = Cat("non-finite input: ", bad, " is not a finite number; nothing simulated");
    return result_;
  }
  const hand::BarrettHandModel& model = r_.hand->model();
  hand::HandState initial =
      hand::CoupledHandState(model, r_.grasp.spread_rad, r_.grasp.preshape_proximal_rad);
  hand::CheckHandState(model, initial);

  const Eigen::Isometry3d X_WH_grasp = r_.X_WO * r_.grasp.M_OH.ToIsometry();
  Eigen::Isometry3d X_WH0 = X_WH_grasp;
  if (const auto* approach = std::get_if<ApproachPhase>(&r_.protocol.phases.front())) {
    X_WH0 = X_WH_grasp * Eigen::Translation3d(0.0, 0.0, -approach->distance_m);
  }
  world_ = std::make_unique<detail::TrialWorld>(r_, initial, X_WH0, PerturbedObjectPose(r_));
  if (r_.protocol.hold_object_while_closing) {
    world_->HoldObject();
    object_fixed_ = true;
  }
  palm_ = X_WH0;
  start_centre_W_ = world_->ObjectCentre();

  world_->DetectCollisions();
  const detail::ContactScan start = world_->Scan(t_.contact_distance_m);
  result_.metrics.peak_penetration_m = start.max_penetration_m;
  if (start.max_penetration_m > t_.start_penetration_m) {
    HandLink worst = HandLink::kPalm;
    double depth = 0.0;
    for (const SimContact& c : start.contacts) {
      if (-c.distance_m > depth) {
        depth = -c.distance_m;
        worst = c.link;
      }
    }
    Fail(Outcome::kPenetratingAtStart, 0,
         Cat("the ", HandLinkName(worst), " is ", start.max_penetration_m * kMm,
             " mm inside the object at the start pose (limit ", t_.start_penetration_m * kMm,
             " mm)"));
  } else {
    Sample(0, start.count);
    for (int i = 0; i < static_cast<int>(r_.protocol.phases.size()); ++i) {
      if (!RunPhase(i)) break;
    }
  }
  if (!failed_) {
    result_.outcome = Outcome::kHeld;
    result_.reason =
        Cat("held through every phase: at most ", result_.metrics.slip_distance_m * kMm, " mm and ",
            result_.metrics.slip_rotation_rad * kDeg, " deg relative to the palm");
  }
  // The reason tells what was simulated when the object is not itself a solid.
  if (r_.object->approximated_solid()) {
    result_.reason += Cat(" [simulated as the ", r_.object->collision_description(), "]");
  }
  result_.metrics.final_state = world_->hand().State();
  result_.simulated_time_s = time_;
  Event(EventKind::kEnd, static_cast<int>(result_.phases.size()) - 1, -1,
        std::string(OutcomeName(result_.outcome)));
  return std::move(result_);
}

}  // namespace

std::string_view OutcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kHeld:
      return "held";
    case Outcome::kSlipped:
      return "slipped";
    case Outcome::kDropped:
      return "dropped";
    case Outcome::kNotReached:
      return "not reached";
    case Outcome::kUnstable:
      return "simulation unstable";
    case Outcome::kPenetratingAtStart:
      return "penetrating at start";
    case Outcome::kCancelled:
      return "cancelled";
  }
  return "unknown";
}

std::string_view EventKindName(EventKind kind) {
  switch (kind) {
    case EventKind::kPhaseStart:
      return "phase start";
    case EventKind::kFirstContact:
      return "first contact";
    case EventKind::kApproachStopped:
      return "approach stopped";
    case EventKind::kFingerStalled:
      return "finger stalled";
    case EventKind::kBreakaway:
      return "breakaway";
    case EventKind::kClosingDone:
      return "closing done";
    case EventKind::kFixtureReleased:
      return "fixture gave way";
    case EventKind::kContactLost:
      return "contact lost";
    case EventKind::kFailure:
      return "failure";
    case EventKind::kEnd:
      return "end";
  }
  return "unknown";
}

TrialResult RunTrial(const TrialRequest& request) {
  return TrialRunner(request).Run();
}

}  // namespace graspd::sim
