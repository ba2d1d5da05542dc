// graspd/server/hand/target_pose.cpp: the exact inverse and the paper's eqs. 52-57.
#include "server/hand/target_pose.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "server/common/check.h"
#include "server/hand/detail/sincos.h"

namespace graspd::hand {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;
// Two spreads closer than this give fingertips 2e-13 m apart: the same spread.
constexpr double kSameSpreadRad = 1e-12;
constexpr int kMaxNewtonSteps = 60;

// The coupled fingertip curve of the header comment, over the proximal range that keeps both
// joints within their limits.
struct Curve {
  double a1, a2, a3, d3, phi2, phi3;
  double k;       // d(absolute distal angle) / d(proximal) = 1 + coupling ratio = 4/3
  double lo, hi;  // proximal range
  // The fingertip seen from J2 (the point (A1, 0) of the plane): the distal link and D3 are
  // ell = |(A3, D3)| long at delta = atan2(D3, A3) beyond the link, so
  //   |tip - J2|^2 = A2^2 + ell^2 + 2 A2 ell cos(c t + Phi3 + delta),  c = k - 1,
  // which falls monotonically with t over the BH8's range and gives the first guess.
  double ell, delta;
};

Curve CurveOf(const BarrettHandModel& model) {
  const KinematicParameters& p = model.kinematics();
  const JointLimits& l = model.limits();
  const double c = model.drivetrain().CouplingRatio();
  Curve curve{p.a1,
              p.a2,
              p.a3,
              p.d3,
              p.phi2,
              p.phi3,
              1.0 + c,
              l.proximal_lower,
              l.proximal_upper,
              std::hypot(p.a3, p.d3),
              std::atan2(p.d3, p.a3)};
  curve.lo = std::max(curve.lo, l.distal_lower / c);
  curve.hi = std::max(curve.lo, std::min(curve.hi, l.distal_upper / c));
  return curve;
}

struct CurvePoint {
  double r, h, dr, dh, ddr, ddh;
};

// r, h and their first two derivatives from cos/sin of t + Phi2 and of k t + Phi2 + Phi3.
inline CurvePoint EvalFromTrig(const Curve& c, double c2, double s2, double c3, double s3) {
  const double p = c.a3 * c3 - c.d3 * s3;  // the distal link's radial part
  const double q = c.a3 * s3 + c.d3 * c3;  // and its height
  return {c.a1 + c.a2 * c2 + p,       c.a2 * s2 + q,
          -c.a2 * s2 - c.k * q,       c.a2 * c2 + c.k * p,
          -c.a2 * c2 - c.k * c.k * p, -c.a2 * s2 - c.k * c.k * q};
}

inline CurvePoint Eval(const Curve& c, double t) {
  const double angles[2] = {t + c.phi2, c.k * t + c.phi2 + c.phi3};
  double sines[2], cosines[2];
  detail::SinCos(angles, sines, cosines);
  return EvalFromTrig(c, cosines[0], sines[0], cosines[1], sines[1]);
}

// Walks the grid t_i = lo + i (hi - lo) / n with cos/sin advanced by rotation (no trig per
// sample; the drift over 64 steps is ~1e-14, harmless for bracketing) and calls
// visit(i, t_i, point).
template <typename Visit>
void WalkGrid(const Curve& c, int n, Visit&& visit) {
  const double step = (c.hi - c.lo) / n;
  const double cs = std::cos(step), ss = std::sin(step);
  const double ck = std::cos(c.k * step), sk = std::sin(c.k * step);
  double c2 = std::cos(c.lo + c.phi2), s2 = std::sin(c.lo + c.phi2);
  double c3 = std::cos(c.k * c.lo + c.phi2 + c.phi3), s3 = std::sin(c.k * c.lo + c.phi2 + c.phi3);
  for (int i = 0; i <= n; ++i) {
    visit(i, i == n ? c.hi : c.lo + i * step, EvalFromTrig(c, c2, s2, c3, s3));
    const double c2n = c2 * cs - s2 * ss, s2n = s2 * cs + c2 * ss;
    const double c3n = c3 * ck - s3 * sk, s3n = s3 * ck + c3 * sk;
    c2 = c2n, s2 = s2n, c3 = c3n, s3 = s3n;
  }
}

// A root of f in [a, b] where f(a) < 0 <= f(b) (or the reverse, `rising` = false), by Newton
// steps that fall back to bisection whenever they leave the bracket.
template <typename F>
double BracketedRoot(double a, double b, bool rising, F&& f_and_derivative) {
  double t = 0.5 * (a + b);
  for (int i = 0; i < kMaxNewtonSteps; ++i) {
    double f, df;
    f_and_derivative(t, f, df);
    if (f == 0.0) return t;
    const double step = f / df;
    // Converged: the Newton step is below the spacing of doubles at t.
    if (std::fabs(step) <= 1e-16 * std::fmax(1.0, std::fabs(t))) return t - step;
    if ((f < 0.0) == rising) {
      a = t;
    } else {
      b = t;
    }
    const double next = t - step;
    t = (std::isfinite(next) && next > a && next < b) ? next : 0.5 * (a + b);
    if (b - a <= 1e-16 * std::fmax(1.0, std::fabs(t))) return t;
  }
  return t;
}

struct Nearest {
  double t = 0.0;
  double d2 = std::numeric_limits<double>::infinity();  // squared in-plane distance
  CurvePoint at{};                                      // the curve at t
};

// The point of the curve nearest (u, w): the roots of g = (c - p) . c' that are minima
// (g rising through zero), and the ends of the range. A target on the curve (to within
// sqrt(accept_d2)) is found first from its distance to J2 and a few Newton steps; only when
// that misses does the grid search run (it also finds the nearest point of an unreachable
// target).
Nearest NearestOnCurve(const Curve& c, double u, double w, int n, double accept_d2,
                       bool allow_grid) {
  Nearest best;
  auto consider_at = [&](double t, const CurvePoint& e) {
    const double d2 = (e.r - u) * (e.r - u) + (e.h - w) * (e.h - w);
    if (d2 < best.d2) best = {t, d2, e};
  };
  auto consider = [&](double t) { consider_at(t, Eval(c, t)); };
  auto g_of = [&](double t, double& g, double& dg) {
    const CurvePoint e = Eval(c, t);
    g = (e.r - u) * e.dr + (e.h - w) * e.dh;
    dg = e.dr * e.dr + e.dh * e.dh + (e.r - u) * e.ddr + (e.h - w) * e.ddh;
  };
  {
    const double coupling = c.k - 1.0;
    const double rho2 = (u - c.a1) * (u - c.a1) + w * w;
    const double cos_arg = (rho2 - c.a2 * c.a2 - c.ell * c.ell) / (2.0 * c.a2 * c.ell);
    if (coupling > 0.0 && std::fabs(cos_arg) <= 1.0 + 1e-9) {
      double t = std::acos(std::clamp(cos_arg, -1.0, 1.0)) - c.phi3 - c.delta;
      t = std::clamp(t / coupling, c.lo, c.hi);
      // Newton on g: the guess is exact for a target on the curve (up to rounding), so one or
      // two steps finish it. Quadratic convergence: after a step below 1e-9 rad the error is
      // below 1e-17 rad, and the curve point of that step is kept.
      CurvePoint e = Eval(c, t);
      for (int i = 0; i < 8; ++i) {
        const double g = (e.r - u) * e.dr + (e.h - w) * e.dh;
        const double dg = e.dr * e.dr + e.dh * e.dh + (e.r - u) * e.ddr + (e.h - w) * e.ddh;
        if (!(dg > 0.0)) break;
        const double next = std::clamp(t - g / dg, c.lo, c.hi);
        const bool done = std::fabs(next - t) <= 1e-9;
        t = next;
        e = Eval(c, t);
        if (done) break;
      }
      consider_at(t, e);
      if (best.d2 <= accept_d2) return best;
    }
  }
  if (!allow_grid) return best;
  double t_prev = c.lo, g_prev = 0.0;
  WalkGrid(c, n, [&](int i, double t, const CurvePoint& e) {
    const double g = (e.r - u) * e.dr + (e.h - w) * e.dh;
    if (i == 0 && g >= 0.0) consider(t);
    if (i > 0 && g_prev < 0.0 && g >= 0.0) consider(BracketedRoot(t_prev, t, true, g_of));
    if (i == n && g <= 0.0) consider(t);
    t_prev = t;
    g_prev = g;
  });
  if (!std::isfinite(best.d2)) consider(c.lo);  // a degenerate range
  return best;
}

// The proximal angle whose radial reach is `reach` (the first root from the open hand), or
// the one that comes closest (roots of r' and the ends).
Nearest RadialSolve(const Curve& c, double reach, int n) {
  Nearest best;
  auto consider = [&](double t) {
    const double f = Eval(c, t).r - reach;
    if (f * f < best.d2) best = {t, f * f, {}};
  };
  auto f_of = [&](double t, double& f, double& df) {
    const CurvePoint e = Eval(c, t);
    f = e.r - reach;
    df = e.dr;
  };
  auto df_of = [&](double t, double& f, double& df) {
    const CurvePoint e = Eval(c, t);
    f = e.dr;
    df = e.ddr;
  };
  bool found = false;
  double t_prev = c.lo, f_prev = 0.0, d_prev = 0.0;
  WalkGrid(c, n, [&](int i, double t, const CurvePoint& e) {
    const double f = e.r - reach;
    if (found) return;
    if (f == 0.0) {
      best = {t, 0.0, {}};
      found = true;
      return;
    }
    if (i > 0 && (f_prev < 0.0) != (f < 0.0)) {
      best = {BracketedRoot(t_prev, t, f_prev < 0.0, f_of), 0.0, {}};
      found = true;
      return;
    }
    if (i == 0 || i == n) consider(t);
    if (i > 0 && (d_prev < 0.0) != (e.dr < 0.0)) {
      consider(BracketedRoot(t_prev, t, d_prev < 0.0, df_of));
    }
    t_prev = t;
    f_prev = f;
    d_prev = e.dr;
  });
  if (found) {
    const double f = Eval(c, best.t).r - reach;
    best.d2 = f * f;
  }
  if (!std::isfinite(best.d2)) consider(c.lo);
  return best;
}

// The angle in [lo, hi] nearest to phi on the circle.
double NearestInRange(double phi, double lo, double hi) {
  double wrapped = std::fmod(phi - lo, kTwoPi);
  if (wrapped < 0.0) wrapped += kTwoPi;
  wrapped += lo;
  if (wrapped <= hi) return wrapped;
  return (wrapped - hi <= lo + kTwoPi - wrapped) ? hi : lo;
}

// The finger's radial direction at spread beta: cos(beta) u + sin(beta) (s x u).
Eigen::Vector3d RadialAt(const FingerGeometry& g, double beta) {
  if (!g.has_spread) return g.radial;
  const double angle[1] = {beta};
  double s[1], c[1];
  detail::SinCos(angle, s, c);
  return c[0] * g.radial + s[0] * g.spread_direction.cross(g.radial);
}

// `allow_grid` false: only the fast path for targets on the curve (out.reachable tells).
void SolveInPlane(const BarrettHandModel& model, const Curve& curve, const FingerGeometry& g,
                  const Eigen::Vector3d& target, double beta, const TargetOptions& options,
                  FingerTarget& out, bool allow_grid = true) {
  const Eigen::Vector3d dir = RadialAt(g, beta);
  const Eigen::Vector3d v = target - g.spread_point;
  const Nearest nearest =
      NearestOnCurve(curve, v.dot(dir), v.z(), options.grid_intervals,
                     options.reach_tolerance_m * options.reach_tolerance_m, allow_grid);
  const CurvePoint& e = nearest.at;
  out.spread = g.has_spread ? beta : 0.0;
  out.proximal = nearest.t;
  out.distal = model.drivetrain().CouplingRatio() * nearest.t;
  out.motor_angle = nearest.t * model.drivetrain().proximal_ratio;
  out.fingertip_W = g.spread_point + e.r * dir + e.h * Eigen::Vector3d::UnitZ();
  out.miss_m = (target - out.fingertip_W).norm();
  out.reachable = out.miss_m <= options.reach_tolerance_m;
}

void CheckInputs(const Eigen::Vector3d& target, const TargetOptions& options) {
  GRASPD_CHECK_ARG(target.allFinite(), "target pose: the contact point must be finite");
  GRASPD_CHECK_ARG(options.grid_intervals >= 2, "target pose: grid_intervals must be >= 2 (got " +
                                                    std::to_string(options.grid_intervals) + ")");
}

}  // namespace

