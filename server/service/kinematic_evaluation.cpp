// graspd/server/service/kinematic_evaluation.cpp
#include "server/service/kinematic_evaluation.h"

#include <chrono>
#include <map>
#include <mutex>
#include <string>

#include "server/common/strings.h"
#include "server/kinematic/closure.h"
#include "server/metrics/grasp_quality.h"
#include "server/service/hand_conversion.h"
#include "server/service/proto_geometry.h"

namespace graspd::service {
namespace {

// One KinematicHand per preset.
std::shared_ptr<const kinematic::KinematicHand> HandFor(const hand::BarrettHandModel& model) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const kinematic::KinematicHand>> hands;
  std::lock_guard lock(mutex);
  auto& slot = hands[model.preset()];
  if (!slot) slot = kinematic::KinematicHand::Create(model);
  return slot;
}

kinematic::CollisionObjectCache& Objects() {
  static kinematic::CollisionObjectCache cache;
  return cache;
}

v1::ContactLink LinkOf(kinematic::HandLink link) {
  if (link == kinematic::HandLink::kPalm) return v1::CONTACT_LINK_PALM;
  switch (kinematic::FingerOf(link)) {
    case hand::Finger::kF1:
      return v1::CONTACT_LINK_FINGER_1;
    case hand::Finger::kF2:
      return v1::CONTACT_LINK_FINGER_2;
    case hand::Finger::kF3:
      return v1::CONTACT_LINK_FINGER_3;
  }
  return v1::CONTACT_LINK_UNSPECIFIED;
}

// The metrics the physics mode reports too (evaluation.cpp), on `contacts`. Volume and eps_inf
// are left out: they enumerate hull facets, too costly on a power grasp's seven contacts.
void AddQuality(const std::vector<metrics::Contact>& contacts, const geometry::ObjectModel& object,
                double mu, google::protobuf::RepeatedPtrField<v1::Metric>* out, std::string* note,
                const char* which) {
  if (contacts.empty()) {
    *note += Cat(*note == "" ? "" : "; ", "no ", which, " contacts to measure");
    return;
  }
  metrics::GraspQualityOptions options;
  options.friction.mu = mu;
  options.torque.p_OR = object.reference_centre();
  options.compute_volume = false;
  options.compute_epsilon_linf = false;
  metrics::GraspQualityWorkspace workspace;
  try {
    const metrics::GraspQuality q = metrics::EvaluateGraspQuality(contacts, options, workspace);
    auto metric = [out](const char* name, double value) {
      v1::Metric* m = out->Add();
      m->set_name(name);
      m->set_value(value);
    };
    metric("force_closure", q.force_closure ? 1.0 : 0.0);
    metric("epsilon_l1", q.epsilon_l1);
    metric("grasp_matrix_sigma_min", q.grasp_matrix.sigma_min);
    metric("grasp_matrix_isotropy", q.grasp_matrix.isotropy);
  } catch (const std::exception& e) {
    *note += Cat(*note == "" ? "" : "; ", which, " metrics failed: ", e.what());
  }
}

}  // namespace

