// graspd/server/common/frames.h: the frame letters and unit rules every part of graspd uses.
//
// There is no code here on purpose: this header is the one place the conventions are written,
// and every header that names a pose refers to it.
//
// Units: SI everywhere, inside and on the wire: metres, radians, kilograms, seconds, newtons.
// Degrees appear only in helper names that end in _deg and in the paper's quotations.
//
// Frame letters (Drake's monogram notation):
//   W   world (for the hand model: the palm frame of the BH8 manual, see server/hand/)
//   O   object             H   palm (hand base)       Fk  finger k (k = 1, 2, 3)
//   T   fingertip          C   camera (Cl, Cr left/right)                G   grasp
// Names:
//   X_AB   pose of frame B in frame A (maps B coordinates to A coordinates):
//          X_WO = X_WH * X_HO.
//   M_AB   the same pose as a CGA motor: M_AB(x_B) = x_A, and M_AC = M_AB * M_BC.
//   p_AoQ_A  position of point Q from A's origin, expressed in A; written p_AQ where the
//          origin is obvious.
//
// Rotations are right-handed; a positive angle about an axis turns counter-clockwise when the
// axis points at the viewer.
#pragma once
