// graspd/tests/metrics/grasp_matrix_test.cpp: the grasp matrix and its singular-value
// measures against closed forms.
#include "server/metrics/grasp_matrix.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "tests/metrics/reference.h"

namespace graspd::metrics {
namespace {

using testing::EquatorTriple;

constexpr double kTolerance = 1e-12;  // 6x6 symmetric eigenvalues of O(1) entries

// G f is the net wrench [sum f_i; sum r_i x f_i / rho].
TEST(GraspMatrix, MapsContactForcesToTheNetWrench) {
  const auto contacts = testing::OnSphere({{1, 0, 0}, {0, 1, 1}, {-1, -1, 0}}, 2.0);
  const TorqueReference torque{{0.1, 0.2, 0.3}, 0.5};
  const auto g = GraspMatrix(contacts, torque);
  ASSERT_EQ(g.rows(), 6);
  ASSERT_EQ(g.cols(), 9);
  Eigen::VectorXd f(9);
  f << 1, 2, 3, -1, 0.5, 2, 0, 1, -2;
  Eigen::Matrix<double, 6, 1> expected = Eigen::Matrix<double, 6, 1>::Zero();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d fi = f.segment<3>(3 * i);
    expected.head<3>() += fi;
    expected.tail<3>() += (contacts[i].p_OC - torque.p_OR).cross(fi) / 0.5;
  }
  EXPECT_TRUE((g * f).isApprox(expected, 1e-14));
}

// Three contacts 120 degrees apart on a circle of radius r, torques about its centre divided
// by rho: G G^T = diag(3, 3, 3, 1.5 s^2, 1.5 s^2, 3 s^2) with s = r / rho (sum p p^T =
// 1.5 r^2 (x x^T + y y^T)). With rho = r: sigma_min = sqrt(1.5), sigma_max = sqrt(3), isotropy
// 1/sqrt(2).
TEST(GraspMatrix, SymmetricTripleHasClosedFormSingularValues) {
  const auto unit = GraspMatrixSingularValues(EquatorTriple(0.05));  // rho defaults to r
  EXPECT_NEAR(unit.sigma_min, std::sqrt(1.5), kTolerance);
  EXPECT_NEAR(unit.sigma_max, std::sqrt(3.0), kTolerance);
  EXPECT_NEAR(unit.isotropy, std::sqrt(0.5), kTolerance);
  // rho = 2 r: s = 1/2, eigenvalues 3 and 0.375, 0.375, 0.75.
  const auto half = GraspMatrixSingularValues(EquatorTriple(0.05), {Eigen::Vector3d::Zero(), 0.1});
  EXPECT_NEAR(half.sigma_min, std::sqrt(0.375), kTolerance);
  EXPECT_NEAR(half.sigma_max, std::sqrt(3.0), kTolerance);
  EXPECT_NEAR(half.isotropy, std::sqrt(0.125), kTolerance);
}

// Two contacts never resist torque about their common line: sigma_min = 0. One contact: rank 3.
TEST(GraspMatrix, FewContactsHaveZeroSigmaMin) {
  EXPECT_NEAR(GraspMatrixSingularValues(testing::Antipodal()).sigma_min, 0.0, 1e-7);
  const auto one = GraspMatrixSingularValues(testing::OnSphere({{0, 0, 1}}));
  EXPECT_EQ(one.sigma_min, 0.0);
  EXPECT_EQ(one.isotropy, 0.0);
  const auto none = GraspMatrixSingularValues({});
  EXPECT_EQ(none.sigma_max, 0.0);
  EXPECT_EQ(none.isotropy, 0.0);
}

// The singular values do not depend on the frame of the object (a rigid motion of contacts
// and reference together).
TEST(GraspMatrix, SingularValuesAreFrameInvariant) {
  const auto contacts = testing::Tetrahedron();
  const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d shift(0.3, -0.2, 0.5);
  std::vector<Contact> moved;
  for (const Contact& c : contacts)
    moved.push_back({rot * c.p_OC + shift, rot * c.n_O});
  const auto a = GraspMatrixSingularValues(contacts);
  const auto b = GraspMatrixSingularValues(moved, {shift, std::nullopt});
  EXPECT_NEAR(a.sigma_min, b.sigma_min, kTolerance);
  EXPECT_NEAR(a.sigma_max, b.sigma_max, kTolerance);
}

}  // namespace
}  // namespace graspd::metrics
