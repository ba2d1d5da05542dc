// graspd/server/sim/detail/trial_world.cpp: the per-trial Bullet world.
#include "server/sim/detail/trial_world.h"

#include <algorithm>
#include <cmath>

namespace graspd::sim::detail {

TrialWorld::TrialWorld(const TrialRequest& r, const hand::HandState& initial,
                       const Eigen::Isometry3d& X_WH, const Eigen::Isometry3d& X_WO)
    : h_(r.solver.time_step_s), X_BO_(r.object->X_OB().inverse()), bullet_(r.solver) {
  hand_ =
      std::make_unique<HandRig>(*r.hand, r.drive, r.solver, bullet_.world.get(), initial, X_WH,
                                r.hand_friction, r.torsional_friction_m, kHandGroup, kObjectGroup);
  object_ = AddObjectBody(bullet_.world.get(), *r.object, X_WO, r.object_friction);
}

TrialWorld::~TrialWorld() {
  ReleaseObject();
  bullet_.world->removeRigidBody(object_.get());
  hand_.reset();
}

void TrialWorld::SetPalmMotion(const Eigen::Isometry3d& X_WH, const Eigen::Vector3d& v_W,
                               const Eigen::Vector3d& omega_W) {
  hand_->SetPalmMotion(X_WH, v_W, omega_W);
}

void TrialWorld::SetObjectGravity(const Eigen::Vector3d& g_W) {
  object_->setGravity(ToBt(g_W));
}

void TrialWorld::HoldObject() {
  fixture_ = std::make_unique<btGeneric6DofSpring2Constraint>(*object_, btTransform::getIdentity());
  for (int axis = 0; axis < 6; ++axis)
    fixture_->setLimit(axis, 0.0, 0.0);
  fixture_feedback_ = btJointFeedback();
  fixture_->setJointFeedback(&fixture_feedback_);
  bullet_.world->addConstraint(fixture_.get(), /*disableCollisionsBetweenLinkedBodies=*/true);
}

void TrialWorld::ReleaseObject() {
  if (fixture_ == nullptr) return;
  bullet_.world->removeConstraint(fixture_.get());
  fixture_.reset();
}

double TrialWorld::FixtureForce() const {
  return fixture_ == nullptr ? 0.0 : FromBt(fixture_feedback_.m_appliedForceBodyB).norm();
}

void TrialWorld::ApplyObjectForce(const Eigen::Vector3d& f_W) {
  object_->applyCentralForce(ToBt(f_W));
}

void TrialWorld::Step() {
  hand_->BeforeStep();
  bullet_.world->stepSimulation(h_, 0, h_);
}

void TrialWorld::DetectCollisions() {
  bullet_.world->performDiscreteCollisionDetection();
}

ContactScan TrialWorld::Scan(double contact_distance_m) const {
  ContactScan scan;
  const Eigen::Isometry3d X_OW = ObjectPose().inverse();
  const int manifolds = bullet_.dispatcher->getNumManifolds();
  for (int i = 0; i < manifolds; ++i) {
    const btPersistentManifold* m = bullet_.dispatcher->getManifoldByIndexInternal(i);
    const int ia = m->getBody0()->getUserIndex();
    const int ib = m->getBody1()->getUserIndex();
    const auto is_link = [](int index) { return index >= 0 && index < kHandLinkCount; };
    bool object_is_b = false;
    if (ib == kObjectIndex && is_link(ia)) {
      object_is_b = true;
    } else if (!(ia == kObjectIndex && is_link(ib))) {
      continue;  // not a hand-object pair
    }
    const int link = object_is_b ? ia : ib;
    for (int j = 0; j < m->getNumContacts(); ++j) {
      const btManifoldPoint& p = m->getContactPoint(j);
      const double distance = p.getDistance();
      scan.max_penetration_m = std::max(scan.max_penetration_m, -distance);
      if (distance > contact_distance_m) continue;
      // Bullet's normal is on B and points towards A.
      const btVector3 n_outward_W = object_is_b ? p.m_normalWorldOnB : -p.m_normalWorldOnB;
      const btVector3 p_W = object_is_b ? p.getPositionWorldOnB() : p.getPositionWorldOnA();
      SimContact c;
      c.link = static_cast<HandLink>(link);
      c.p_OC = X_OW * FromBt(p_W);
      c.n_O = -(X_OW.linear() * FromBt(n_outward_W)).normalized();
      c.normal_force_n = p.getAppliedImpulse() / h_;
      c.distance_m = distance;
      scan.contacts.push_back(c);
      scan.link_touching[static_cast<std::size_t>(link)] = true;
    }
  }
  scan.count = static_cast<int>(scan.contacts.size());
  scan.links =
      static_cast<int>(std::count(scan.link_touching.begin(), scan.link_touching.end(), true));
  return scan;
}

Eigen::Isometry3d TrialWorld::ObjectPose() const {
  return FromBt(object_->getWorldTransform()) * X_BO_;
}
Eigen::Vector3d TrialWorld::ObjectCentre() const {
  return FromBt(object_->getWorldTransform().getOrigin());
}
Eigen::Vector3d TrialWorld::ObjectVelocity() const {
  return FromBt(object_->getLinearVelocity());
}
Eigen::Vector3d TrialWorld::ObjectAngularVelocity() const {
  return FromBt(object_->getAngularVelocity());
}
bool TrialWorld::ObjectFinite() const {
  const btTransform& X = object_->getWorldTransform();
  return FromBt(X.getOrigin()).allFinite() && FromBt(X.getBasis()).allFinite() &&
         ObjectVelocity().allFinite() && ObjectAngularVelocity().allFinite();
}

}  // namespace graspd::sim::detail
