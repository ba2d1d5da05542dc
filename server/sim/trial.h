// graspd/server/sim/trial.h: one grasp trial - the hand closes on the object in a Bullet world
// and the protocol disturbs the grasp - and what came of it.
//
// What. RunTrial builds a fresh world for the request from the cached templates (SimHand,
// SimObject: shapes and the articulation are reused, the btMultiBody and rigid body are made
// anew), runs the protocol's phases (trial_protocol.h) and returns the outcome with its reason,
// the metrics measured in the simulation, the contacts at the end of closing with the analytic
// metrics computed on them (server/metrics), and a trajectory. A blow-up is an outcome
// (kUnstable), never a crash: non-finite input is reported before Bullet sees it, and the
// state is checked after every physics step.
//
// The world. Gravity acts on the object only (the hand is held by its arm; the finger joints
// are worm-driven and do not feel their weight). While the hand approaches and closes, a
// fixture holds the object in place (trial_protocol.h: hold_object_while_closing). The palm is the
// multibody's kinematic base, moved along the protocol's path with the matching velocity. Friction:
// hand_friction on every hand link, object_friction on the object; Bullet's combined coefficient
// for the pair is their product (so hand_friction = 1 makes object_friction the Coulomb mu).
// Torsional friction (soft fingers): a contact also resists spinning about its normal up to
// mu * torsional_friction_m * f_n (Bullet's spinning friction; detail/contact_materials.h sets
// the bodies' values so that Bullet's combination gives exactly this). Rigid boxes against a
// sphere or a cylinder touch at a point or along a line, which alone cannot resist that spin,
// so a two-finger pinch would let the object pivot about the line between the fingertips; the
// BH8's pads are not points. Default 3 mm: 2/3 of a ~5 mm pad contact radius (uniform
// pressure over a disc of radius a gives 2/3 mu a f_n).
// Restitution 0.
//
// Frames (server/common/frames.h): W world with +z up (gravity along -z_W unless a Gravity
// phase turns it), O object, H palm. X_WO places the object in the world; the grasp gives the
// palm's pose in O as a motor, so the palm starts at X_WO * M_OH (backed off by the first
// Approach phase's distance). Units SI.
//
// Determinism. Same request and seed -> bit-identical result and trajectory: fixed steps, no
// clock, no global random generator; Bullet is single-threaded here and its objects are added
// in a fixed order. The seed is the only source of randomness: it draws the object's pose
// perturbation (object_pose_noise, off by default), which models the uncertainty of a pose
// estimate (paper sec. 6).
// Thread safety: RunTrial may run concurrently on many threads sharing the templates.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "server/cga/motor.h"
#include "server/hand/hand_state.h"
#include "server/metrics/grasp_quality.h"
#include "server/sim/hand_articulation.h"
#include "server/sim/sim_hand.h"
#include "server/sim/sim_object.h"
#include "server/sim/sim_settings.h"
#include "server/sim/trial_protocol.h"

