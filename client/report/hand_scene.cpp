#include "client/report/hand_scene.h"

#include <cmath>

#include "server/hand/barrett_hand_model.h"

namespace graspd::client::report {
namespace {

double Round(double value, double step) {
  return std::round(value / step) * step;
}

nlohmann::json VectorJson(const Eigen::Vector3d& v) {
  constexpr double kStep_m = 1e-6;
  return {Round(v.x(), kStep_m), Round(v.y(), kStep_m), Round(v.z(), kStep_m)};
}

}  // namespace

HandScene HandScene::ForPreset(std::string_view preset) {
  const hand::BarrettHandModel model = hand::BarrettHandModel::Builtin(
      preset.empty() ? hand::BarrettHandModel::kDefaultPreset : preset);
  return HandScene(sim::HandArticulation::FromModel(model));
}

HandScene::HandScene(sim::HandArticulation hand) : hand_(std::move(hand)) {
  for (std::size_t i = 0; i < X_LB_.size(); ++i) {
    const sim::LinkDescription& link = hand_.links()[i];
    X_LB_[i] = link.X_HL.inverse() * link.X_HB;
  }
}

nlohmann::json HandScene::ShapesJson() const {
  nlohmann::json links = nlohmann::json::array();
  for (const sim::LinkDescription& link : hand_.links()) {
    nlohmann::json boxes = nlohmann::json::array();
    for (const sim::CollisionBox& box : link.boxes) {
      boxes.push_back(
          {{"center_m", VectorJson(box.p_BC)}, {"half_m", VectorJson(box.half_extents)}});
    }
    nlohmann::json out = {{"name", sim::HandLinkName(link.link)}, {"boxes", boxes}};
    if (link.cylinder_radius_m > 0.0) {
      // The palm: B = H, the cylinder's axis along z.
      out["cylinder"] = {{"radius_m", link.cylinder_radius_m},
                         {"half_height_m", link.cylinder_half_height_m},
                         {"center_m", VectorJson(link.p_HCylinder)}};
    }
    links.push_back(std::move(out));
  }
  return {{"preset", preset()}, {"links", links}};
}

LinkPoses HandScene::BodyPoses(const Eigen::Isometry3d& X_AH, const hand::HandState& state) const {
  const LinkPoses X_HL = sim::CgaLinkPoses(hand_, state);
  LinkPoses X_AB;
  for (std::size_t i = 0; i < X_AB.size(); ++i)
    X_AB[i] = X_AH * X_HL[i] * X_LB_[i];
  return X_AB;
}

nlohmann::json PoseJson(const Eigen::Isometry3d& X) {
  constexpr double kStep_m = 1e-6;
  constexpr double kQuaternionStep = 1e-6;
  Eigen::Quaterniond q(X.rotation());
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // one sign, so interpolation takes the short way
  const Eigen::Vector3d p = X.translation();
  return {Round(p.x(), kStep_m),         Round(p.y(), kStep_m),
          Round(p.z(), kStep_m),         Round(q.x(), kQuaternionStep),
          Round(q.y(), kQuaternionStep), Round(q.z(), kQuaternionStep),
          Round(q.w(), kQuaternionStep)};
}

}  // namespace graspd::client::report
