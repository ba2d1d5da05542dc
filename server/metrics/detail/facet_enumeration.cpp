// graspd/server/metrics/detail/facet_enumeration.cpp: epsilon by enumerating candidate facet
// normals from the per-contact structure of the wrench sets (math in epsilon.h).
//
// Both searches walk the contacts in order, keeping an orthonormal basis of the orthogonal
// complement of the directions chosen so far (ComplementStack). The last choice of a
// candidate (the one that reaches 5 directions) is not pushed: its normal is computed inside
// that complement (a 2-D perpendicular, a 3-D cross product or a 4-D triple product), so most
// candidates cost a few dot products plus the support function.
#include "server/metrics/detail/facet_enumeration.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "server/common/check.h"

namespace graspd::metrics::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A direction whose residual after projection is below this fraction of its length counts as
// dependent, so the choice is not a basis and is skipped. Exact dependence shows as ~1e-16;
// skipping a merely ill-conditioned choice can only lose a candidate, never give a value
// below epsilon (h(u) >= epsilon for every unit u).
constexpr double kDependence = 1e-10;

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// The span of up to 5 chosen directions in R^6, kept as a stack of orthonormal bases of its
// orthogonal complement: c_[q] holds 6 - q unit columns (the rest zero) orthogonal to the
// first q directions pushed. Pushing d takes its coordinates y in the current complement
// (d's part orthogonal to the span, exactly) and applies the Householder reflection that sends
// y to the last complement axis, so the other columns stay orthonormal and orthogonal to d:
// about 100 fixed-size flops and one square root, backward stable; popping is free.
class ComplementStack {
 public:
  ComplementStack() { c_[0].setIdentity(); }

  int size() const { return size_; }
  const Matrix6d& complement() const { return c_[size_]; }

  // False, and no change, if d is dependent on the span (see kDependence).
  bool Push(const Vector6d& d) {
    GRASPD_DEBUG_ASSERT(size_ < 5);
    const int dim = 6 - size_;
    const Matrix6d& c = c_[size_];
    const Vector6d y = c.transpose() * d;  // zero beyond dim
    const double y2 = y.squaredNorm();
    if (!(y2 > kDependence * kDependence * d.squaredNorm())) return false;
    Vector6d w = y / std::sqrt(y2);
    w[dim - 1] += w[dim - 1] >= 0.0 ? 1.0 : -1.0;  // |w|^2 >= 2: no cancellation
    Matrix6d& next = c_[size_ + 1];
    next = c - (2.0 / w.squaredNorm()) * (c * w) * w.transpose();
    next.col(dim - 1).setZero();  // that column is now +-d's direction
    ++size_;
    return true;
  }
  void Pop(int count) { size_ -= count; }

  // Pushes all directions or none.
  bool PushAll(std::initializer_list<Vector6d> directions) {
    int pushed = 0;
    for (const Vector6d& d : directions) {
      if (!Push(d)) {
        Pop(pushed);
        return false;
      }
      ++pushed;
    }
    return true;
  }

 private:
  std::array<Matrix6d, 6> c_;
  int size_ = 0;
};

// The unit normal orthogonal to the basis and to `directions` (as many as the complement's
// dimension minus one), from the complement c; false if they are dependent in it.
bool CompletingNormal(const Matrix6d& c, std::initializer_list<Vector6d> directions, Vector6d& u) {
  const int need = static_cast<int>(directions.size());
  const Vector6d* d = directions.begin();
  double scale = 1.0;  // product of the directions' lengths, for the dependence test
  for (int l = 0; l < need; ++l)
    scale *= d[l].norm();
  if (need == 1) {
    const Eigen::Vector2d y = c.leftCols<2>().transpose() * d[0];
    u = c.col(0) * (-y[1]) + c.col(1) * y[0];
  } else if (need == 2) {
    const Eigen::Vector3d y0 = c.leftCols<3>().transpose() * d[0];
    const Eigen::Vector3d y1 = c.leftCols<3>().transpose() * d[1];
    u = c.leftCols<3>() * y0.cross(y1);
  } else {
    Eigen::Matrix<double, 4, 3> y;
    for (int l = 0; l < 3; ++l)
      y.col(l) = c.leftCols<4>().transpose() * d[l];
    // z_r = (-1)^r det(y without row r): orthogonal to the three columns of y.
    Eigen::Vector4d z;
    for (int r = 0; r < 4; ++r) {
      Eigen::Matrix3d minor;
      for (int row = 0, out = 0; row < 4; ++row) {
        if (row != r) minor.row(out++) = y.row(row);
      }
      z[r] = (r % 2 == 0 ? 1.0 : -1.0) * minor.determinant();
    }
    u = c.leftCols<4>() * z;
  }
  const double norm = u.norm();
  if (!(norm > kDependence * scale)) return false;
  u /= norm;
  return true;
}

