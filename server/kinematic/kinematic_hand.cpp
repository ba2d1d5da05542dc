// graspd/server/kinematic/kinematic_hand.cpp: FCL shapes of the BH8 links.
#include "server/kinematic/kinematic_hand.h"

#include "server/kinematic/detail/fcl_bridge.h"

namespace graspd::kinematic {

KinematicHand::~KinematicHand() = default;

std::shared_ptr<const KinematicHand> KinematicHand::Create(const hand::BarrettHandModel& model,
                                                           const LinkGeometrySettings& settings) {
  return std::shared_ptr<const KinematicHand>(
      new KinematicHand(HandLinkGeometry::FromModel(model, settings)));
}

KinematicHand::KinematicHand(HandLinkGeometry geometry) : geometry_(std::move(geometry)) {
  for (const LinkGeometry& link : geometry_.links()) {
    auto& out = shapes_[static_cast<std::size_t>(link.link)];
    for (const LinkShape& s : link.shapes) {
      Levels levels;
      for (std::size_t l = 0; l < kMargins.size(); ++l) {
        const double m = kMargins[l];
        levels[l] =
            s.kind == ShapeKind::kBox
                ? detail::FclGeometry::Box(2.0 * (s.half_extents.array() + m).matrix())
                : detail::FclGeometry::Cylinder(s.radius_m + m, 2.0 * (s.half_height_m + m));
      }
      out.push_back(std::move(levels));
    }
  }
}

}  // namespace graspd::kinematic