absl::StatusOr<v1::TrialResult> EvaluateKinematically(
    const std::shared_ptr<const geometry::ObjectModel>& object, const hand::BarrettHandModel& model,
    const plugin::GraspCandidate& candidate, const EvaluationSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  v1::TrialResult out;
  if (object->surface_mesh().triangle_count() == 0) {
    out.set_outcome(v1::OUTCOME_NOT_SIMULATED);
    out.set_reason("not closed kinematically: the object has no surface to touch (a point)");
    return out;
  }
  const std::shared_ptr<const kinematic::KinematicHand> hand = HandFor(model);
  const std::shared_ptr<const kinematic::CollisionObject> collision = Objects().Get(object);
  kinematic::KinematicClosure closure;
  try {
    closure = kinematic::CloseHand(*hand, *collision, candidate.M_OH.ToIsometry(),
                                   candidate.joints.spread_rad);
  } catch (const std::invalid_argument& e) {
    return absl::InvalidArgumentError(Cat("candidate.joint_targets: ", e.what()));
  }

  v1::KinematicResult& k = *out.mutable_kinematic();
  *k.mutable_joints() = ToProto(closure.state);
  for (int f = 0; f < 3; ++f) {
    const kinematic::FingerClosure& fc = closure.fingers[static_cast<std::size_t>(f)];
    v1::KinematicFinger* p = k.add_fingers();
    p->set_status(std::string(kinematic::FingerStatusName(fc.status)));
    p->set_proximal_rad(fc.proximal_rad);
    p->set_distal_rad(fc.distal_rad);
    p->set_breakaway(fc.breakaway);
    p->set_stopped_by(std::string(kinematic::HandLinkName(fc.stopped_by)));
    p->set_clearance_m(std::isfinite(fc.clearance_m) ? fc.clearance_m : -1.0);
    p->set_collision_queries(fc.queries);
  }
  for (const kinematic::ClosureContact& c : closure.contacts) {
    v1::Contact* p = k.add_contacts();
    p->set_link(LinkOf(c.link));
    p->set_link_part(std::string(kinematic::HandLinkName(c.link)));
    *p->mutable_position_in_object_m() = ToProto(c.p_OC);
    *p->mutable_outward_normal_in_object() = ToProto(Eigen::Vector3d(-c.n_O));
    *out.add_contacts_at_close() = *p;
  }
  k.set_fingers_in_contact(closure.fingers_in_contact);
  const kinematic::HandClearance& s = closure.start_clearance;
  k.set_collides_at_start(s.colliding);
  k.set_deepest_link_at_start(s.colliding ? std::string(kinematic::HandLinkName(s.deepest_link))
                                          : std::string());
  k.set_penetration_at_start_m(s.penetration_m);
  k.set_penetration_method(std::string(kinematic::PenetrationMethodName(s.penetration_method)));
  const bool measured = std::isfinite(s.clearance_m) && collision->has_exact_penetration();
  k.set_clearance_at_start_m(measured ? s.clearance_m : -1.0);
  k.set_closest_link_at_start(measured ? std::string(kinematic::HandLinkName(s.closest_link))
                                       : std::string());

  std::string note;
  AddQuality(kinematic::MetricContacts(closure), *object, settings.friction,
             k.mutable_real_contact_metrics(), &note, "real");
  std::vector<metrics::Contact> planned;
  for (const plugin::PlannedContact& c : candidate.contacts)
    planned.push_back({c.p_O, -c.outward_normal_O.normalized()});
  AddQuality(planned, *object, settings.friction, k.mutable_planned_contact_metrics(), &note,
             "planned");
  k.set_metrics_note(note);
  // The physics mode's places, so that clients that read only those see the same kinds of
  // numbers (client/campaign_runner.cpp stores metrics by name).
  for (const v1::Metric& m : k.real_contact_metrics())
    *out.add_metrics() = m;
  for (const v1::Metric& m : k.planned_contact_metrics()) {
    v1::Metric* p = out.add_metrics();
    p->set_name(Cat("planned.", m.name()));
    p->set_value(m.value());
  }
  auto metric = [&out](const char* name, double value) {
    v1::Metric* m = out.add_metrics();
    m->set_name(name);
    m->set_value(value);
  };
  metric("fingers_in_contact", closure.fingers_in_contact);
  metric("closing_contact_links", static_cast<double>(closure.contacts.size()));
  out.set_peak_penetration_m(s.penetration_m);

  if (s.colliding) {
    out.set_outcome(v1::OUTCOME_PENETRATING_AT_START);
    out.set_reason(Cat("the open hand overlaps the object at the grasp pose: ",
                       kinematic::HandLinkName(s.deepest_link), " ", s.penetration_m * 1e3,
                       " mm deep (", kinematic::PenetrationMethodName(s.penetration_method), ")"));
  } else if (closure.fingers_in_contact < 2) {
    out.set_outcome(v1::OUTCOME_NOT_REACHED);
    out.set_reason(Cat("only ", closure.fingers_in_contact,
                       " finger(s) touch the object when closed kinematically"));
  } else {
    out.set_outcome(v1::OUTCOME_KINEMATIC_CLOSED);
    out.set_reason(Cat(closure.fingers_in_contact, " fingers closed on the object with ",
                       closure.contacts.size(), " link contacts"));
  }
  out.set_simulated_s(0.0);
  out.set_time_to_stable_s(-1.0);  // not measured, as the physics mode says it
  out.set_wall_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return out;
}

}  // namespace graspd::service