// W1: hyperplanes through 6 affinely independent points chosen per contact as nothing, a
// polygon vertex, a polygon edge or the polygon's plane.
class UnionSearch {
 public:
  explicit UnionSearch(const WrenchSpace& ws) : ws_(ws), k_(ws.num_contacts()) {}

  double Run() {
    Visit(0, 0);
    return best_;
  }

 private:
  struct Node {
    int i;
    int used;
  };

  // A choice of contact i: its first point and the directions within its face. Recurses, or
  // evaluates the candidate when the choice brings the points to 6.
  void Offer(Node& node, int points, const Vector6d& point,
             std::initializer_list<Vector6d> directions) {
    if (node.used + points == 6) {
      const Matrix6d& complement = basis_.complement();
      const Vector6d offset = point - anchor_;  // used >= 1 here, so the anchor is set
      Vector6d u;
      bool ok = false;
      if (points == 1) ok = CompletingNormal(complement, {offset}, u);
      if (points == 2) ok = CompletingNormal(complement, {offset, directions.begin()[0]}, u);
      if (points == 3) {
        ok =
            CompletingNormal(complement, {offset, directions.begin()[0], directions.begin()[1]}, u);
      }
      if (ok) Evaluate(u);
      return;
    }
    if (node.used == 0) {  // the first point anchors the affine span
      if (!basis_.PushAll(directions)) return;
      anchor_ = point;
      Visit(node.i + 1, points);
      basis_.Pop(static_cast<int>(directions.size()));
      return;
    }
    if (!basis_.Push(point - anchor_)) return;
    if (basis_.PushAll(directions)) {
      Visit(node.i + 1, node.used + points);
      basis_.Pop(static_cast<int>(directions.size()));
    }
    basis_.Pop(1);
  }

  void Visit(int i, int used) {
    if (i == k_) return;
    // A choice of s points is worth trying only if the contacts after i can supply the rest.
    const int need = 6 - used, later = 3 * (k_ - i - 1);
    auto fits = [&](int s) { return s <= need && need - s <= later; };
    Node node{i, used};
    const int m = ws_.points_of(i), first = ws_.first_of(i);
    if (fits(0)) Visit(i + 1, used);  // contact i not on the facet
    if (fits(1)) {
      for (int j = 0; j < m; ++j)
        Offer(node, 1, ws_.wrench(first + j), {});  // a vertex
    }
    if (m < 3) return;
    if (fits(2)) {
      for (int j = 0; j < m; ++j) {  // an edge of the polygon
        const Vector6d a = ws_.wrench(first + j);
        Offer(node, 2, a, {ws_.wrench(first + (j + 1) % m) - a});
      }
    }
    if (fits(3)) Offer(node, 3, ws_.centre(i), {ws_.axis1(i), ws_.axis2(i)});  // the plane
  }

  void Evaluate(const Vector6d& u) {
    const auto w = ws_.wrenches();
    double hi = -kInf, lo = kInf;
    for (Eigen::Index c = 0; c < w.cols(); ++c) {
      const double s = u.dot(w.col(c));
      hi = std::max(hi, s);
      lo = std::min(lo, s);
      if (hi >= best_ && -lo >= best_) return;  // neither side can beat the best
    }
    best_ = std::min(best_, std::min(hi, -lo));
  }

  const WrenchSpace& ws_;
  const int k_;
  ComplementStack basis_;
  Vector6d anchor_ = Vector6d::Zero();
  double best_ = kInf;
};

// Winf: normals orthogonal to 5 independent directions chosen per contact from the faces of
// the pyramid P_i = conv({0} U polygon_i).
class MinkowskiSearch {
 public:
  explicit MinkowskiSearch(const WrenchSpace& ws) : ws_(ws), k_(ws.num_contacts()) {}