void SolveFingerTargetAtSpread(const BarrettHandModel& model, Finger finger,
                               const Eigen::Vector3d& target_W, double spread,
                               const TargetOptions& options, FingerTarget& out) {
  CheckInputs(target_W, options);
  GRASPD_CHECK_ARG(std::isfinite(spread), "target pose: the spread must be finite");
  const JointLimits& l = model.limits();
  SolveInPlane(model, CurveOf(model), model.finger(finger), target_W,
               std::clamp(spread, l.spread_lower, l.spread_upper), options, out);
}

void SolveFingerTarget(const BarrettHandModel& model, Finger finger,
                       const Eigen::Vector3d& target_W, const TargetOptions& options,
                       FingerTarget& out) {
  CheckInputs(target_W, options);
  const FingerGeometry& g = model.finger(finger);
  const Curve curve = CurveOf(model);
  if (!g.has_spread) {
    SolveInPlane(model, curve, g, target_W, 0.0, options, out);
    return;
  }
  // The plane through the target (the finger reaches forward), and the opposite plane (the
  // finger curls back over its spread axis), each clamped to the spread range.
  const Eigen::Vector3d v = target_W - g.spread_point;
  const Eigen::Vector3d side = g.spread_direction.cross(g.radial);
  const double along = v.dot(g.radial), across = v.dot(side);
  const double phi = (along == 0.0 && across == 0.0) ? 0.0 : std::atan2(across, along);
  const JointLimits& l = model.limits();
  const double forward = NearestInRange(phi, l.spread_lower, l.spread_upper);
  const double backward = NearestInRange(phi + M_PI, l.spread_lower, l.spread_upper);
  // A reachable target is found by the fast path in one of the two planes; only when neither
  // reaches it do both run the full search.
  SolveInPlane(model, curve, g, target_W, forward, options, out, false);
  if (out.reachable) return;
  FingerTarget behind;
  SolveInPlane(model, curve, g, target_W, backward, options, behind, false);
  if (behind.reachable) {
    out = behind;
    return;
  }
  SolveInPlane(model, curve, g, target_W, forward, options, out);
  SolveInPlane(model, curve, g, target_W, backward, options, behind);
  if (behind.miss_m < out.miss_m) out = behind;
}

