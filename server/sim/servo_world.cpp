// graspd/server/sim/servo_world.cpp: the servo's stepping Bullet world (servo_world.h).
#include "server/sim/servo_world.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "server/common/check.h"
#include "server/common/strings.h"
#include "server/sim/detail/bullet.h"
#include "server/sim/detail/bullet_world.h"
#include "server/sim/detail/hand_rig.h"

namespace graspd::sim {
namespace {

constexpr double kMm = 1000.0;
constexpr double kDeg = 180.0 / 3.14159265358979323846;
using detail::kHandGroup;
using detail::kObjectGroup;
using detail::kProximalLink;
using detail::kSpreadLink;
// The fastest a finger closes during the lift check (rad/s); see Lift().
constexpr double kLiftFingerSpeed_rad_s = 0.1;

double RotationAngle(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0));
}

// Linear and angular velocity that carry X_a to X_b in dt (world frame).
void VelocityBetween(const Eigen::Isometry3d& X_a, const Eigen::Isometry3d& X_b, double dt,
                     Eigen::Vector3d& v, Eigen::Vector3d& w) {
  v = (X_b.translation() - X_a.translation()) / dt;
  const Eigen::AngleAxisd turn(Eigen::Matrix3d(X_b.linear() * X_a.linear().transpose()));
  w = turn.axis() * turn.angle() / dt;
}

Eigen::Isometry3d Interpolate(const Eigen::Isometry3d& X_a, const Eigen::Isometry3d& X_b,
                              double s) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = (1.0 - s) * X_a.translation() + s * X_b.translation();
  X.linear() = Eigen::Quaterniond(X_a.linear())
                   .slerp(s, Eigen::Quaterniond(X_b.linear()))
                   .normalized()
                   .toRotationMatrix();
  return X;
}

}  // namespace

class ServoWorld::Impl {
 public:
  explicit Impl(const ServoSetup& s);
  ~Impl();

  void SetPalm(const Eigen::Isometry3d& X_WH, const Eigen::Vector3d& v, const Eigen::Vector3d& w);
  void Drive(const ServoCommand& c);
  void PhysicsStep();
  void Scan(ServoObservation& o) const;
  void Observe(ServoObservation& o) const;
  bool Sane(std::string& why) const;
  void ReleaseObject();
  void SetObjectGravity(const Eigen::Vector3d& g);

  const ServoSetup& s_;
  double h_;
  int substeps_;
  Eigen::Isometry3d X_BO_;
  Eigen::Isometry3d palm_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d palm_v_ = Eigen::Vector3d::Zero(), palm_w_ = Eigen::Vector3d::Zero();
  double time_ = 0.0;
  long steps_ = 0;
  bool unstable_ = false;
  bool lifted_ = false;
  std::string unstable_reason_;

  detail::BulletWorld bullet_;  // the trials' contacts, solver and materials
  std::unique_ptr<btMultiBody> body_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints_;
  btMultiBodyJointMotor* spread_motor_ = nullptr;
  detail::CrossBodyGear spread_mirror_;
  std::array<btMultiBodyJointMotor*, 3> finger_motor_{};
  std::array<double, 3> last_speed_{};
  std::unique_ptr<btRigidBody> object_;
  std::unique_ptr<btGeneric6DofSpring2Constraint> fixture_;
  btAlignedObjectArray<btQuaternion> world_to_local_;
  btAlignedObjectArray<btVector3> local_origin_;

 private:
  template <typename T>
  T* Add(std::unique_ptr<T> c) {
    T* raw = c.get();
    bullet_.world->addMultiBodyConstraint(raw);
    constraints_.push_back(std::move(c));
    return raw;
  }
};

