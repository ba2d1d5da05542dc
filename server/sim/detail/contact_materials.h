// graspd/server/sim/detail/contact_materials.h: the friction values each body carries so that
// the coefficients Bullet combines for a hand-object contact are the ones trial.h documents.
//
// Internal to server/sim. Bullet combines a pair's values when it creates a contact point
// (btManifoldResult, the default gCalculateCombined*Callback functions):
//   friction   mu_AB = mu_A mu_B                     (clamped to 10)
//   spinning   s_AB  = s_A mu_B + s_B mu_A           (clamped to 10; a length: the torsional
//                                                     limit is s_AB f_n)
// The trial wants mu = hand_friction * object_friction and a torsional limit of
// mu * torsional_friction_m * f_n (trial.h: soft-finger pads). A hand link carrying
// s = hand_friction * torsional_friction_m and an object carrying s = 0 give exactly
// s_AB = hand_friction * torsional_friction_m * object_friction.
// Bug fixed here: the object used to carry s = object_friction, as if Bullet multiplied the two
// spinning values; with the sum of cross products above that made s_AB = mu_o (r_t + mu_h),
// 0.50 m instead of 1.5 mm with the defaults, so that no contact could ever spin
// (tests/sim/contact_materials_test.cpp reads the combined values off Bullet).
// Bullet clamps both combinations at 10 separately, so with hand_friction * object_friction
// above 10 (no real material pair) mu is 10 while the lever stays the unclamped product.
#pragma once

namespace graspd::sim::detail {

struct ContactMaterial {
  double friction = 0.0;           // Coulomb coefficient (Bullet multiplies the pair's)
  double spinning_friction = 0.0;  // Bullet's spinning friction, see above
};

inline ContactMaterial HandLinkMaterial(double hand_friction, double torsional_friction_m) {
  return {hand_friction, hand_friction * torsional_friction_m};
}

inline ContactMaterial ObjectMaterial(double object_friction) {
  return {object_friction, 0.0};
}

}  // namespace graspd::sim::detail
