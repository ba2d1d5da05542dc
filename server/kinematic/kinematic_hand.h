// graspd/server/kinematic/kinematic_hand.h: the BH8 as FCL shapes, built once per hand preset.
//
// What. KinematicHand holds the hand model, its link geometry (hand_links.h: the boxes and the
// palm cylinder of sim::HandArticulation) and FCL geometries of every link shape: the shape
// itself (level 0) and copies grown by each margin of kMargins (a box by the margin on every
// face, a cylinder in radius and at both ends). A grown copy holds the margin's neighbourhood of
// the shape, so "the grown copy does not overlap the object" proves "the shape is at least the
// margin away": collision tests (a few microseconds on a 65k-triangle tree) stand in for
// distance queries (FCL's mesh distance costs 0.1-0.5 ms) in the closure (closure.h). It is the
// immutable "model" of the kinematic checks (hand_clearance.h, closure.h); every per-query
// value lives on the caller's stack, so one KinematicHand serves all threads.
//
// Frames: H palm, Lj link j, S a shape (hand_links.h). Units: metres.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "server/hand/barrett_hand_model.h"
#include "server/kinematic/hand_links.h"

namespace graspd::kinematic {

namespace detail {
class FclGeometry;
}

class KinematicHand {
 public:
  // @throws std::invalid_argument as HandLinkGeometry::FromModel.
  static std::shared_ptr<const KinematicHand> Create(const hand::BarrettHandModel& model,
                                                     const LinkGeometrySettings& settings = {});
  ~KinematicHand();
  KinematicHand(const KinematicHand&) = delete;
  KinematicHand& operator=(const KinematicHand&) = delete;

  const hand::BarrettHandModel& model() const { return geometry_.model(); }
  const HandLinkGeometry& geometry() const { return geometry_; }
  // Margins (m) of the grown copies, level 1 up: the contact level (twice the closure's 0.1 mm
  // tolerance, so that a link within the tolerance always overlaps it), then the sweep levels
  // of the closure's advancement, finest first.
  static constexpr std::array<double, 5> kMargins = {0.0, 2e-4, 0.002, 0.008, 0.032};
  static constexpr std::size_t kExact = 0, kContactLevel = 1, kFirstSweepLevel = 2;

  // FCL geometry of shape `shape` of link `link` (same order as LinkGeometry::shapes), grown
  // by kMargins[level].
  const detail::FclGeometry& shape(HandLink link, std::size_t shape,
                                   std::size_t level = kExact) const {
    return *shapes_[static_cast<std::size_t>(link)][shape][level];
  }

 private:
  explicit KinematicHand(HandLinkGeometry geometry);

  using Levels = std::array<std::shared_ptr<const detail::FclGeometry>, kMargins.size()>;
  HandLinkGeometry geometry_;
  std::array<std::vector<Levels>, kHandLinkCount> shapes_;
};

}  // namespace graspd::kinematic