ServoWorld::Impl::Impl(const ServoSetup& s)
    : s_(s),
      h_(s.settings.solver.time_step_s),
      substeps_(std::max(1, static_cast<int>(std::lround(s.settings.control_period_s / h_)))),
      X_BO_(s.object->X_OB().inverse()),
      palm_(s.X_WH),
      bullet_(s.settings.solver) {
  const SolverSettings& sv = s.settings.solver;

  // The hand: the articulation's multibody, its colliders on the SimHand's shapes.
  const HandArticulation& art = s.hand->articulation();
  const hand::HandState initial = hand::CoupledHandState(art.model(), s.spread_rad, s.proximal_rad);
  body_ = detail::BuildHandMultiBody(art, initial, s.X_WH);
  bullet_.world->addMultiBody(body_.get());
  for (int i = -1; i < kMovingLinkCount; ++i) {
    colliders_.push_back(detail::AttachHandCollider(
        bullet_.world.get(), s.hand->shapes(), body_.get(), i, static_cast<HandLink>(i + 1),
        s.settings.hand_friction, /*torsional_friction_m=*/0.0, kHandGroup, kObjectGroup));
  }
  body_->setBaseDynamicType(btCollisionObject::CF_KINEMATIC_OBJECT);
  SetPalm(s.X_WH, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());

  const HandDriveSettings& d = s.settings.drive;
  const hand::JointLimits& lim = art.model().limits();
  const double hold = d.hold_torque_nm * h_;
  const double coupling_erp = sv.coupling_erp / sv.erp;  // Bullet multiplies the two
  detail::SpreadDrive spread =
      detail::MakeSpreadDrive({body_.get(), kSpreadLink}, {body_.get(), detail::kMirrorLink},
                              initial.spread, lim, d.spread_torque_nm * h_, hold, coupling_erp);
  spread_motor_ = Add(std::move(spread.motor));
  for (auto& constraint : spread.constraints)
    Add(std::move(constraint));
  spread_mirror_ = spread.mirror;  // one body: its correction is 0, kept for uniformity
  // No TorqueSwitch here: the coupled finger is driven with the motor's full proximal torque
  // (trial.h's rig passes at most torque_switch_nm to J2 and then breaks away, which gives the
  // distal link distal_torque_nm more; a servo without breakaway needs the motor's torque).
  const double closing = d.proximal_torque_nm * h_;
  const double ratio = art.model().drivetrain().CouplingRatio();
  for (std::size_t k = 0; k < 3; ++k) {
    const int p = kProximalLink[k];
    finger_motor_[k] = Add(std::make_unique<btMultiBodyJointMotor>(body_.get(), p, 0.0, closing));
    auto coupling = std::make_unique<btMultiBodyGearConstraint>(
        body_.get(), p + 1, body_.get(), p, btVector3(0, 0, 0), btVector3(0, 0, 0),
        btMatrix3x3::getIdentity(), btMatrix3x3::getIdentity());
    coupling->setGearRatio(-ratio);  // q3 - q2 / 3 = 0
    coupling->setErp(coupling_erp);
    coupling->setMaxAppliedImpulse(hold);
    Add(std::move(coupling));
    auto pl = std::make_unique<btMultiBodyJointLimitConstraint>(body_.get(), p, lim.proximal_lower,
                                                                lim.proximal_upper);
    pl->setMaxAppliedImpulse(hold);
    Add(std::move(pl));
    auto dl = std::make_unique<btMultiBodyJointLimitConstraint>(body_.get(), p + 1,
                                                                lim.distal_lower, lim.distal_upper);
    dl->setMaxAppliedImpulse(hold);
    Add(std::move(dl));
  }

  // The object on its fixture.
  object_ =
      detail::AddObjectBody(bullet_.world.get(), *s.object, s.X_WO, s.settings.object_friction);
  fixture_ = std::make_unique<btGeneric6DofSpring2Constraint>(*object_, btTransform::getIdentity());
  for (int axis = 0; axis < 6; ++axis)
    fixture_->setLimit(axis, 0.0, 0.0);
  bullet_.world->addConstraint(fixture_.get(), /*disableCollisionsBetweenLinkedBodies=*/true);
  bullet_.world->performDiscreteCollisionDetection();
}

ServoWorld::Impl::~Impl() {
  ReleaseObject();
  bullet_.world->removeRigidBody(object_.get());
  for (auto it = constraints_.rbegin(); it != constraints_.rend(); ++it) {
    bullet_.world->removeMultiBodyConstraint(it->get());
  }
  for (auto it = colliders_.rbegin(); it != colliders_.rend(); ++it) {
    bullet_.world->removeCollisionObject(it->get());
  }
  bullet_.world->removeMultiBody(body_.get());
}

void ServoWorld::Impl::SetPalm(const Eigen::Isometry3d& X_WH, const Eigen::Vector3d& v,
                               const Eigen::Vector3d& w) {
  const btTransform X = detail::ToBt(X_WH);
  body_->setBaseWorldTransform(X);
  body_->setInterpolateBaseWorldTransform(X);
  body_->setBaseVel(detail::ToBt(v));
  body_->setBaseOmega(detail::ToBt(w));
  body_->forwardKinematics(world_to_local_, local_origin_);
  body_->updateCollisionObjectWorldTransforms(world_to_local_, local_origin_);
}