namespace graspd::sim {

// Where the hand goes: its palm pose in O at the grasp and its pre-shape (a style candidate's
// M_OH and joint targets: the spread is set before the approach, the fingers start at
// preshape_proximal_rad with the distal joints coupled at 1/3).
struct GraspPose {
  cga::Motor M_OH;
  double spread_rad = 0.0;
  std::array<double, 3> preshape_proximal_rad{};
};

enum class Outcome {
  kHeld,
  kSlipped,
  kDropped,
  kNotReached,
  kUnstable,
  kPenetratingAtStart,
  kCancelled,
};
std::string_view OutcomeName(Outcome outcome);  // "held", "slipped", ...

// A hand-object contact point. n_O points into the object (metrics::Contact's convention).
struct SimContact {
  HandLink link = HandLink::kPalm;
  Eigen::Vector3d p_OC = Eigen::Vector3d::Zero();  // on the object's surface, m
  Eigen::Vector3d n_O = Eigen::Vector3d::UnitZ();
  double normal_force_n = 0.0;
  double distance_m = 0.0;  // negative: penetration
};

struct TrajectoryOptions {
  double rate_hz = 0.0;  // 0: no samples (events are still recorded)
  int max_samples = 4096;
  int max_events = 256;
};

struct TrajectorySample {
  double t_s = 0.0;
  int phase = 0;
  double spread_rad = 0.0;
  std::array<double, 3> proximal_rad{}, distal_rad{};
  Eigen::Vector3d p_WH = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WH = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_WO = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WO = Eigen::Quaterniond::Identity();
  int contact_count = 0;
};

enum class EventKind {
  kPhaseStart,
  kFirstContact,
  kApproachStopped,
  kFingerStalled,
  kBreakaway,
  kClosingDone,
  kFixtureReleased,
  kContactLost,
  kFailure,
  kEnd,
};
std::string_view EventKindName(EventKind kind);

struct TrialEvent {
  double t_s = 0.0;
  EventKind kind = EventKind::kPhaseStart;
  int phase = 0;
  int index = -1;  // finger (0..2) or HandLink, where the event has one
  std::string detail;
};

struct Trajectory {
  std::vector<TrajectorySample> samples;
  std::vector<TrialEvent> events;
  bool truncated = false;  // a bound (max_samples, max_events) was reached
};

struct PhaseSummary {
  std::string kind;
  double start_s = 0.0, end_s = 0.0;
  double max_slip_m = 0.0, max_rotation_rad = 0.0;  // relative to the palm, since closing
  int min_contacts = 0;                             // fewest contact points in the phase
  bool completed = false;
};

inline constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

struct TrialMetrics {
  double slip_distance_m = 0.0;    // largest COM displacement relative to the palm
  double slip_rotation_rad = 0.0;  // largest rotation relative to the palm
  double final_slip_m = 0.0, final_rotation_rad = 0.0;
  double closing_time_s = kNotMeasured;
  double time_to_stable_s = kNotMeasured;  // from the start of closing
  double peak_penetration_m = 0.0;
  int closing_contact_links = 0;  // distinct links touching when closing ended
  hand::HandState final_state;
};

struct TrialResult {
  Outcome outcome = Outcome::kHeld;
  // Why; for an open surface simulated as its hull (sim_object.h) it ends with
  // " [simulated as the convex hull of the open surface ...]".
  std::string reason;
  int failed_phase = -1;
  double failure_time_s = kNotMeasured;
  TrialMetrics metrics;
  std::vector<SimContact> closing_contacts;  // at most metrics::kMaxContacts
  bool has_quality = false;
  // On closing_contacts merged per link (each touching link's pressing points as one contact at
  // their force-weighted centroid, along their force-weighted normal), mu = the combined
  // friction, torques about the centre of mass.
  metrics::GraspQuality quality;
  std::string quality_note;  // why there is no quality, if there is none
  std::vector<PhaseSummary> phases;
  Trajectory trajectory;
  long steps = 0;
  double simulated_time_s = 0.0;
};

struct TrialRequest {
  std::shared_ptr<const SimHand> hand;
  std::shared_ptr<const SimObject> object;
  GraspPose grasp;
  TrialProtocol protocol = LiftProtocol();
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  double object_friction = 0.5;
  double hand_friction = 1.0;
  double torsional_friction_m = 0.003;
  SolverSettings solver;
  HandDriveSettings drive;
  TrajectoryOptions trajectory;
  // The object starts displaced from X_WO by a translation uniform in the cube of half-width
  // position_m and a turn about a uniform random axis by an angle uniform in
  // [-rotation_rad, rotation_rad], drawn from `seed` (the grasp stays planned for X_WO).
  struct PoseNoise {
    double position_m = 0.0;
    double rotation_rad = 0.0;
  } object_pose_noise;
  // The analytic metrics on the closing contacts (TrialResult::quality): the friction and torque
  // reference are set by the trial; these choose what is computed. The GWS volume and eps_inf
  // are off by default: on a power grasp's seven contacts they cost more than the simulation.
  bool compute_quality = true;
  bool quality_volume = false;
  bool quality_epsilon_linf = false;
  std::uint64_t seed = 0;
  const std::atomic<bool>* cancelled = nullptr;  // checked between physics steps; may be null
};

// @throws std::invalid_argument for a malformed request: no hand or object, settings or
//   protocol out of range (ValidateSolverSettings, ValidateHandDriveSettings,
//   ValidateProtocol), a negative friction, a pre-shape outside the joint limits, trajectory
//   bounds outside [1, 1e6]. Non-finite poses, spreads or frictions are not thrown: they are
//   reported as Outcome::kUnstable.
TrialResult RunTrial(const TrialRequest& request);

}  // namespace graspd::sim