void SolveHandTarget(const BarrettHandModel& model,
                     const std::array<Eigen::Vector3d, 3>& contacts_W, const TargetOptions& options,
                     HandTarget& out) {
  FingerTarget& f1 = out.fingers[0];
  FingerTarget& f2 = out.fingers[1];
  SolveFingerTarget(model, Finger::kF1, contacts_W[0], options, f1);
  SolveFingerTarget(model, Finger::kF2, contacts_W[1], options, f2);
  SolveFingerTarget(model, Finger::kF3, contacts_W[2], options, out.fingers[2]);
  double spread = 0.5 * (f1.spread + f2.spread);
  if (std::fabs(f1.spread - f2.spread) > kSameSpreadRad) {
    // One motor spreads both: the spread between the two that minimises the sum of squared
    // misses (each miss grows as the spread leaves that finger's own optimum). Golden section.
    const Curve curve = CurveOf(model);
    const FingerGeometry& g1 = model.finger(Finger::kF1);
    const FingerGeometry& g2 = model.finger(Finger::kF2);
    auto cost = [&](double beta) {
      SolveInPlane(model, curve, g1, contacts_W[0], beta, options, f1);
      SolveInPlane(model, curve, g2, contacts_W[1], beta, options, f2);
      return f1.miss_m * f1.miss_m + f2.miss_m * f2.miss_m;
    };
    constexpr double kInvPhi = 0.6180339887498949;
    double a = std::min(f1.spread, f2.spread), b = std::max(f1.spread, f2.spread);
    double x1 = b - kInvPhi * (b - a), x2 = a + kInvPhi * (b - a);
    double c1 = cost(x1), c2 = cost(x2);
    while (b - a > kSameSpreadRad) {
      if (c1 <= c2) {
        b = x2, x2 = x1, c2 = c1;
        x1 = b - kInvPhi * (b - a);
        c1 = cost(x1);
      } else {
        a = x1, x1 = x2, c1 = c2;
        x2 = a + kInvPhi * (b - a);
        c2 = cost(x2);
      }
    }
    spread = 0.5 * (a + b);
    cost(spread);
  }
  out.state = CoupledHandState(model, spread, {f1.proximal, f2.proximal, out.fingers[2].proximal});
  out.max_miss_m = std::max({f1.miss_m, f2.miss_m, out.fingers[2].miss_m});
  out.reachable = f1.reachable && f2.reachable && out.fingers[2].reachable;
}