void ServoWorld::Impl::Drive(const ServoCommand& c) {
  const hand::JointLimits& lim = s_.hand->model().limits();
  spread_motor_->setPositionTarget(std::clamp(c.spread_rad, lim.spread_lower, lim.spread_upper),
                                   1.0);
  for (std::size_t k = 0; k < 3; ++k) {
    finger_motor_[k]->setVelocityTarget(c.proximal_speed_rad_s[k], 1.0);
    last_speed_[k] = c.proximal_speed_rad_s[k];
  }
}

void ServoWorld::Impl::PhysicsStep() {
  spread_mirror_.BeforeStep();
  bullet_.world->stepSimulation(h_, 0, h_);
  ++steps_;
  time_ += h_;
}

void ServoWorld::Impl::ReleaseObject() {
  if (fixture_ == nullptr) return;
  bullet_.world->removeConstraint(fixture_.get());
  fixture_.reset();
}

void ServoWorld::Impl::SetObjectGravity(const Eigen::Vector3d& g) {
  object_->setGravity(detail::ToBt(g));
}

void ServoWorld::Impl::Scan(ServoObservation& o) const {
  o.link_touching.fill(false);
  o.contact_points = 0;
  const double reach = s_.settings.thresholds.contact_distance_m;
  for (int i = 0; i < bullet_.dispatcher->getNumManifolds(); ++i) {
    const btPersistentManifold* m = bullet_.dispatcher->getManifoldByIndexInternal(i);
    const int ia = m->getBody0()->getUserIndex(), ib = m->getBody1()->getUserIndex();
    int link = -1;
    if (ia == detail::kObjectIndex && ib >= 0 && ib < kHandLinkCount) link = ib;
    if (ib == detail::kObjectIndex && ia >= 0 && ia < kHandLinkCount) link = ia;
    if (link < 0) continue;
    for (int j = 0; j < m->getNumContacts(); ++j) {
      if (m->getContactPoint(j).getDistance() > reach) continue;
      ++o.contact_points;
      o.link_touching[static_cast<std::size_t>(link)] = true;
    }
  }
  o.contact_links =
      static_cast<int>(std::count(o.link_touching.begin(), o.link_touching.end(), true));
}

void ServoWorld::Impl::Observe(ServoObservation& o) const {
  o.t_s = time_;
  o.X_WO = detail::FromBt(object_->getWorldTransform()) * X_BO_;
  o.X_WH = palm_;
  o.joints.spread = body_->getJointPos(kSpreadLink);
  for (std::size_t k = 0; k < 3; ++k) {
    o.joints.proximal[k] = body_->getJointPos(kProximalLink[k]);
    o.joints.distal[k] = body_->getJointPos(kProximalLink[k] + 1);
    o.joints.breakaway[k] = false;
  }
  Scan(o);
}

bool ServoWorld::Impl::Sane(std::string& why) const {
  const TrialThresholds& t = s_.settings.thresholds;
  const btTransform& X = object_->getWorldTransform();
  const Eigen::Vector3d v = detail::FromBt(object_->getLinearVelocity());
  const Eigen::Vector3d w = detail::FromBt(object_->getAngularVelocity());
  if (!detail::FromBt(X.getOrigin()).allFinite() || !v.allFinite() || !w.allFinite()) {
    why = "the object's state is not finite";
    return false;
  }
  double q = 0.0;
  for (int i = 0; i < body_->getNumLinks(); ++i) {
    if (!std::isfinite(body_->getJointPos(i)) || !std::isfinite(body_->getJointVel(i))) {
      why = "the hand's joint state is not finite";
      return false;
    }
    q = std::max(q, std::abs(body_->getJointVel(i)));
  }
  if (v.norm() > t.max_speed_m_s) {
    why = Cat("the object moves at ", v.norm(), " m/s (limit ", t.max_speed_m_s, ")");
    return false;
  }
  if (w.norm() > t.max_angular_speed_rad_s) {
    why = Cat("the object spins at ", w.norm(), " rad/s (limit ", t.max_angular_speed_rad_s, ")");
    return false;
  }
  if (q > t.max_joint_speed_rad_s) {
    why = Cat("a finger joint turns at ", q, " rad/s (limit ", t.max_joint_speed_rad_s, ")");
    return false;
  }
  return true;
}

