// graspd/tests/metrics/contact_test.cpp: bad input is a std::invalid_argument whose message
// names the field, from every entry point.
#include "server/metrics/contact.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>

#include "server/metrics/equilibrium_residuals.h"
#include "server/metrics/grasp_matrix.h"
#include "server/metrics/grasp_quality.h"
#include "server/metrics/wrench_space.h"
#include "tests/metrics/reference.h"

namespace graspd::metrics {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

void ExpectInvalid(const std::function<void()>& call, const std::string& field) {
  try {
    call();
    ADD_FAILURE() << "expected std::invalid_argument naming " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

std::vector<Contact> WithNanPosition() {
  auto c = testing::EquatorTriple();
  c[1].p_OC.y() = kNan;
  return c;
}

// A NaN position is named down to its component, by every metric.
TEST(ContactValidation, NanPositionNamesTheField) {
  const auto bad = WithNanPosition();
  const std::string field = "contacts[1].p_OC.y";
  ExpectInvalid([&] { ValidateContacts(bad); }, field);
  ExpectInvalid([&] { WrenchSpace().Assign(bad, {}, {}); }, field);
  ExpectInvalid([&] { EqualForceResiduals(bad); }, field);
  ExpectInvalid([&] { GraspMatrixSingularValues(bad); }, field);
  ExpectInvalid([&] { GraspMatrix(bad); }, field);
  GraspQualityWorkspace workspace;
  ExpectInvalid([&] { EvaluateGraspQuality(bad, {}, workspace); }, field);
}

// NaN and infinite normals, and normals that are not unit.
TEST(ContactValidation, BadNormalsNameTheField) {
  auto c = testing::EquatorTriple();
  c[2].n_O.z() = kNan;
  ExpectInvalid([&] { ValidateContacts(c); }, "contacts[2].n_O.z");
  c[2].n_O = Eigen::Vector3d(std::numeric_limits<double>::infinity(), 0, 0);
  ExpectInvalid([&] { ValidateContacts(c); }, "contacts[2].n_O.x");
  c[2].n_O = Eigen::Vector3d(0, 0, 2);
  ExpectInvalid([&] { ValidateContacts(c); }, "contacts[2].n_O norm");
}

// Friction, torque reference and forces.
TEST(ContactValidation, BadParametersNameTheField) {
  const auto c = testing::EquatorTriple();
  ExpectInvalid([&] { WrenchSpace().Assign(c, {kNan, 8}, {}); }, "friction.mu");
  ExpectInvalid([&] { WrenchSpace().Assign(c, {-0.1, 8}, {}); }, "friction.mu");
  ExpectInvalid([&] { WrenchSpace().Assign(c, {0.5, 2}, {}); }, "friction.edges");
  ExpectInvalid(
      [&] {
        WrenchSpace().Assign(c, {0.5, 8}, {{kNan, 0, 0}, std::nullopt});
      },
      "torque.p_OR.x");
  ExpectInvalid(
      [&] {
        WrenchSpace().Assign(c, {0.5, 8}, {Eigen::Vector3d::Zero(), 0.0});
      },
      "torque.length_m");
  ExpectInvalid(
      [&] {
        WrenchSpace().Assign(c, {0.5, 8}, {Eigen::Vector3d::Zero(), kNan});
      },
      "torque.length_m");
  const std::vector<double> nan_force = {1.0, kNan, 1.0};
  ExpectInvalid([&] { WeightedForceResiduals(c, nan_force); }, "forces_n[1]");
  const std::vector<double> negative = {1.0, 1.0, -1.0};
  ExpectInvalid([&] { WeightedForceResiduals(c, negative); }, "forces_n[2]");
  const std::vector<double> short_forces = {1.0};
  ExpectInvalid([&] { WeightedForceResiduals(c, short_forces); }, "forces_n.size()");
  ExpectInvalid([&] { SymmetricNormalsResidual({kNan, 0, 1}, {0, 0, 1}, {0, 0, 1}); }, "n1.x");
}

// The contact count is bounded so hull costs stay bounded.
TEST(ContactValidation, TooManyContactsAreRefused) {
  const std::vector<Contact> many(kMaxContacts + 1);
  ExpectInvalid([&] { ValidateContacts(many); }, "contacts.size()");
}

}  // namespace
}  // namespace graspd::metrics
