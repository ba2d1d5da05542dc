// graspd/server/metrics/gws_volume.h: the volume of the grasp wrench space.
//
// Math. The grasp wrench space (GWS) is W1 = conv(U_i {w_ij}) (wrench_space.h, epsilon.h);
// its 6-volume measures how much of wrench space the grasp can resist at unit total normal
// force, in every direction at once (Miller and Allen's volume quality). It is 0 when the
// primitive wrenches have affine rank below 6 (e.g. fewer than 2 contacts, antipodal pairs).
// Computed by qhull (ConvexHull6: "Q0 FA", verified, with the fallbacks of convex_hull.h).
//
// Units: (normal force)^6, torques divided by rho (torque_reference.h), so it depends on rho
// as rho^-3. Thread-safe given one ConvexHull6 per thread.
#pragma once

#include "server/metrics/convex_hull.h"
#include "server/metrics/wrench_space.h"

namespace graspd::metrics {

// @throws std::runtime_error if qhull fails.
double GraspWrenchSpaceVolume(const WrenchSpace& wrenches, ConvexHull6& hull);
double GraspWrenchSpaceVolume(const WrenchSpace& wrenches);

}  // namespace graspd::metrics
