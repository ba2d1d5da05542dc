// graspd/server/service/candidate_conversion.cpp
#include "server/service/candidate_conversion.h"

#include "server/service/hand_conversion.h"
#include "server/service/proto_geometry.h"

namespace graspd::service {
namespace {

v1::ContactLink ToProto(plugin::ContactLink link) {
  switch (link) {
    case plugin::ContactLink::kFinger1:
      return v1::CONTACT_LINK_FINGER_1;
    case plugin::ContactLink::kFinger2:
      return v1::CONTACT_LINK_FINGER_2;
    case plugin::ContactLink::kFinger3:
      return v1::CONTACT_LINK_FINGER_3;
    case plugin::ContactLink::kPalm:
      return v1::CONTACT_LINK_PALM;
  }
  return v1::CONTACT_LINK_UNSPECIFIED;
}

}  // namespace

v1::GraspCandidate ToProto(const plugin::GraspCandidate& candidate, const std::string& style,
                           int index) {
  v1::GraspCandidate out;
  out.set_style(style);
  out.set_index(index);
  for (const plugin::PlannedContact& c : candidate.contacts) {
    v1::Contact* p = out.add_contacts();
    p->set_link(ToProto(c.link));
    *p->mutable_position_in_object_m() = ToProto(c.p_O);
    *p->mutable_outward_normal_in_object() = ToProto(c.outward_normal_O);
    p->set_force_weight(c.force_weight);
  }
  *out.mutable_hand_pose_in_object() = ToProto(candidate.M_OH.ToIsometry());
  *out.mutable_hand_motor_in_object() = ToProtoMotor(candidate.M_OH);
  *out.mutable_joint_targets() = ToProto(candidate.joints);
  out.set_reachable(candidate.reachable);
  out.set_reach_miss_m(candidate.reach_miss_m);
  out.set_score(candidate.score);
  for (const auto& [name, value] : candidate.metrics) {
    v1::Metric* m = out.add_metrics();
    m->set_name(name);
    m->set_value(value);
  }
  out.set_note(candidate.note);
  return out;
}

}  // namespace graspd::service
