// graspd/server/hand/alignment.cpp: eq. 58 and the least-squares finish.
#include "server/hand/alignment.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>

#include "server/cga/circle.h"
#include "server/cga/line.h"
#include "server/common/check.h"

namespace graspd::hand {
namespace {

using cga::Motor;

bool Degenerate(const std::array<Eigen::Vector3d, 3>& p, double ratio) {
  const double longest =
      std::fmax((p[1] - p[0]).squaredNorm(),
                std::fmax((p[2] - p[1]).squaredNorm(), (p[0] - p[2]).squaredNorm()));
  GRASPD_CHECK_ARG(longest > 0.0, "alignment: the three points of a triangle coincide");
  const double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
  return area <= ratio * longest;
}

struct CircleFrame {
  Eigen::Vector3d centre, normal;
};

// The circle through the three points (eq. 10), its centre and its oriented normal
// (along (b - a) x (c - a), which cga::Circle::Normal documents).
CircleFrame CircleOf(const std::array<Eigen::Vector3d, 3>& p) {
  const cga::Circle z =
      cga::Circle::Through(cga::Point::FromEuclidean(p[0]), cga::Point::FromEuclidean(p[1]),
                           cga::Point::FromEuclidean(p[2]));
  return {z.Center(), z.Normal()};
}

// Eq. 58: M3 M2 M1.
Motor Eq58(const std::array<Eigen::Vector3d, 3>& x, const std::array<Eigen::Vector3d, 3>& p) {
  const CircleFrame hand = CircleOf(x);
  const CircleFrame object = CircleOf(p);
  // M1: centre onto centre.
  const Motor m1 = Motor::Translation(object.centre - hand.centre);
  // M2: the hand's plane onto the object's, about a line through the object circle's centre.
  const Eigen::Vector3d axis = hand.normal.cross(object.normal);
  const double sin_angle = axis.norm(), cos_angle = hand.normal.dot(object.normal);
  Motor m2;
  if (sin_angle > 1e-15) {
    m2 = Motor::Rotation(cga::Line::Through(object.centre, axis), std::atan2(sin_angle, cos_angle));
  } else if (cos_angle < 0.0) {
    // Opposite normals: a half turn about any line of the plane through the centre.
    const Eigen::Vector3d in_plane =
        m1(cga::Point::FromEuclidean(x[2])).Euclidean() - object.centre;
    m2 = Motor::Rotation(cga::Line::Through(object.centre, in_plane), M_PI);
  }
  // M3: about the circle's axis, X3 onto the ray from the centre to P3.
  const Motor m21 = m2 * m1;
  const Eigen::Vector3d a = m21(cga::Point::FromEuclidean(x[2])).Euclidean() - object.centre;
  const Eigen::Vector3d b = p[2] - object.centre;
  const double turn = std::atan2(object.normal.dot(a.cross(b)), a.dot(b));
  const Motor m3 = Motor::Rotation(cga::Line::Through(object.centre, object.normal), turn);
  return m3 * m21;
}

std::array<double, 3> Residuals(const Motor& m, const std::array<Eigen::Vector3d, 3>& x,
                                const std::array<Eigen::Vector3d, 3>& p) {
  std::array<double, 3> r;
  for (int k = 0; k < 3; ++k)
    r[k] = (m(cga::Point::FromEuclidean(x[k])).Euclidean() - p[k]).norm();
  return r;
}

}  // namespace

Motor LeastSquaresRigidFit(const Eigen::Vector3d* x, const Eigen::Vector3d* y, int count) {
  GRASPD_CHECK_ARG(count >= 1, "least-squares fit: needs at least one pair of points");
  Eigen::Vector3d x_mean = Eigen::Vector3d::Zero(), y_mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < count; ++i) {
    GRASPD_CHECK_ARG(x[i].allFinite() && y[i].allFinite(),
                     "least-squares fit: point " + std::to_string(i) + " is not finite");
    x_mean += x[i];
    y_mean += y[i];
  }
  x_mean /= count;
  y_mean /= count;
  // Horn (1987): the rotation maximising sum (y_i - y_mean) . R (x_i - x_mean) is the unit
  // quaternion of the largest eigenvalue of the symmetric 4 x 4 matrix built from
  // S = sum (x_i - x_mean)(y_i - y_mean)^T.
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  for (int i = 0; i < count; ++i)
    s += (x[i] - x_mean) * (y[i] - y_mean).transpose();
  Eigen::Matrix4d n;
  n << s(0, 0) + s(1, 1) + s(2, 2), s(1, 2) - s(2, 1), s(2, 0) - s(0, 2), s(0, 1) - s(1, 0),  //
      s(1, 2) - s(2, 1), s(0, 0) - s(1, 1) - s(2, 2), s(0, 1) + s(1, 0), s(2, 0) + s(0, 2),   //
      s(2, 0) - s(0, 2), s(0, 1) + s(1, 0), -s(0, 0) + s(1, 1) - s(2, 2), s(1, 2) + s(2, 1),  //
      s(0, 1) - s(1, 0), s(2, 0) + s(0, 2), s(1, 2) + s(2, 1), -s(0, 0) - s(1, 1) + s(2, 2);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eigen(n);
  const Eigen::Vector4d q = eigen.eigenvectors().col(3);  // eigenvalues ascend
  const Eigen::Matrix3d r =
      Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized().toRotationMatrix();
  return Motor::FromRotationTranslation(r, y_mean - r * x_mean);
}

