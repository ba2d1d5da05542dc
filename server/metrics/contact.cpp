// graspd/server/metrics/contact.cpp: contact validation.
#include "server/metrics/contact.h"

#include <cmath>
#include <string>

#include "server/metrics/detail/validation.h"

namespace graspd::metrics {

void ValidateContacts(std::span<const Contact> contacts) {
  const auto count = static_cast<double>(contacts.size());
  detail::CheckValue(contacts.size() <= static_cast<std::size_t>(kMaxContacts), count,
                     "contacts.size()", "at most 64 contacts per grasp");
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    const double norm = c.n_O.norm();
    const bool unit = std::abs(norm - 1.0) <= kUnitNormalTolerance;
    if (c.p_OC.allFinite() && c.n_O.allFinite() && unit) continue;
    // Only a bad contact pays for building its name (valid input does not allocate).
    const std::string name = "contacts[" + std::to_string(i) + "]";
    detail::CheckFinite(c.p_OC, name + ".p_OC", "contact positions");
    detail::CheckFinite(c.n_O, name + ".n_O", "contact normals");
    detail::CheckValue(unit, norm, name + ".n_O norm",
                       "contact normals must be unit vectors (within 1e-6)");
  }
}

}  // namespace graspd::metrics