ServoWorld::ServoWorld(const ServoSetup& setup) : setup_(setup) {
  GRASPD_CHECK_ARG(setup_.hand != nullptr, "ServoSetup.hand is null");
  GRASPD_CHECK_ARG(setup_.object != nullptr, "ServoSetup.object is null");
  const ServoWorldSettings& s = setup_.settings;
  ValidateSolverSettings(s.solver);
  ValidateHandDriveSettings(s.drive);
  GRASPD_CHECK_ARG(std::isfinite(s.control_period_s) && s.control_period_s > 0.0,
                   Cat("ServoWorldSettings.control_period_s = ", s.control_period_s,
                       ": must be finite and > 0"));
  GRASPD_CHECK_ARG(std::isfinite(s.lift_duration_s) && s.lift_duration_s > 0.0 &&
                       std::isfinite(s.hold_duration_s) && s.hold_duration_s >= 0.0,
                   "ServoWorldSettings: lift_duration_s must be > 0 and hold_duration_s >= 0");
  GRASPD_CHECK_ARG(
      std::isfinite(s.lift_distance_m) && s.lift_distance_m >= 0.0,
      Cat("ServoWorldSettings.lift_distance_m = ", s.lift_distance_m, ": must be finite and >= 0"));
  GRASPD_CHECK_ARG(std::isfinite(s.gravity_m_s2) && s.gravity_m_s2 >= 0.0,
                   "ServoWorldSettings.gravity_m_s2 must be finite and >= 0");
  GRASPD_CHECK_ARG(!(s.object_friction < 0.0) && !(s.hand_friction < 0.0) &&
                       std::isfinite(s.object_friction) && std::isfinite(s.hand_friction),
                   "ServoWorldSettings: frictions must be finite and >= 0");
  GRASPD_CHECK_ARG(setup_.X_WO.matrix().allFinite() && setup_.X_WH.matrix().allFinite(),
                   "ServoSetup: X_WO and X_WH must be finite");
  const hand::HandState start =
      hand::CoupledHandState(setup_.hand->model(), setup_.spread_rad, setup_.proximal_rad);
  hand::CheckHandState(setup_.hand->model(), start);
  impl_ = std::make_unique<Impl>(setup_);
  impl_->Observe(observation_);
}

ServoWorld::~ServoWorld() = default;

double ServoWorld::control_period_s() const {
  return impl_->substeps_ * impl_->h_;
}

