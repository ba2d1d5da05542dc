// graspd/server/sim/sim_hand.h: the hand's simulation template - its articulation and
// collision shapes, built once and shared by every trial (and thread).
//
// What. A SimHand holds a HandArticulation (hand_articulation.h) and the Bullet collision
// shapes of its links (boxes, the palm as a compound of its cylinder and F3's clevis). Each
// trial builds its own btMultiBody from the articulation (cheap: nine bodies) and points its
// colliders at these shapes, which Bullet only reads. Bullet types stay behind detail/.
//
// Frames and units: palm frame H, SI (hand_articulation.h). Immutable after Create.
#pragma once

#include <memory>

#include "server/hand/barrett_hand_model.h"
#include "server/sim/hand_articulation.h"

namespace graspd::sim {

namespace detail {
class HandShapes;
}

class SimHand {
 public:
  // @throws std::invalid_argument as HandArticulation::FromModel.
  static std::shared_ptr<const SimHand> Create(const hand::BarrettHandModel& model,
                                               const HandBodySettings& settings = {});
  ~SimHand();
  SimHand(const SimHand&) = delete;
  SimHand& operator=(const SimHand&) = delete;

  const HandArticulation& articulation() const { return articulation_; }
  const hand::BarrettHandModel& model() const { return articulation_.model(); }
  const detail::HandShapes& shapes() const { return *shapes_; }

 private:
  explicit SimHand(HandArticulation articulation);

  HandArticulation articulation_;
  std::unique_ptr<detail::HandShapes> shapes_;
};

}  // namespace graspd::sim