  double Run() {
    Visit(0);
    return best_;
  }

 private:
  struct Node {
    int i;
    int q;
  };

  void Offer(Node& node, std::initializer_list<Vector6d> directions) {
    const int s = static_cast<int>(directions.size());
    if (node.q + s == 5) {
      Vector6d u;
      if (CompletingNormal(basis_.complement(), directions, u)) Evaluate(u);
      return;
    }
    if (!basis_.PushAll(directions)) return;
    Visit(node.i + 1);
    basis_.Pop(s);
  }

  void Visit(int i) {
    if (i == k_) return;
    const int q = basis_.size();
    const int need = 5 - q, later = 3 * (k_ - i - 1);
    auto fits = [&](int s) { return s <= need && need - s <= later; };
    Node node{i, q};
    const int m = ws_.points_of(i), first = ws_.first_of(i);
    if (fits(0)) Visit(i + 1);  // a vertex of P_i: no direction
    if (fits(1)) {
      for (int j = 0; j < m; ++j)
        Offer(node, {ws_.wrench(first + j)});  // edges from apex 0
      if (m >= 3) {
        for (int j = 0; j < m; ++j) {  // edges of the base polygon
          Offer(node, {ws_.wrench(first + (j + 1) % m) - ws_.wrench(first + j)});
        }
      }
    }
    if (m < 3) return;
    if (fits(2)) {
      for (int j = 0; j < m; ++j) {  // lateral triangles
        Offer(node, {ws_.wrench(first + j), ws_.wrench(first + (j + 1) % m)});
      }
      Offer(node, {ws_.axis1(i), ws_.axis2(i)});  // the base
    }
    if (fits(3)) Offer(node, {ws_.centre(i), ws_.axis1(i), ws_.axis2(i)});  // all of P_i
  }

  void Evaluate(const Vector6d& u) {
    double plus = 0.0, minus = 0.0;  // h(u), h(-u)
    for (int i = 0; i < k_; ++i) {
      double hi = 0.0, lo = 0.0;  // 0 is in every P_i
      const int first = ws_.first_of(i), end = first + ws_.points_of(i);
      for (int c = first; c < end; ++c) {
        const double s = u.dot(ws_.wrench(c));
        hi = std::max(hi, s);
        lo = std::min(lo, s);
      }
      plus += hi;
      minus -= lo;
      if (plus >= best_ && minus >= best_) return;
    }
    best_ = std::min(best_, std::min(plus, minus));
  }

  const WrenchSpace& ws_;
  const int k_;
  ComplementStack basis_;
  double best_ = kInf;
};

// Coefficient of x^degree in prod_i p_i(x), p_i given by its coefficients per contact.
template <typename Coefficients>
double ProductCoefficient(const WrenchSpace& ws, int degree, Coefficients coefficients) {
  std::array<double, 7> poly{};
  poly[0] = 1.0;
  for (int i = 0; i < ws.num_contacts(); ++i) {
    const std::array<double, 4> p = coefficients(ws.points_of(i));
    std::array<double, 7> next{};
    for (int a = 0; a <= degree; ++a) {
      for (int b = 0; b < 4 && a + b <= degree; ++b)
        next[a + b] += poly[a] * p[b];
    }
    poly = next;
  }
  return poly[degree];
}

}  // namespace

double MinSupportOverUnionFacets(const WrenchSpace& wrenches) {
  return UnionSearch(wrenches).Run();
}

double MinSupportOverMinkowskiFacets(const WrenchSpace& wrenches) {
  return MinkowskiSearch(wrenches).Run();
}

double UnionCandidateCount(const WrenchSpace& wrenches) {
  return ProductCoefficient(wrenches, 6, [](int m) {
    const double mm = m;
    return m < 3 ? std::array<double, 4>{1.0, mm, 0.0, 0.0}
                 : std::array<double, 4>{1.0, mm, mm, 1.0};
  });
}

double MinkowskiCandidateCount(const WrenchSpace& wrenches) {
  return ProductCoefficient(wrenches, 5, [](int m) {
    const double mm = m;
    return m < 3 ? std::array<double, 4>{1.0, mm, 0.0, 0.0}
                 : std::array<double, 4>{1.0, 2.0 * mm, mm + 1.0, 1.0};
  });
}

}  // namespace graspd::metrics::detail