bool ServoWorld::Step(const ServoCommand& command) {
  if (impl_->lifted_) throw std::logic_error("ServoWorld::Step after Lift");
  if (impl_->unstable_) return false;
  bool finite = command.X_WH.matrix().allFinite() && std::isfinite(command.spread_rad);
  for (double v : command.proximal_speed_rad_s)
    finite = finite && std::isfinite(v);
  if (!finite) {
    impl_->unstable_ = true;
    impl_->unstable_reason_ = "a command held a non-finite number; nothing simulated after it";
    return false;
  }
  impl_->Drive(command);
  const Eigen::Isometry3d X_start = impl_->palm_;
  const int n = impl_->substeps_;
  for (int i = 0; i < n; ++i) {
    const Eigen::Isometry3d next = Interpolate(X_start, command.X_WH, (i + 1.0) / n);
    Eigen::Vector3d v, w;
    VelocityBetween(impl_->palm_, next, impl_->h_, v, w);
    impl_->SetPalm(impl_->palm_, v, w);
    impl_->PhysicsStep();
    impl_->palm_ = next;
    std::string why;
    if (!impl_->Sane(why)) {
      impl_->unstable_ = true;
      impl_->unstable_reason_ = Cat("simulation unstable at t = ", impl_->time_, " s: ", why);
      return false;
    }
  }
  impl_->SetPalm(impl_->palm_, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  impl_->Observe(observation_);
  return true;
}

ServoOutcome ServoWorld::Lift() {
  if (impl_->lifted_) throw std::logic_error("ServoWorld::Lift called twice");
  impl_->lifted_ = true;
  Impl& w = *impl_;
  ServoOutcome out;
  auto finish = [&](Outcome o, std::string reason) {
    out.outcome = o;
    out.reason = std::move(reason);
    out.physics_steps = w.steps_;
    out.simulated_time_s = w.time_;
    w.Observe(observation_);
    return out;
  };
  if (w.unstable_) return finish(Outcome::kUnstable, w.unstable_reason_);
  w.Observe(observation_);
  out.contact_links_at_lift = observation_.contact_links;
  if (observation_.contact_links == 0) {
    return finish(Outcome::kNotReached, "no hand link touches the object when the lift starts");
  }
  const TrialThresholds& t = setup_.settings.thresholds;
  const ServoWorldSettings& s = setup_.settings;
  // The fingers keep pressing (a blocked velocity motor pushes with its full torque whatever
  // its target) but no longer chase the squeeze fast: a finger that slides on the object then
  // creeps instead of kneading it through the lift.
  for (std::size_t k = 0; k < 3; ++k) {
    w.finger_motor_[k]->setVelocityTarget(
        std::clamp(w.last_speed_[k], -kLiftFingerSpeed_rad_s, kLiftFingerSpeed_rad_s), 1.0);
  }
  w.ReleaseObject();
  w.SetObjectGravity({0.0, 0.0, -s.gravity_m_s2});
  // The object first settles in the still hand (the fixture's support handed over to the
  // fingers); "where the hand held it" is where it rests then.
  const Eigen::Vector3d p_HCm_start =
      w.palm_.inverse() * detail::FromBt(w.object_->getWorldTransform().getOrigin());
  const long settle_steps = std::lround(s.settle_duration_s / w.h_);
  for (long i = 0; i < settle_steps; ++i) {
    w.SetPalm(w.palm_, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    w.PhysicsStep();
    std::string why;
    if (!w.Sane(why)) {
      return finish(Outcome::kUnstable,
                    Cat("simulation unstable as the object settled at t = ", w.time_, " s: ", why));
    }
  }
  w.Observe(observation_);
  const Eigen::Isometry3d X_HO_ref = w.palm_.inverse() * observation_.X_WO;
  const Eigen::Vector3d p_HCm_ref =
      w.palm_.inverse() * detail::FromBt(w.object_->getWorldTransform().getOrigin());
  if ((p_HCm_ref - p_HCm_start).norm() >= t.drop_distance_m || observation_.contact_links == 0) {
    return finish(Outcome::kDropped, Cat("dropped when the fixture let go: the object fell ",
                                         (p_HCm_ref - p_HCm_start).norm() * kMm, " mm in ",
                                         s.settle_duration_s, " s"));
  }
  const Eigen::Isometry3d X_lift0 = w.palm_;
  const double total = s.lift_duration_s + s.hold_duration_s;
  double no_contact = 0.0;
  bool slipped = false;
  std::string slip_reason;
  const double dt = w.h_;
  const long steps = std::max(1L, static_cast<long>(std::ceil(total / dt - 1e-9)));
  for (long i = 1; i <= steps; ++i) {
    const double tau = std::min(1.0, (i * dt) / s.lift_duration_s);
    const double smooth = tau * tau * (3.0 - 2.0 * tau);  // smoothstep: no jerk at either end
    Eigen::Isometry3d next = X_lift0;
    next.translation().z() += s.lift_distance_m * smooth;
    Eigen::Vector3d v, om;
    VelocityBetween(w.palm_, next, dt, v, om);
    w.SetPalm(w.palm_, v, om);
    w.PhysicsStep();
    w.palm_ = next;
    std::string why;
    if (!w.Sane(why)) {
      return finish(Outcome::kUnstable,
                    Cat("simulation unstable in the lift at t = ", w.time_, " s: ", why));
    }
    if (i % w.substeps_ != 0 && i != steps) continue;  // judged once per control period
    w.Observe(observation_);
    const Eigen::Isometry3d X_HW = w.palm_.inverse();
    const double slip =
        (X_HW * detail::FromBt(w.object_->getWorldTransform().getOrigin()) - p_HCm_ref).norm();
    const double turn =
        RotationAngle(X_HO_ref.linear().transpose() * (X_HW * observation_.X_WO).linear());
    out.max_slip_m = std::max(out.max_slip_m, slip);
    out.max_rotation_rad = std::max(out.max_rotation_rad, turn);
    no_contact = observation_.contact_links == 0 ? no_contact + w.substeps_ * dt : 0.0;
    if (slip >= t.drop_distance_m) {
      return finish(
          Outcome::kDropped,
          Cat("dropped in the lift at t = ", w.time_, " s: the object is ", slip * kMm,
              " mm from where the hand held it (limit ", t.drop_distance_m * kMm, " mm)"));
    }
    if (no_contact >= t.contact_persistence_s - 1e-12) {
      return finish(Outcome::kDropped,
                    Cat("dropped in the lift at t = ", w.time_,
                        " s: no hand link has touched the object for ", no_contact, " s"));
    }
    if (!slipped && (slip >= t.slip_distance_m || turn >= t.slip_rotation_rad)) {
      slipped = true;
      slip_reason = Cat("slipped in the lift at t = ", w.time_, " s: moved ", slip * kMm,
                        " mm and turned ", turn * kDeg, " deg relative to the palm (limits ",
                        t.slip_distance_m * kMm, " mm, ", t.slip_rotation_rad * kDeg, " deg)");
    }
  }
  if (slipped) return finish(Outcome::kSlipped, slip_reason);
  return finish(Outcome::kHeld,
                Cat("held through the lift: at most ", out.max_slip_m * kMm, " mm and ",
                    out.max_rotation_rad * kDeg, " deg relative to the palm"));
}

}  // namespace graspd::sim
