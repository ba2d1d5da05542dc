// graspd/server/vision/detail/contour_fit.cpp
#include "server/vision/detail/contour_fit.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cmath>

namespace graspd::vision::detail {
namespace {

constexpr double kSearchStep_px = 1.0;
constexpr int kMaxSearchSteps = 512;

// All residuals of one camera in one block, so Ceres evaluates them in one call (a block per
// point costs more in bookkeeping than in arithmetic).
struct CameraContourResidual {
  const std::vector<EdgeMatch>* matches;
  Eigen::Matrix3d R_CO;
  Eigen::Vector3d p_CO;
  const CameraIntrinsics* camera;

  template <typename T>
  bool operator()(const T* const delta, T* residuals) const {
    const Eigen::Matrix3d& K = camera->K;
    const auto& [k1, k2, p1, p2, k3] = camera->distortion;
    for (std::size_t i = 0; i < matches->size(); ++i) {
      const EdgeMatch& m = (*matches)[i];
      const T p[3] = {T(m.p_O.x()), T(m.p_O.y()), T(m.p_O.z())};
      T q[3];
      ceres::AngleAxisRotatePoint(delta, p, q);
      for (int k = 0; k < 3; ++k)
        q[k] += delta[3 + k];
      T c[3];
      for (int r = 0; r < 3; ++r) {
        c[r] = T(R_CO(r, 0)) * q[0] + T(R_CO(r, 1)) * q[1] + T(R_CO(r, 2)) * q[2] + T(p_CO[r]);
      }
      const T x = c[0] / c[2];
      const T y = c[1] / c[2];
      const T r2 = x * x + y * y;
      const T radial = T(1.0) + r2 * (T(k1) + r2 * (T(k2) + r2 * T(k3)));
      const T xd = x * radial + T(2.0 * p1) * x * y + T(p2) * (r2 + T(2.0) * x * x);
      const T yd = y * radial + T(p1) * (r2 + T(2.0) * y * y) + T(2.0 * p2) * x * y;
      const T u = T(K(0, 0)) * xd + T(K(0, 1)) * yd + T(K(0, 2));
      const T v = T(K(1, 1)) * yd + T(K(1, 2));
      residuals[i] =
          T(std::sqrt(m.weight)) * (T(m.n.x()) * (u - T(m.e.x())) + T(m.n.y()) * (v - T(m.e.y())));
    }
    return true;
  }
};

}  // namespace

bool FindEdge(const CoverageMap& coverage, const Eigen::Vector2d& u, const Eigen::Vector2d& n,
              double range_px, double& s_px) {
  const int steps =
      std::min(kMaxSearchSteps, static_cast<int>(std::ceil(range_px / kSearchStep_px)));
  bool found = false;
  double best = 0.0;
  // Walk outward from s = 0 in both directions; the first crossing on each side is the
  // nearest there, and the nearer of the two wins.
  for (int direction : {1, -1}) {
    float previous = coverage.Sample(u.x(), u.y());
    if (previous < 0.0f) return false;
    for (int k = 1; k <= steps; ++k) {
      const double s = direction * k * kSearchStep_px;
      if (found && std::abs(s) - kSearchStep_px > std::abs(best)) break;
      const Eigen::Vector2d q = u + s * n;
      const float value = coverage.Sample(q.x(), q.y());
      if (value < 0.0f) break;
      // Object (>= 1/2) on the inner side, background on the outer side, along +n.
      const double inner = static_cast<double>(direction > 0 ? previous : value);
      const double outer = static_cast<double>(direction > 0 ? value : previous);
      if (inner >= 0.5 && outer < 0.5) {
        const double s_inner = direction > 0 ? s - kSearchStep_px : s;
        const double crossing = s_inner + kSearchStep_px * (inner - 0.5) / (inner - outer);
        if (!found || std::abs(crossing) < std::abs(best)) {
          best = crossing;
          found = true;
        }
        break;
      }
      previous = value;
    }
  }
  if (found) s_px = best;
  return found;
}

Eigen::Isometry3d SolvePose(const Eigen::Isometry3d& X_W_O, const std::vector<FitView>& views,
                            const std::vector<std::vector<EdgeMatch>>& matches,
                            ObjectSymmetry symmetry, int max_iterations, double& step_m,
                            double& step_rad) {
  double delta[6] = {0, 0, 0, 0, 0, 0};
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (std::size_t c = 0; c < views.size(); ++c) {
    if (matches[c].empty()) continue;
    const Eigen::Isometry3d X_C_O = views[c].X_C_W * X_W_O;
    auto* cost = new ceres::AutoDiffCostFunction<CameraContourResidual, ceres::DYNAMIC, 6>(
        new CameraContourResidual{&matches[c], X_C_O.linear(), X_C_O.translation(),
                                  views[c].camera},
        static_cast<int>(matches[c].size()));
    problem.AddResidualBlock(cost, nullptr, delta);
  }
  if (problem.NumResidualBlocks() == 0) {
    step_m = step_rad = 0.0;
    return X_W_O;
  }
  if (symmetry == ObjectSymmetry::kAxialZ) {
    problem.SetManifold(delta, new ceres::SubsetManifold(6, {2}));
  } else if (symmetry == ObjectSymmetry::kSpherical) {
    problem.SetManifold(delta, new ceres::SubsetManifold(6, {0, 1, 2}));
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  const Eigen::Vector3d omega(delta[0], delta[1], delta[2]);
  const Eigen::Vector3d v(delta[3], delta[4], delta[5]);
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  if (omega.norm() > 0.0)
    step.linear() = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
  step.translation() = v;
  step_m = v.norm();
  step_rad = omega.norm();
  Eigen::Isometry3d out = X_W_O * step;
  // Keep the rotation orthonormal over many tracked frames.
  out.linear() = Eigen::Quaterniond(out.linear()).normalized().toRotationMatrix();
  return out;
}

}  // namespace graspd::vision::detail