void SolvePaperTarget(const BarrettHandModel& model, const std::array<Eigen::Vector3d, 3>& contacts,
                      const Eigen::Vector3d& centre_of_mass, const TargetOptions& options,
                      PaperTarget& out) {
  for (const Eigen::Vector3d& p : contacts)
    CheckInputs(p, options);
  GRASPD_CHECK_ARG(centre_of_mass.allFinite(), "paper target: Cm must be finite");
  const Eigen::Vector3d& c = centre_of_mass;
  std::array<double, 3> distance;
  for (int k = 0; k < 3; ++k) {
    distance[k] = (contacts[k] - c).norm();
    GRASPD_CHECK_ARG(distance[k] > 0.0, "paper target: contact " + std::to_string(k + 1) +
                                            " coincides with the centre Cm");
  }
  // Eq. 52.
  const Eigen::Vector3d to_centre = (c - contacts[2]) / distance[2];
  const double cos_beta = std::clamp((contacts[0] - c).dot(to_centre) / distance[0], -1.0, 1.0);
  const double beta = std::acos(cos_beta);
  const double sin_beta = std::sin(beta);
  const double aw = model.kinematics().aw;
  out.spread = beta;
  out.singular_spread = sin_beta < std::sin(options.paper_singular_spread_rad);
  if (!out.singular_spread) {
    // Eqs. 53-55 with the reach measured from the spread axis (see the header).
    out.reach_m = {distance[0] - aw / sin_beta, distance[1] - aw / sin_beta,
                   distance[2] + aw * cos_beta / sin_beta};
  } else {
    // F1 and F2 parallel to F3: the palm centred under Cm, reaches along the fingers.
    const Eigen::Vector3d along = cos_beta >= 0.0 ? to_centre : Eigen::Vector3d(-to_centre);
    out.reach_m = {(contacts[0] - c).dot(along), (contacts[1] - c).dot(along), distance[2]};
  }
  const Curve curve = CurveOf(model);
  for (int k = 0; k < 3; ++k) {
    const Nearest n = RadialSolve(curve, out.reach_m[k], options.grid_intervals);
    out.proximal[k] = n.t;
    out.distal[k] = model.drivetrain().CouplingRatio() * n.t;
    out.motor_angle[k] = n.t * model.drivetrain().proximal_ratio;
    out.miss_m[k] = std::sqrt(n.d2);
    out.reachable[k] = out.miss_m[k] <= options.reach_tolerance_m;
  }
  out.state = CoupledHandState(
      model, std::clamp(beta, model.limits().spread_lower, model.limits().spread_upper),
      out.proximal);
}

}  // namespace graspd::hand
