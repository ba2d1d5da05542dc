// graspd/server/plugin/sdk/grasp_style.h: the interface of a grasp-style plugin (paper §7).
//
// A style looks at an object model (frame O) and the hand model and proposes ranked grasp
// candidates: contact points with the object's outward surface normals, the hand's pose in the
// object frame as a motor M_OH (paper §8.1, eq. 58), the target joint angles (§8) and the
// analytic metrics it computed. Plan() is const and must be safe to call from several threads
// at once on one instance; it must not read the clock or a global random generator (use
// `seed`), and should return early, with what it has, when `cancelled` becomes true.
// An exception thrown by Plan() is caught at the plugin boundary and reported as an error.
// Plugin authors include server/plugin/sdk/plugin.h, which defines the entry-point macro.
//
// Units: metres, radians. Frames: O object, H palm (server/common/frames.h).
#pragma once

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "server/cga/motor.h"
#include "server/plugin/sdk/options.h"
#include "server/plugin/sdk/plugin_abi.h"

namespace graspd::geometry {
class ObjectModel;
}
namespace graspd::hand {
class BarrettHandModel;
}

namespace graspd::plugin {

// Which part of the hand touches: the fingertips of F1..F3, or the palm (style two, §7.2).
enum class ContactLink : std::uint32_t { kFinger1 = 1, kFinger2 = 2, kFinger3 = 3, kPalm = 4 };

struct PlannedContact {
  ContactLink link = ContactLink::kFinger1;
  Eigen::Vector3d p_O = Eigen::Vector3d::Zero();                // contact point, metres
  Eigen::Vector3d outward_normal_O = Eigen::Vector3d::UnitZ();  // unit; the finger pushes along -n
  double force_weight = 1.0;  // relative force magnitude (style three: F3 = 2 F1 = 2 F2)
};

// Target joint angles (§8), radians: spread of F1/F2 (F3 has none), proximal and distal
// (distal relative to the proximal link) of F1, F2, F3.
struct JointTargets {
  double spread_rad = 0.0;
  std::array<double, 3> proximal_rad{};
  std::array<double, 3> distal_rad{};
};

struct GraspCandidate {
  std::vector<PlannedContact> contacts;
  cga::Motor M_OH;  // pose of the palm frame H in the object frame O
  JointTargets joints;
  bool reachable = true;      // the §8 inverse reached every contact
  double reach_miss_m = 0.0;  // largest distance by which a fingertip misses its contact
  double score = 0.0;         // the style's ranking, larger is better
  std::vector<std::pair<std::string, double>> metrics;  // named, unit in the name where any
  std::string note;                                     // how the candidate was found, for people
};

struct StyleRequest {
  const geometry::ObjectModel* object = nullptr;  // never null when a plugin is called
  const hand::BarrettHandModel* hand = nullptr;   // never null when a plugin is called
  OptionValues options;                           // validated against the plugin's specs
  double friction_coefficient = 0.5;              // Coulomb mu for the analytic metrics
  std::uint64_t seed = 0;
  int max_candidates = 8;
  const std::atomic<bool>* cancelled = nullptr;  // may be null
};

struct StyleResult {
  std::vector<GraspCandidate> candidates;  // ranked, best first, at most max_candidates
  std::string reason_if_empty;             // why nothing was found (an outcome, not an error)
};

class GraspStyle {
 public:
  virtual ~GraspStyle() = default;
  virtual StyleResult Plan(const StyleRequest& request) const = 0;
};

}  // namespace graspd::plugin