HandObjectAlignment AlignHandToContacts(const std::array<Eigen::Vector3d, 3>& fingertips_H,
                                        const std::array<Eigen::Vector3d, 3>& contacts_O,
                                        const AlignmentOptions& options) {
  for (int k = 0; k < 3; ++k) {
    GRASPD_CHECK_ARG(
        fingertips_H[k].allFinite() && contacts_O[k].allFinite(),
        "alignment: fingertip and contact " + std::to_string(k + 1) + " must be finite");
  }
  const bool degenerate_hand = Degenerate(fingertips_H, options.degenerate_area_ratio);
  const bool degenerate_object = Degenerate(contacts_O, options.degenerate_area_ratio);
  HandObjectAlignment out;
  out.used_eq58 = !degenerate_hand && !degenerate_object;
  if (out.used_eq58) {
    out.M_OH_eq58 = Eq58(fingertips_H, contacts_O).Normalized();
    out.eq58_residual_m = Residuals(out.M_OH_eq58, fingertips_H, contacts_O);
  }
  out.M_OH = out.M_OH_eq58;
  if (options.least_squares_refinement || !out.used_eq58) {
    std::array<Eigen::Vector3d, 3> moved;
    for (int k = 0; k < 3; ++k) {
      moved[k] = out.M_OH_eq58(cga::Point::FromEuclidean(fingertips_H[k])).Euclidean();
    }
    out.M_OH =
        (LeastSquaresRigidFit(moved.data(), contacts_O.data(), 3) * out.M_OH_eq58).Normalized();
  }
  out.residual_m = Residuals(out.M_OH, fingertips_H, contacts_O);
  out.rms_residual_m =
      std::sqrt((out.residual_m[0] * out.residual_m[0] + out.residual_m[1] * out.residual_m[1] +
                 out.residual_m[2] * out.residual_m[2]) /
                3.0);
  if (!out.used_eq58) {
    out.M_OH_eq58 = out.M_OH;
    out.eq58_residual_m = out.residual_m;
  }
  return out;
}

HandObjectAlignment AlignHandToContacts(const HandKinematics& kinematics,
                                        const std::array<Eigen::Vector3d, 3>& contacts_O,
                                        const AlignmentOptions& options) {
  return AlignHandToContacts(
      {kinematics.fingers[0].fingertip.Euclidean(), kinematics.fingers[1].fingertip.Euclidean(),
       kinematics.fingers[2].fingertip.Euclidean()},
      contacts_O, options);
}

}  // namespace graspd::hand
