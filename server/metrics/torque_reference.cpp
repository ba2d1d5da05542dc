// graspd/server/metrics/torque_reference.cpp: the torque reference point and length.
#include "server/metrics/torque_reference.h"

#include <algorithm>
#include <cmath>

#include "server/metrics/detail/validation.h"

namespace graspd::metrics {

void ValidateTorqueReference(const TorqueReference& torque) {
  if (!torque.p_OR.allFinite()) {
    detail::CheckFinite(torque.p_OR, "torque.p_OR", "the torque reference point");
  }
  if (torque.length_m) {
    const double rho = *torque.length_m;
    detail::CheckValue(std::isfinite(rho) && rho > 0.0, rho, "torque.length_m",
                       "the torque length must be finite and positive");
  }
}

double ResolveTorqueLength(std::span<const Contact> contacts, const TorqueReference& torque) {
  if (torque.length_m) return *torque.length_m;
  double rho = 0.0;
  for (const Contact& c : contacts)
    rho = std::max(rho, (c.p_OC - torque.p_OR).norm());
  return rho > 0.0 ? rho : 1.0;
}

}  // namespace graspd::metrics
