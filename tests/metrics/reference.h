// graspd/tests/metrics/reference.h: grasps with known answers and computations that do not
// share code with server/metrics, for the metrics tests to compare against.
//
//  * EquatorTriple, Tetrahedron, Antipodal: contact sets on a sphere about the origin.
//  * ReferenceWrenches: the primitive wrenches rebuilt from the documented formulas
//    (friction_cone.h, wrench_space.h), not from WrenchSpace.
//  * BruteForceEpsilon: W1's facets found by trying every 6-subset of the points.
//  * QhullMinOffset: qhull with its default options on an explicit point set (for Winf, the
//    full Minkowski sum the library never forms).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "server/metrics/contact.h"

namespace graspd::metrics::testing {

using Points6 = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// Contacts on a sphere of radius r about the origin at the given unit directions, normals
// pointing at the centre.
inline std::vector<Contact> OnSphere(const std::vector<Eigen::Vector3d>& directions,
                                     double r = 1.0) {
  std::vector<Contact> contacts;
  for (const Eigen::Vector3d& d : directions) {
    const Eigen::Vector3d u = d.normalized();
    contacts.push_back({r * u, -u});
  }
  return contacts;
}

// Three contacts 120 degrees apart on the equator (z = 0) of a sphere of radius r.
inline std::vector<Contact> EquatorTriple(double r = 1.0) {
  std::vector<Eigen::Vector3d> d;
  for (int i = 0; i < 3; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 3.0;
    d.emplace_back(std::cos(a), std::sin(a), 0.0);
  }
  return OnSphere(d, r);
}

// Four contacts at the vertices of a regular tetrahedron inscribed in the unit sphere.
inline std::vector<Contact> Tetrahedron() {
  return OnSphere({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}});
}

// Two contacts at the ends of the x axis of the unit sphere.
inline std::vector<Contact> Antipodal() {
  return OnSphere({{1, 0, 0}, {-1, 0, 0}});
}

// Primitive wrenches from the formulas in friction_cone.h and wrench_space.h; mu = 0 gives
// one wrench per contact.
inline Points6 ReferenceWrenches(const std::vector<Contact>& contacts, double mu, int edges,
                                 double rho,
                                 const Eigen::Vector3d& p_OR = Eigen::Vector3d::Zero()) {
  const int m = mu > 0.0 ? edges : 1;
  Points6 w(6, static_cast<Eigen::Index>(contacts.size()) * m);
  Eigen::Index col = 0;
  for (const Contact& c : contacts) {
    const Eigen::Vector3d& n = c.n_O;
    Eigen::Index axis = 0;
    n.cwiseAbs().minCoeff(&axis);  // first minimum on ties, as documented
    const Eigen::Vector3d t1 = n.cross(Eigen::Vector3d::Unit(axis)).normalized();
    const Eigen::Vector3d t2 = n.cross(t1);
    for (int j = 0; j < m; ++j) {
      const double th = 2.0 * std::numbers::pi * j / edges;
      const Eigen::Vector3d f = n + mu * (std::cos(th) * t1 + std::sin(th) * t2);
      w.col(col).head<3>() = f;
      w.col(col).tail<3>() = (c.p_OC - p_OR).cross(f) / rho;
      ++col;
    }
  }
  return w;
}

// max(0, min over facets of the origin's distance inside them) of conv(points), by testing
// every 6-subset: a subset of affine rank 5 whose hyperplane has all points on one side spans
// a facet. Exact up to rounding; O(C(n, 6) n). Returns 0 when no facet exists (flat set).
inline double BruteForceEpsilon(const Points6& points, double side_tolerance = 1e-9) {
  const int n = static_cast<int>(points.cols());
  double best = std::numeric_limits<double>::infinity();
  bool any = false;
  if (n < 7) return 0.0;  // never full-dimensional
  int idx[6];             // the current 6-subset, in lexicographic order
  for (int a = 0; a < 6; ++a)
    idx[a] = a;
  while (true) {
    Eigen::Matrix<double, 5, 6> d;
    for (int r = 0; r < 5; ++r)
      d.row(r) = (points.col(idx[r + 1]) - points.col(idx[0])).transpose();
    const Eigen::FullPivLU<Eigen::Matrix<double, 5, 6>> lu(d);
    if (lu.rank() == 5) {
      const Eigen::Matrix<double, 6, 1> u = lu.kernel().col(0).normalized();
      const double b = u.dot(points.col(idx[0]));
      const Eigen::VectorXd s = points.transpose() * u;
      // A flat set lies on both sides at once; then the origin is never strictly inside.
      if (s.maxCoeff() <= b + side_tolerance) {  // outward normal u, offset b
        best = std::min(best, b);
        any = true;
      }
      if (s.minCoeff() >= b - side_tolerance) {  // outward normal -u, offset -b
        best = std::min(best, -b);
        any = true;
      }
    }
    int p = 5;
    while (p >= 0 && idx[p] == n - 6 + p)
      --p;
    if (p < 0) break;
    ++idx[p];
    for (int q = p + 1; q < 6; ++q)
      idx[q] = idx[q - 1] + 1;
  }
  return any ? std::max(0.0, best) : 0.0;
}

// The explicit Minkowski sum of conv({0} U contact i's wrenches) over contacts, m per contact.
inline Points6 MinkowskiSum(const Points6& wrenches, int per_contact) {
  const int k = static_cast<int>(wrenches.cols()) / per_contact;
  Points6 sum = Points6::Zero(6, 1);
  for (int i = 0; i < k; ++i) {
    Points6 next(6, sum.cols() * (per_contact + 1));
    Eigen::Index col = 0;
    for (Eigen::Index s = 0; s < sum.cols(); ++s) {
      next.col(col++) = sum.col(s);
      for (int j = 0; j < per_contact; ++j)
        next.col(col++) = sum.col(s) + wrenches.col(i * per_contact + j);
    }
    sum = next;
  }
  return sum;
}

// min over facets of -offset (the origin's signed distance inside), and the volume, from
// plain qhull with default options ("qhull FA"); defined in reference_qhull.cpp.
struct QhullReference {
  bool ok = false;
  double min_offset = 0.0;
  double volume = 0.0;
};
QhullReference QhullDefault(const Points6& points);

}  // namespace graspd::metrics::testing
