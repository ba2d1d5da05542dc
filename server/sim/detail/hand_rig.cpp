// graspd/server/sim/detail/hand_rig.cpp: the BH8 multibody, its shapes and drives.
#include "server/sim/detail/hand_rig.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <tuple>
#include <vector>

#include "server/common/check.h"
#include "server/sim/detail/contact_materials.h"
#include "server/sim/detail/joint_constraints.h"
#include "server/sim/sim_hand.h"

namespace graspd::sim {
namespace detail {
namespace {

// Spread servo: the position error corrected per step (a stiff but not ringing servo).
constexpr double kSpreadServoErp = 0.2;
// The worm's play (rad): the ratchet holds a driven joint this far behind the angle it reached,
// so that the solver's jitter about a still joint creates no limit row (each costs an
// articulated-body pass per step); 2 mrad is 0.3 mm at a fingertip.
constexpr double kWormBacklash = 2e-3;
// The upper bound of a ratchet, which has none (rad): far beyond any joint's range.
constexpr double kNoUpperBound = 1e3;
// A joint at its upper limit within this counts as there (rad).
constexpr double kAtLimitTolerance = 1e-3;
// How far a joint may pass a limit before the limit acts (rad). Bullet creates a limit row
// whenever the joint is at or beyond its bound, and a resting finger sits exactly on its lower
// stop (as does the spread of a power grasp): without the slack every such joint would cost the
// solver a row setup (an articulated-body pass) and its sweeps every step while its motor
// already holds it. 1 mrad is 0.1 mm at a fingertip.
constexpr double kLimitSlack = 1e-3;

std::unique_ptr<btBoxShape> MakeBox(const Eigen::Vector3d& half, double margin) {
  auto box = std::make_unique<btBoxShape>(ToBt(half));
  box->setMargin(margin);
  return box;
}

}  // namespace

SpreadDrive MakeSpreadDrive(BodyJoint f1_knuckle, BodyJoint f2_knuckle, double initial_spread_rad,
                            const hand::JointLimits& limits, double spread_impulse,
                            double hold_impulse, double coupling_erp) {
  SpreadDrive drive;
  drive.motor = std::make_unique<JointMotor>(f1_knuckle.body, f1_knuckle.link, 0.0, spread_impulse);
  drive.motor->setPositionTarget(initial_spread_rad, 1.0);
  drive.motor->setVelocityTarget(0.0, 1.0);
  drive.motor->setErp(kSpreadServoErp);
  auto mirror = std::make_unique<btMultiBodyGearConstraint>(
      f2_knuckle.body, f2_knuckle.link, f1_knuckle.body, f1_knuckle.link, btVector3(0, 0, 0),
      btVector3(0, 0, 0), btMatrix3x3::getIdentity(), btMatrix3x3::getIdentity());
  mirror->setGearRatio(-1.0);  // q_F2 - q_F1 = 0
  mirror->setErp(coupling_erp);
  mirror->setMaxAppliedImpulse(hold_impulse);
  drive.mirror = {mirror.get(), f2_knuckle, f1_knuckle, -1.0};
  drive.constraints.push_back(std::move(mirror));
  for (const BodyJoint& knuckle : {f1_knuckle, f2_knuckle}) {
    auto limit =
        std::make_unique<JointLimit>(knuckle.body, knuckle.link, limits.spread_lower - kLimitSlack,
                                     limits.spread_upper + kLimitSlack);
    limit->setMaxAppliedImpulse(hold_impulse);
    drive.constraints.push_back(std::move(limit));
  }
  return drive;
}

void CrossBodyGear::BeforeStep() const {
  GRASPD_INVARIANT(b.link < a.body->getNumLinks(), "Bullet reads link b off body a");
  const double q_b_read_on_a = a.body->getJointPos(b.link);
  gear->setRelativePositionTarget(ratio * (q_b_read_on_a - b.body->getJointPos(b.link)));
}

HandShapes::HandShapes(const HandArticulation& hand) {
  const double margin = hand.settings().margin_m;
  for (const LinkDescription& link : hand.links()) {
    const bool palm = link.link == HandLink::kPalm;
    if (!palm && link.boxes.size() == 1 && link.boxes.front().p_BC.norm() == 0.0) {
      roots_.push_back(MakeBox(link.boxes.front().half_extents, margin));
    } else {
      auto compound = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/false);
      if (palm) {
        auto cylinder = std::make_unique<btCylinderShapeZ>(
            btVector3(link.cylinder_radius_m, link.cylinder_radius_m, link.cylinder_half_height_m));
        cylinder->setMargin(margin);
        btTransform at = btTransform::getIdentity();
        at.setOrigin(ToBt(link.p_HCylinder));
        compound->addChildShape(at, cylinder.get());
        children_.push_back(std::move(cylinder));
      }
      for (const CollisionBox& box : link.boxes) {
        auto child = MakeBox(box.half_extents, margin);
        btTransform at = btTransform::getIdentity();
        at.setOrigin(ToBt(box.p_BC));
        compound->addChildShape(at, child.get());
        children_.push_back(std::move(child));
      }
      roots_.push_back(std::move(compound));
    }
    by_link_[static_cast<int>(link.link)] = roots_.back().get();
  }
}

HandShapes::~HandShapes() {
  roots_.clear();
  children_.clear();
}

std::unique_ptr<btMultiBody> BuildHandChainBody(const HandArticulation& hand,
                                                std::span<const HandLink> chain,
                                                const hand::HandState& state,
                                                const Eigen::Isometry3d& X_WH) {
  const LinkDescription& palm = hand.link(HandLink::kPalm);
  auto body = std::make_unique<btMultiBody>(static_cast<int>(chain.size()), palm.mass_kg,
                                            ToBt(palm.inertia_B),
                                            /*fixedBase=*/false, /*canSleep=*/false);
  body->setBaseWorldTransform(ToBt(X_WH));  // the palm's body frame is H
  const auto index_in_chain = [&](HandLink link) {
    const auto it = std::find(chain.begin(), chain.end(), link);
    GRASPD_INVARIANT(link == HandLink::kPalm || it != chain.end(),
                     "a link's parent is in its chain");
    return link == HandLink::kPalm ? -1 : static_cast<int>(it - chain.begin());
  };
  for (std::size_t i = 0; i < chain.size(); ++i) {
    const LinkDescription& link = hand.link(chain[i]);
    const LinkDescription& parent = hand.link(link.parent);
    const int parent_index = index_in_chain(link.parent);
    GRASPD_INVARIANT(parent_index < static_cast<int>(i), "a chain lists parents first");
    const Eigen::Matrix3d R_HB = link.X_HB.linear();
    const Eigen::Matrix3d R_HP = parent.X_HB.linear();
    // Bullet's rotParentToThis maps parent-body coordinates to this body's.
    btQuaternion parent_to_this;
    ToBt(Eigen::Matrix3d(R_HB.transpose() * R_HP)).getRotation(parent_to_this);
    const Eigen::Vector3d axis_B = R_HB.transpose() * link.axis_H;
    const Eigen::Vector3d parent_com_to_pivot =
        R_HP.transpose() * (link.p_HJ - parent.X_HB.translation());
    const Eigen::Vector3d pivot_to_com = R_HB.transpose() * (link.X_HB.translation() - link.p_HJ);
    // The drive's reflected inertia acts about the joint axis, which is B's z axis.
    const Eigen::Vector3d inertia = link.inertia_B + link.armature_kg_m2 * Eigen::Vector3d::UnitZ();
    body->setupRevolute(static_cast<int>(i), link.mass_kg, ToBt(inertia), parent_index,
                        parent_to_this, ToBt(axis_B), ToBt(parent_com_to_pivot), ToBt(pivot_to_com),
                        /*disableParentCollision=*/true);
  }
  body->finalizeMultiDof();
  for (std::size_t i = 0; i < chain.size(); ++i) {
    body->setJointPos(static_cast<int>(i), HandArticulation::JointAngle(chain[i], state));
  }
  // The links touch each other only at their joints; the hand never grasps itself.
  body->setHasSelfCollision(false);
  // Bullet's default damping acts on absolute link velocities and would drag on a moving palm.
  body->setLinearDamping(0.0);
  body->setAngularDamping(0.0);
  body->setMaxCoordinateVelocity(kJointSpeedClamp_rad_s);  // sim_settings.h
  return body;
}

std::span<const HandLink> WholeHandChain() {
  static constexpr std::array<HandLink, kMovingLinkCount> kAll = [] {
    std::array<HandLink, kMovingLinkCount> all{};
    for (int i = 1; i < kHandLinkCount; ++i)
      all[static_cast<std::size_t>(i - 1)] = static_cast<HandLink>(i);
    return all;
  }();
  return kAll;
}

std::unique_ptr<btMultiBody> BuildHandMultiBody(const HandArticulation& hand,
                                                const hand::HandState& state,
                                                const Eigen::Isometry3d& X_WH) {
  return BuildHandChainBody(hand, WholeHandChain(), state, X_WH);
}

std::span<const HandLink> FingerChain(int finger) {
  static constexpr std::array<HandLink, 3> kF1 = {HandLink::kF1Knuckle, HandLink::kF1Proximal,
                                                  HandLink::kF1Distal};
  static constexpr std::array<HandLink, 3> kF2 = {HandLink::kF2Knuckle, HandLink::kF2Proximal,
                                                  HandLink::kF2Distal};
  static constexpr std::array<HandLink, 2> kF3 = {HandLink::kF3Proximal, HandLink::kF3Distal};
  GRASPD_INVARIANT(finger >= 0 && finger < 3, "finger index in 0..2");
  if (finger == 0) return kF1;
  if (finger == 1) return kF2;
  return kF3;
}

std::unique_ptr<btMultiBodyLinkCollider> AttachHandCollider(
    btMultiBodyDynamicsWorld* world, const HandShapes& shapes, btMultiBody* body, int index,
    HandLink link, double friction, double torsional_friction_m, int group, int mask) {
  auto collider = std::make_unique<btMultiBodyLinkCollider>(body, index);
  collider->setCollisionShape(shapes.shape(link));
  const ContactMaterial material = HandLinkMaterial(friction, torsional_friction_m);
  collider->setFriction(material.friction);
  collider->setRestitution(0.0);
  collider->setRollingFriction(0.0);
  collider->setSpinningFriction(material.spinning_friction);
  collider->setUserIndex(static_cast<int>(link));
  collider->setActivationState(DISABLE_DEACTIVATION);
  world->addCollisionObject(collider.get(), group, mask);
  if (index < 0) {
    body->setBaseCollider(collider.get());
  } else {
    body->getLink(index).m_collider = collider.get();
  }
  return collider;
}

template <typename T>
T* HandRig::Add(std::unique_ptr<T> constraint, bool in_world) {
  T* raw = constraint.get();
  if (in_world) Attach(raw);
  constraints_.push_back(std::move(constraint));
  return raw;
}

void HandRig::Attach(btMultiBodyConstraint* constraint) {
  world_->addMultiBodyConstraint(constraint);
  in_world_.push_back(constraint);
}

void HandRig::Detach(btMultiBodyConstraint* constraint) {
  const auto it = std::find(in_world_.begin(), in_world_.end(), constraint);
  if (it == in_world_.end()) return;
  world_->removeMultiBodyConstraint(constraint);
  in_world_.erase(it);
}

HandRig::HandRig(const SimHand& hand, const HandDriveSettings& drive, const SolverSettings& solver,
                 btMultiBodyDynamicsWorld* world, const hand::HandState& initial,
                 const Eigen::Isometry3d& X_WH, double friction, double torsional_friction_m,
                 int group, int mask)
    : hand_(hand.articulation()), drive_(drive), h_(solver.time_step_s), world_(world) {
  for (int k = 0; k < 3; ++k) {
    const std::span<const HandLink> chain = FingerChain(k);
    auto& body = bodies_[static_cast<std::size_t>(k)];
    body = BuildHandChainBody(hand_, chain, initial, X_WH);
    world_->addMultiBody(body.get());
    const bool with_palm = k == 2;  // the palm's collider rides on F3's base
    if (!with_palm) {
      // Bullet reads a base's kinematic flag off its collider, so F1's and F2's bases get one
      // too, kept out of the world (the palm collides once, as F3's base).
      auto stand = std::make_unique<btMultiBodyLinkCollider>(body.get(), -1);
      stand->setCollisionShape(hand.shapes().shape(HandLink::kPalm));
      body->setBaseCollider(stand.get());
      unlisted_bases_.push_back(std::move(stand));
    }
    for (int i = with_palm ? -1 : 0; i < static_cast<int>(chain.size()); ++i) {
      const HandLink link = i < 0 ? HandLink::kPalm : chain[static_cast<std::size_t>(i)];
      // The torsional friction is times the object's mu (trial.h).
      colliders_.push_back(AttachHandCollider(world_, hand.shapes(), body.get(), i, link, friction,
                                              torsional_friction_m, group, mask));
    }
  }
  for (auto& body : bodies_)
    body->setBaseDynamicType(btCollisionObject::CF_KINEMATIC_OBJECT);
  SetPalmMotion(X_WH, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());

  const hand::JointLimits& limits = hand_.model().limits();
  const double hold = drive_.hold_torque_nm * h_;
  const double coupling_erp = solver.coupling_erp / solver.erp;  // Bullet multiplies the two

  SpreadDrive spread = MakeSpreadDrive({bodies_[0].get(), 0}, {bodies_[1].get(), 0}, initial.spread,
                                       limits, drive_.spread_torque_nm * h_, hold, coupling_erp);
  Add(std::move(spread.motor));
  for (auto& constraint : spread.constraints)
    Add(std::move(constraint));
  spread_mirror_ = spread.mirror;

  for (int k = 0; k < 3; ++k) {
    Finger& f = fingers_[static_cast<std::size_t>(k)];
    f.body = bodies_[static_cast<std::size_t>(k)].get();
    const std::span<const HandLink> chain = FingerChain(k);
    f.proximal = static_cast<int>(chain.size()) - 2;  // each chain ends proximal, distal
    f.distal = f.proximal + 1;
    // At rest the worm holds the finger (velocity 0 up to hold_torque_nm).
    f.proximal_motor =
        Add(std::make_unique<JointMotor>(f.body, f.proximal, 0.0, drive_.hold_torque_nm * h_));
    // The distal motor drives J3 after breakaway only; until then it stays out of the world (a
    // row with no impulse still costs the solver its setup, an articulated-body pass per step).
    f.distal_motor = Add(std::make_unique<JointMotor>(f.body, f.distal, 0.0, 0.0),
                         /*in_world=*/false);
    auto coupling = std::make_unique<btMultiBodyGearConstraint>(
        f.body, f.distal, f.body, f.proximal, btVector3(0, 0, 0), btVector3(0, 0, 0),
        btMatrix3x3::getIdentity(), btMatrix3x3::getIdentity());
    coupling->setGearRatio(-hand_.model().drivetrain().CouplingRatio());  // q3 - q2 / 3 = 0
    coupling->setErp(coupling_erp);
    coupling->setMaxAppliedImpulse(hold);
    f.coupling = Add(std::move(coupling));
    f.proximal_limit =
        Add(std::make_unique<JointLimit>(f.body, f.proximal, limits.proximal_lower - kLimitSlack,
                                         limits.proximal_upper + kLimitSlack));
    f.proximal_limit->setMaxAppliedImpulse(hold);
    f.distal_limit = Add(std::make_unique<JointLimit>(
        f.body, f.distal, limits.distal_lower - kLimitSlack, limits.distal_upper + kLimitSlack));
    f.distal_limit->setMaxAppliedImpulse(hold);
    // The self-locking worm (Ratchet): a lower bound that follows the driven joint up, with no
    // upper bound of its own (the joint stops above are the limits').
    for (const auto& [lock, link, lower] :
         {std::tuple{&f.proximal_lock, f.proximal, limits.proximal_lower},
          std::tuple{&f.distal_lock, f.distal, limits.distal_lower}}) {
      *lock = Add(std::make_unique<JointLimit>(f.body, link, lower - kWormBacklash, kNoUpperBound));
      (*lock)->setMaxAppliedImpulse(drive_.lock_torque_nm * h_);
    }
  }
}

HandRig::~HandRig() {
  for (auto it = in_world_.rbegin(); it != in_world_.rend(); ++it) {
    world_->removeMultiBodyConstraint(*it);
  }
  for (auto it = colliders_.rbegin(); it != colliders_.rend(); ++it) {
    world_->removeCollisionObject(it->get());
  }
  for (auto it = bodies_.rbegin(); it != bodies_.rend(); ++it)
    world_->removeMultiBody(it->get());
}

void HandRig::SetPalmMotion(const Eigen::Isometry3d& X_WH, const Eigen::Vector3d& v_W,
                            const Eigen::Vector3d& omega_W) {
  const btTransform X = ToBt(X_WH);
  for (auto& body : bodies_) {
    body->setBaseWorldTransform(X);
    body->setInterpolateBaseWorldTransform(X);
    body->setBaseVel(ToBt(v_W));
    body->setBaseOmega(ToBt(omega_W));
    // The colliders follow now, so that collision detection sees the palm where it is.
    body->forwardKinematics(world_to_local_, local_origin_);
    body->updateCollisionObjectWorldTransforms(world_to_local_, local_origin_);
  }
}

void HandRig::StartClosing(const std::array<bool, 3>& fingers, double proximal_speed) {
  for (int k = 0; k < 3; ++k) {
    Finger& f = fingers_[static_cast<std::size_t>(k)];
    if (!fingers[static_cast<std::size_t>(k)] || f.closing) continue;
    f.closing = true;
    f.speed = proximal_speed;
    f.proximal_motor->setVelocityTarget(proximal_speed, 1.0);
    // The clutch passes at most torque_switch_nm to J2 (beyond it, it slips and breaks away).
    f.proximal_motor->setMaxAppliedImpulse(
        std::min(drive_.proximal_torque_nm, drive_.torque_switch_nm) * h_);
  }
}

void HandRig::Break(int k) {
  Finger& f = fingers_[static_cast<std::size_t>(k)];
  f.broken = true;
  // The clutch free-wheels: no motor torque reaches J2 any more, and its worm holds the
  // proximal link where it is (velocity 0 up to hold_torque_nm). The gear is released: taken
  // out of the world, as the distal motor comes in.
  Detach(f.coupling);
  f.proximal_motor->setVelocityTarget(0.0, 1.0);
  f.proximal_motor->setMaxAppliedImpulse(drive_.hold_torque_nm * h_);
  const hand::Drivetrain& d = hand_.model().drivetrain();
  f.distal_motor->setVelocityTarget(f.speed * d.proximal_ratio / d.distal_drive_ratio, 1.0);
  f.distal_motor->setMaxAppliedImpulse(drive_.distal_torque_nm * h_);
  Attach(f.distal_motor);
}

void HandRig::UpdateDrive(double dt, const std::array<bool, 3>& proximal_contact,
                          std::vector<DriveEvent>& events) {
  const hand::JointLimits& limits = hand_.model().limits();
  const double s = drive_.stall_speed_rad_s;
  for (int k = 0; k < 3; ++k) {
    Finger& f = fingers_[static_cast<std::size_t>(k)];
    if (!f.closing) continue;
    const double qp = f.body->getJointPos(f.proximal);
    const double vp = f.body->getJointVel(f.proximal), vd = f.body->getJointVel(f.distal);
    const bool still = std::abs(vp) < s && std::abs(vd) < s;
    f.stall_timer = still ? f.stall_timer + dt : 0.0;
    const bool stalled = f.stall_timer >= drive_.stall_time_s;
    if (stalled && !f.stalled) events.push_back({DriveEvent::Kind::kStall, k});
    f.stalled = stalled;

    if (drive_.self_locking) Ratchet(f);
    if (f.broken) continue;
    const double torque = f.proximal_motor->getAppliedImpulse(0) / h_;
    const bool blocked =
        proximal_contact[static_cast<std::size_t>(k)] && std::abs(vp) < s &&
        torque >= std::min(drive_.proximal_torque_nm, drive_.torque_switch_nm) * (1.0 - 1e-9);
    f.break_timer = blocked ? f.break_timer + dt : 0.0;
    if (f.break_timer >= drive_.breakaway_time_s ||
        qp >= limits.proximal_upper - kAtLimitTolerance) {
      Break(k);
      f.stalled = false;
      f.stall_timer = 0.0;
      events.push_back({DriveEvent::Kind::kBreakaway, k});
    }
  }
}

void HandRig::Ratchet(Finger& f) {
  // The joint the motor drives may close further but not open: its limit's lower bound follows
  // it up (a limit row exists only when the joint is at or below the bound, so a finger that
  // keeps closing costs the solver nothing). Coupled, that joint is J2 (J3 follows by the
  // gear); after breakaway J3 (J2 is held by its worm).
  btMultiBodyJointLimitConstraint* limit = f.broken ? f.distal_lock : f.proximal_lock;
  const int link = f.broken ? f.distal : f.proximal;
  limit->setLowerBound(std::max(limit->getLowerBound(), f.body->getJointPos(link) - kWormBacklash));
}

bool HandRig::AllClosingStalled() const {
  return std::all_of(fingers_.begin(), fingers_.end(),
                     [](const Finger& f) { return !f.closing || f.stalled; });
}

hand::HandState HandRig::State() const {
  hand::HandState state;
  state.spread = bodies_[0]->getJointPos(0);  // F1's knuckle
  for (int k = 0; k < 3; ++k) {
    const Finger& f = fingers_[static_cast<std::size_t>(k)];
    state.proximal[static_cast<std::size_t>(k)] = f.body->getJointPos(f.proximal);
    state.distal[static_cast<std::size_t>(k)] = f.body->getJointPos(f.distal);
    state.breakaway[static_cast<std::size_t>(k)] = f.broken;
  }
  return state;
}

Eigen::Isometry3d HandRig::PalmPose() const {
  return FromBt(bodies_[2]->getBaseWorldTransform());
}

double HandRig::MaxJointSpeed() const {
  double m = 0.0;
  for (const auto& body : bodies_) {
    for (int i = 0; i < body->getNumLinks(); ++i)
      m = std::max(m, std::abs(body->getJointVel(i)));
  }
  return m;
}

bool HandRig::IsFinite() const {
  for (const auto& body : bodies_) {
    for (int i = 0; i < body->getNumLinks(); ++i) {
      if (!std::isfinite(body->getJointPos(i)) || !std::isfinite(body->getJointVel(i))) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace detail

SimHand::SimHand(HandArticulation articulation)
    : articulation_(std::move(articulation)),
      shapes_(std::make_unique<detail::HandShapes>(articulation_)) {}

SimHand::~SimHand() = default;

std::shared_ptr<const SimHand> SimHand::Create(const hand::BarrettHandModel& model,
                                               const HandBodySettings& settings) {
  return std::shared_ptr<const SimHand>(new SimHand(HandArticulation::FromModel(model, settings)));
}

std::array<Eigen::Isometry3d, kHandLinkCount> BulletLinkPoses(const HandArticulation& hand,
                                                              const hand::HandState& state,
                                                              BulletHandLayout layout) {
  std::vector<std::span<const HandLink>> chains;
  if (layout == BulletHandLayout::kWholeHand) {
    chains.push_back(detail::WholeHandChain());
  } else {
    for (int k = 0; k < 3; ++k)
      chains.push_back(detail::FingerChain(k));
  }
  std::array<Eigen::Isometry3d, kHandLinkCount> out;
  out.fill(Eigen::Isometry3d::Identity());  // the palm; every link is overwritten below
  for (const std::span<const HandLink> chain : chains) {
    std::unique_ptr<btMultiBody> body =
        detail::BuildHandChainBody(hand, chain, state, Eigen::Isometry3d::Identity());
    btAlignedObjectArray<btQuaternion> world_to_local;
    btAlignedObjectArray<btVector3> local_origin;
    body->forwardKinematics(world_to_local, local_origin);
    for (std::size_t i = 0; i < chain.size(); ++i) {
      const LinkDescription& link = hand.link(chain[i]);
      const int slot = static_cast<int>(i) + 1;  // slot 0 is the base
      const btTransform X_WB(world_to_local[slot].inverse(), local_origin[slot]);
      out[static_cast<std::size_t>(chain[i])] =
          detail::FromBt(X_WB) * link.X_HB.inverse() * link.X_HL;
    }
  }
  return out;
}

}  // namespace graspd::sim
