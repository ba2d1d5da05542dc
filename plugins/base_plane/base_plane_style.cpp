// graspd/plugins/base_plane/base_plane_style.cpp: BasePlaneStyle::Plan and the plugin's entry
// point.
#include "plugins/base_plane/base_plane_style.h"

#include <algorithm>
#include <limits>
#include <optional>

#include "plugins/base_plane/finger_closing.h"
#include "plugins/base_plane/palm_placement.h"
#include "plugins/common/grasp_metrics.h"
#include "server/common/strings.h"
#include "server/plugin/sdk/plugin.h"

namespace graspd::styles {
namespace {

using hand::Finger;

// Farthest-point sampling favours extremes (edges, corners, tips) where no 25 mm triangle is
// flat; this many candidates per wanted site are drawn, and tried in order until
// max_palm_sites of them gave a grasp.
constexpr int kSiteCandidatesPerSite = 4;

constexpr plugin::ContactLink kFingerLinks[3] = {
    plugin::ContactLink::kFinger1, plugin::ContactLink::kFinger2, plugin::ContactLink::kFinger3};

struct Settings {
  CommonSettings common;
  PalmPlacementOptions palm;
  ClosingOptions closing;
  std::vector<double> spreads;
  bool both_yaws = true;
};

Settings ReadSettings(const plugin::OptionValues& o) {
  Settings s;
  s.common = ReadCommonSettings(o);
  s.palm.spacing_m = o.Double("palm_spacing_m");
  s.palm.normal_tolerance_rad = o.Double("palm_normal_tolerance");
  s.closing.min_step_rad = o.Double("closing_step_rad");
  const int count = static_cast<int>(o.Integer("spread_count"));
  const double max_spread = o.Double("spread_max_rad");
  for (int i = 0; i < count; ++i) {
    s.spreads.push_back(count == 1 ? 0.0 : max_spread * i / (count - 1));
  }
  s.both_yaws = o.Bool("both_yaws");
  return s;
}

// A closed hand before its metrics.
struct Closed : PendingCandidate {
  double pad_alignment = -1.0;
  double palm_gap_m = 0.0;
};

// One grasp: the palm at `palm`, the fingers closed at `spread`; nullopt when a finger is
// inside the object with the hand open.
std::optional<Closed> CloseHand(const plugin::StyleRequest& request, const Settings& settings,
                                const PalmPlacement& palm, double spread, const FingerClosing& f3) {
  std::array<FingerClosing, 3> closing;
  closing[2] = f3;
  for (Finger f : {Finger::kF1, Finger::kF2}) {
    closing[hand::Index(f)] =
        CloseFinger(*request.object, *request.hand, f, spread, palm.X_OH, settings.closing);
  }
  for (const FingerClosing& c : closing) {
    if (c.blocked_at_open) return std::nullopt;
  }
  Closed pending;
  plugin::GraspCandidate& c = pending.candidate;
  for (int k = 0; k < 3; ++k) {
    c.contacts.push_back({plugin::ContactLink::kPalm, palm.p_O[k], palm.n_O[k], 1.0});
  }
  hand::HandState state;
  state.spread = spread;
  double pad_alignment = 1.0;
  int touched = 0;
  c.reach_miss_m = 0.0;
  for (int k = 0; k < 3; ++k) {
    const FingerClosing& fc = closing[k];
    state.proximal[k] = fc.proximal_rad;
    state.distal[k] = request.hand->drivetrain().CouplingRatio() * fc.proximal_rad;
    if (fc.touched) {
      ++touched;
      c.contacts.push_back({kFingerLinks[k], fc.p_O, fc.n_O, 1.0});
      pad_alignment = std::min(pad_alignment, fc.pad_normal_O.dot(-fc.n_O));
    } else {
      c.reach_miss_m = std::max(c.reach_miss_m, fc.closest_m);
    }
  }
  if (touched == 0) pad_alignment = -1.0;
  c.M_OH = cga::Motor::FromIsometry(palm.X_OH);
  c.joints = ToJointTargets(state);
  c.reachable = touched == 3;
  c.note = Cat("palm on three points ", settings.palm.spacing_m * 1e3,
               " mm apart with normals in pi_b (eq. 48), spread ", spread, " rad, ", touched,
               " of 3 fingers touching");
  if (!c.reachable) {
    c.note +=
        Cat("; unreachable: a finger closes fully ", c.reach_miss_m * 1e3, " mm off the object");
  }
  // The palm was pushed out of the object already; the links are what can still collide.
  ApplyCollisionCheck(request, settings.common, state, palm.X_OH, false, pending);
  if (touched > 0) ApplyPadCheck(settings.common, pad_alignment, pending);
  // The cheap part of the score; AddMetricsAndScore adds epsilon to the chosen ones only (a
  // hull of 6 contact cones per grasp would dominate the run time).
  pending.pad_alignment = pad_alignment;
  pending.palm_gap_m = palm.gap_m;
  c.score = pad_alignment - 20.0 * palm.gap_m;
  return pending;
}

void AddMetricsAndScore(const MetricsContext& metrics, Closed& closed) {
  plugin::GraspCandidate& c = closed.candidate;
  AddGraspMetrics(metrics, closed.pad_alignment, c);
  c.metrics.emplace_back("palm_gap_m", closed.palm_gap_m);
  c.score = MetricValue(c, "epsilon_l1") + closed.pad_alignment - 20.0 * closed.palm_gap_m;
}

}  // namespace

plugin::StyleResult BasePlaneStyle::Plan(const plugin::StyleRequest& request) const {
  const geometry::ObjectModel& object = *request.object;
  const plugin::OptionValues& o = request.options;
  const Settings settings = ReadSettings(o);
  if (auto refusal = RefuseTrivialRequest(request, "nothing for the palm to rest on"))
    return *refusal;
  plugin::StyleResult empty;

  const Eigen::Vector3d centre = EquilibriumCentre(object, false);
  const Eigen::Matrix3d& R_OP = object.principal_axes().R_OP;
  const Eigen::Vector3d n_b = R_OP.col(2).normalized();  // pi_b spans L_p and the second axis
  const int max_sites = static_cast<int>(o.Integer("max_palm_sites"));
  geometry::SamplingOptions sampling;
  sampling.count = static_cast<int>(o.Integer("sample_count"));
  sampling.seed = request.seed;
  const std::vector<geometry::SurfaceSample> sites =
      SelectPalmSites(object.SampleSurface(sampling), n_b, centre, o.Double("plane_tolerance"),
                      kSiteCandidatesPerSite * max_sites);
  if (sites.empty()) {
    empty.reason_if_empty =
        Cat("no surface normal lies in the plane pi_b through the middle (|n . n_b| <= ",
            o.Double("plane_tolerance"), ", eq. 48): the palm has nowhere to press");
    return empty;
  }

  const MetricsContext metrics{request.friction_coefficient, centre, TorqueLength(object),
                               settings.common.compute_volume};
  std::vector<PendingCandidate> pending;
  int placed_palms = 0, blocked = 0, sites_used = 0;
  for (const geometry::SurfaceSample& site : sites) {
    if (IsCancelled(request) || sites_used >= max_sites) break;
    // F3's side along n_b projected on the palm; the quarter turn takes the cross direction.
    const Eigen::Vector3d n0 = site.n_O.normalized();
    std::vector<Eigen::Vector3d> y_hints = {n_b};
    if (settings.both_yaws) y_hints.push_back(n0.cross(n_b));
    std::optional<Closed> best_here;
    for (const Eigen::Vector3d& y_hint : y_hints) {
      const std::optional<PalmPlacement> palm =
          PlacePalm(object, *request.hand, site, y_hint, settings.palm);
      if (!palm) continue;
      ++placed_palms;
      // F3 has no spread: close it once per palm pose.
      const FingerClosing f3 =
          CloseFinger(object, *request.hand, Finger::kF3, 0.0, palm->X_OH, settings.closing);
      if (f3.blocked_at_open) {
        ++blocked;
        continue;
      }
      for (double spread : settings.spreads) {
        std::optional<Closed> c = CloseHand(request, settings, *palm, spread, f3);
        if (!c) {
          ++blocked;
          continue;
        }
        const bool better = !best_here || (c->good() != best_here->good()
                                               ? c->good()
                                               : c->candidate.score > best_here->candidate.score);
        if (better) best_here = std::move(c);
      }
    }
    if (best_here) {
      ++sites_used;
      AddMetricsAndScore(metrics, *best_here);
      pending.push_back(std::move(*best_here));
    }
  }
  if (pending.empty()) {
    if (IsCancelled(request)) {
      empty.reason_if_empty = "cancelled";
      return empty;
    }
    if (placed_palms == 0) {
      empty.reason_if_empty =
          Cat("none of ", sites.size(), " palm sites has three points ",
              settings.palm.spacing_m * 1e3, " mm apart with normals within ",
              settings.palm.normal_tolerance_rad, " rad of each other: no flat place for the palm");
      return empty;
    }
    empty.reason_if_empty = Cat("at every one of ", placed_palms,
                                " palm poses a finger is inside the object with the "
                                "hand open (",
                                blocked, " closings blocked): the hand cannot approach");
    return empty;
  }
  return Finalise(std::move(pending), request.max_candidates, "");
}

}  // namespace graspd::styles

GRASPD_GRASP_STYLE_PLUGIN(graspd::styles::BasePlaneStyle, "graspd.style.base_plane", "1.0.0",
                          "the palm on the object, the fingers wrapped around it (paper sec. 7.2)",
                          graspd::styles::kBasePlaneOptions)
