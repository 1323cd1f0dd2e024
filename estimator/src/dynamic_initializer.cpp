// Dynamic initialization from features and the IMU (see dynamic_initializer.h).
#include "ssf/estimator/dynamic_initializer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "ssf/core/so3.h"

namespace ssf {
namespace {

using Matrix36 = Eigen::Matrix<double, 3, 6>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

/// IMU motion from the first frame: rotation B0 -> Bk, double and single integral of the
/// rotated specific force, elapsed time.
struct Preintegrated {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d alpha = Eigen::Vector3d::Zero();
  Eigen::Vector3d beta = Eigen::Vector3d::Zero();
  double t = 0.0;
};

/// The IMU reading at t, linear between the bracketing samples (t inside the samples).
ImuSample imuAt(const std::vector<ImuSample>& imu, TimestampNs t) {
  const auto after = std::lower_bound(imu.begin(), imu.end(), t, [](const ImuSample& s, TimestampNs x) { return s.t_ns < x; });
  if (after == imu.begin()) return *after;
  const ImuSample& a = *(after - 1);
  const ImuSample& b = *after;
  const double w = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  return {t, a.gyro + w * (b.gyro - a.gyro), a.accel + w * (b.accel - a.accel)};
}

/// Preintegration at each frame time, midpoint rule between every IMU sample and frame.
std::vector<Preintegrated> preintegrate(const std::vector<ImuSample>& imu, const std::vector<TimestampNs>& times,
                                        const Eigen::Vector3d& gyro_bias) {
  std::vector<TimestampNs> breaks = times;
  for (const ImuSample& s : imu) {
    if (s.t_ns > times.front() && s.t_ns < times.back()) breaks.push_back(s.t_ns);
  }
  std::sort(breaks.begin(), breaks.end());
  std::vector<Preintegrated> out;
  Preintegrated p;
  std::size_t next_frame = 0;
  for (std::size_t i = 0; i < breaks.size(); ++i) {
    if (i > 0 && breaks[i] > breaks[i - 1]) {
      const double dt = nsToSeconds(breaks[i] - breaks[i - 1]);
      const ImuSample mid = imuAt(imu, breaks[i - 1] + (breaks[i] - breaks[i - 1]) / 2);
      const Eigen::Matrix3d R_half = p.R * so3::exp(0.5 * dt * (mid.gyro - gyro_bias));
      const Eigen::Vector3d a = R_half * mid.accel;
      p.alpha += p.beta * dt + 0.5 * a * dt * dt;
      p.beta += a * dt;
      p.R = p.R * so3::exp(dt * (mid.gyro - gyro_bias));
      p.t += dt;
    }
    while (next_frame < times.size() && times[next_frame] == breaks[i]) {
      out.push_back(p);
      ++next_frame;
    }
  }
  return out;
}

/// Normal equations of one feature: its own 3x3 block, its coupling to (v0, g), both
/// right-hand sides.
struct FeatureEquations {
  Eigen::Matrix3d ff = Eigen::Matrix3d::Zero();
  Matrix36 fs = Matrix36::Zero();
  Matrix6 ss = Matrix6::Zero();
  Eigen::Vector3d bf = Eigen::Vector3d::Zero();
  Vector6 bs = Vector6::Zero();
};

/// Adds the two ray equations of observation xy in frame k: a . (P - p_Ck) = 0 for the
/// rows a of R_Ck^T combined so that they vanish along the ray, divided by the depth
/// when known (then the residual is the normalized image error).
void addObservation(const Preintegrated& k, const SE3& T_B_C, const Eigen::Vector2d& xy, double depth,
                    FeatureEquations& eq) {
  const Eigen::Matrix3d M = (k.R * T_B_C.rotation().toRotationMatrix()).transpose();  // R_Ck^T
  const Eigen::Vector3d camera_offset = k.alpha + k.R * T_B_C.translation();          // p_Ck minus the (v0, g) part
  for (int row = 0; row < 2; ++row) {
    const Eigen::Vector3d a = (M.row(row) - xy(row) * M.row(2)).transpose() / depth;
    Vector6 s;
    s << -k.t * a, -0.5 * k.t * k.t * a;
    const double rhs = a.dot(camera_offset);
    eq.ff += a * a.transpose();
    eq.fs += a * s.transpose();
    eq.ss += s * s.transpose();
    eq.bf += a * rhs;
    eq.bs += s * rhs;
  }
}

/// Minimizes g^T H g - 2 h^T g on |g| = norm: g = (H - mu I)^-1 h with mu below H's
/// smallest eigenvalue, where |g(mu)| grows monotonically (bisection).
Eigen::Vector3d solveOnSphere(const Eigen::Matrix3d& H, const Eigen::Vector3d& h, double norm) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(H);
  const Eigen::Vector3d c = eig.eigenvectors().transpose() * h;
  const Eigen::Vector3d lambda = eig.eigenvalues();
  auto solution = [&](double mu) { return eig.eigenvectors() * c.cwiseQuotient((lambda.array() - mu).matrix()); };
  double hi = lambda(0);
  double lo = lambda(0) - c.norm() / norm - 1.0;  // |g(lo)| <= |c| / (lambda0 - lo) < norm
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (solution(mid).norm() > norm ? hi : lo) = mid;
  }
  return solution(lo).normalized() * norm;
}

ImuState stateAtLastFrame(const Preintegrated& last, const Eigen::Vector3d& v0, const Eigen::Vector3d& g,
                          TimestampNs t_ns, const Eigen::Vector3d& gyro_bias) {
  // World axes in B0: z up (against gravity), x the body x made horizontal (yaw 0).
  const Eigen::Vector3d z = -g.normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z.x() * z;
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY() - z.y() * z;
  x.normalize();
  Eigen::Matrix3d R_W_B0;
  R_W_B0.row(0) = x.transpose();
  R_W_B0.row(1) = z.cross(x).transpose();
  R_W_B0.row(2) = z.transpose();
  ImuState state;
  state.t_ns = t_ns;
  state.q_W_B = Eigen::Quaterniond(R_W_B0 * last.R).normalized();
  state.v_W = R_W_B0 * (v0 + g * last.t + last.beta);
  state.p_W_B = R_W_B0 * (v0 * last.t + 0.5 * g * last.t * last.t + last.alpha);
  state.gyro_bias = gyro_bias;
  return state;
}

struct Observation {
  std::size_t frame = 0;
  Eigen::Vector2d xy;
};
using Tracks = std::map<std::uint64_t, std::vector<Observation>>;

/// One linear solve of the window; with `previous`, every equation is divided by the
/// observation's depth under that solution.
struct WindowSolution {
  Eigen::Vector3d v0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d g = Eigen::Vector3d::Zero();  ///< on the sphere |g| = 9.81
  double gravity_norm = 0.0;                    ///< unconstrained
  int features = 0;
  std::map<std::uint64_t, Eigen::Vector3d> points;  ///< in B0
};

Eigen::Vector3d cameraPosition(const Preintegrated& k, const SE3& T_B_C, const Eigen::Vector3d& v0, const Eigen::Vector3d& g) {
  return v0 * k.t + 0.5 * g * k.t * k.t + k.alpha + k.R * T_B_C.translation();
}

double depthOf(const Preintegrated& k, const SE3& T_B_C, const WindowSolution& s, const Eigen::Vector3d& point) {
  const Eigen::Matrix3d R_C = k.R * T_B_C.rotation().toRotationMatrix();
  return std::max(0.1, R_C.col(2).dot(point - cameraPosition(k, T_B_C, s.v0, s.g)));
}

WindowSolution solveWindow(const Tracks& tracks, const std::vector<Preintegrated>& motion, const SE3& T_B_C,
                           const DynamicInitOptions& options, const WindowSolution* previous) {
  std::map<std::uint64_t, FeatureEquations> used;
  for (const auto& [id, observations] : tracks) {
    if (static_cast<int>(observations.size()) < options.min_observations) continue;
    const auto point = previous ? previous->points.find(id) : std::map<std::uint64_t, Eigen::Vector3d>::const_iterator{};
    if (previous && point == previous->points.end()) continue;
    FeatureEquations& eq = used[id];
    for (const Observation& o : observations) {
      const double depth = previous ? depthOf(motion[o.frame], T_B_C, *previous, point->second) : 1.0;
      addObservation(motion[o.frame], T_B_C, o.xy, depth, eq);
    }
  }
  // Features eliminated: S x = r in x = (v0, g).
  WindowSolution solution;
  Matrix6 S = Matrix6::Zero();
  Vector6 r = Vector6::Zero();
  std::map<std::uint64_t, const FeatureEquations*> kept;
  for (const auto& [id, eq] : used) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(eq.ff);
    if (eig.eigenvalues()(0) < 1e-9 * eig.eigenvalues()(2)) continue;  // no parallax on this one
    const Eigen::Matrix3d ff_inv = eq.ff.inverse();
    S += eq.ss - eq.fs.transpose() * ff_inv * eq.fs;
    r += eq.bs - eq.fs.transpose() * ff_inv * eq.bf;
    kept[id] = &eq;
  }
  solution.features = static_cast<int>(kept.size());
  if (solution.features < options.min_features) return solution;
  // v0 eliminated: H g = h.
  const Eigen::LDLT<Eigen::Matrix3d> vv(S.topLeftCorner<3, 3>());
  const Eigen::Matrix3d H = S.bottomRightCorner<3, 3>() - S.bottomLeftCorner<3, 3>() * vv.solve(S.topRightCorner<3, 3>());
  const Eigen::Vector3d h = r.tail<3>() - S.bottomLeftCorner<3, 3>() * vv.solve(r.head<3>());
  solution.gravity_norm = H.ldlt().solve(h).norm();
  solution.g = solveOnSphere(H, h, kGravityW.norm());
  solution.v0 = vv.solve(r.head<3>() - S.topRightCorner<3, 3>() * solution.g);
  Vector6 x;
  x << solution.v0, solution.g;
  for (const auto& [id, eq] : kept) solution.points[id] = eq->ff.ldlt().solve(eq->bf - eq->fs * x);
  return solution;
}

/// Sum over observations of the Huber cost of the reprojection error in pixels.
struct Reprojection {
  double cost = 0.0;
  double squared_px = 0.0;  ///< sum of squared errors
  int residuals = 0;
  int too_close = 0;        ///< observations nearer than kMinDepthM (or behind): no residual
};

constexpr double kMinDepthM = 0.2;  ///< nearer is behind the camera or a degenerate fit

constexpr double kHuberPx = 1.5;

/// Tangent basis of the sphere at g: two unit vectors orthogonal to it.
Eigen::Matrix<double, 3, 2> tangentBasis(const Eigen::Vector3d& g) {
  const Eigen::Vector3d n = g.normalized();
  const Eigen::Vector3d seed = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  Eigen::Matrix<double, 3, 2> B;
  B.col(0) = n.cross(seed).normalized();
  B.col(1) = n.cross(B.col(0));
  return B;
}

using Matrix35 = Eigen::Matrix<double, 3, 5>;
using Matrix5 = Eigen::Matrix<double, 5, 5>;
using Vector5 = Eigen::Matrix<double, 5, 1>;

/// Gauss-Newton normal equations of one feature's reprojection errors (Huber-weighted)
/// in (its point; v0, the two tangent directions of g).
struct RefineEquations {
  Eigen::Matrix3d ff = Eigen::Matrix3d::Zero();
  Matrix35 fs = Matrix35::Zero();
  Matrix5 ss = Matrix5::Zero();
  Eigen::Vector3d bf = Eigen::Vector3d::Zero();
  Vector5 bs = Vector5::Zero();
};

/// Adds one observation's residual to `eq` (when given) and its cost to `total`.
void addReprojection(const Preintegrated& k, const SE3& T_B_C, const WindowSolution& s, const Eigen::Vector3d& point,
                     const Eigen::Vector2d& xy, double focal_px, Reprojection& total, RefineEquations* eq) {
  const Eigen::Matrix3d Rt = (k.R * T_B_C.rotation().toRotationMatrix()).transpose();
  const Eigen::Vector3d q = Rt * (point - cameraPosition(k, T_B_C, s.v0, s.g));
  if (q.z() < kMinDepthM) {  // behind the camera: no gradient worth following
    ++total.too_close;
    return;
  }
  const Eigen::Vector2d e = q.head<2>() / q.z() - xy;
  const double e_px = focal_px * e.norm();
  const double w = e_px <= kHuberPx ? 1.0 : kHuberPx / e_px;
  total.cost += e_px <= kHuberPx ? 0.5 * e_px * e_px : kHuberPx * (e_px - 0.5 * kHuberPx);
  total.squared_px += e_px * e_px;
  ++total.residuals;
  if (!eq) return;
  Eigen::Matrix<double, 2, 3> projection;
  projection << 1.0 / q.z(), 0.0, -q.x() / (q.z() * q.z()), 0.0, 1.0 / q.z(), -q.y() / (q.z() * q.z());
  const Eigen::Matrix<double, 2, 3> A = focal_px * projection * Rt;  // d(pixel error) / d(point)
  Eigen::Matrix<double, 2, 5> Js;
  Js << -k.t * A, -0.5 * k.t * k.t * A * tangentBasis(s.g);
  const Eigen::Vector2d r = focal_px * e;
  eq->ff += w * A.transpose() * A;
  eq->fs += w * A.transpose() * Js;
  eq->ss += w * Js.transpose() * Js;
  eq->bf -= w * A.transpose() * r;
  eq->bs -= w * Js.transpose() * r;
}

Reprojection reprojection(const Tracks& tracks, const std::vector<Preintegrated>& motion, const SE3& T_B_C,
                          const WindowSolution& s, double focal_px) {
  Reprojection total;
  for (const auto& [id, point] : s.points) {
    for (const Observation& o : tracks.at(id)) addReprojection(motion[o.frame], T_B_C, s, point, o.xy, focal_px, total, nullptr);
  }
  return total;
}

/// The reprojection normal equations at `s`, points eliminated: S x = r in x = (v0, the
/// tangent of g), and each point's own block for the back-substitution.
struct ReducedEquations {
  Matrix5 S = Matrix5::Zero();
  Vector5 r = Vector5::Zero();
  std::map<std::uint64_t, RefineEquations> points;
};

ReducedEquations reducedEquations(const Tracks& tracks, const std::vector<Preintegrated>& motion, const SE3& T_B_C,
                                  const WindowSolution& s, double focal_px, double damping) {
  ReducedEquations reduced;
  Reprojection unused;
  for (const auto& [id, point] : s.points) {
    RefineEquations& eq = reduced.points[id];
    for (const Observation& o : tracks.at(id)) addReprojection(motion[o.frame], T_B_C, s, point, o.xy, focal_px, unused, &eq);
    eq.ff += (damping + 1e-9) * Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d ff_inv = eq.ff.inverse();
    reduced.S += eq.ss - eq.fs.transpose() * ff_inv * eq.fs;
    reduced.r += eq.bs - eq.fs.transpose() * ff_inv * eq.bf;
  }
  return reduced;
}

/// One damped Gauss-Newton step of (v0, g, points) from `s`.
WindowSolution refinedStep(const Tracks& tracks, const std::vector<Preintegrated>& motion, const SE3& T_B_C,
                           const WindowSolution& s, double focal_px, double damping) {
  const ReducedEquations reduced = reducedEquations(tracks, motion, T_B_C, s, focal_px, damping);
  const Vector5 step = (reduced.S + damping * Matrix5::Identity()).ldlt().solve(reduced.r);
  WindowSolution next = s;
  next.v0 += step.head<3>();
  next.g = (s.g + tangentBasis(s.g) * step.tail<2>()).normalized() * kGravityW.norm();
  for (auto& [id, point] : next.points) {
    const RefineEquations& eq = reduced.points.at(id);
    point += eq.ff.ldlt().solve(eq.bf - eq.fs * step);
  }
  return next;
}

/// Standard deviations the window's information gives the start (pixel errors of
/// `pixel_std_px`): the worst velocity direction [m/s] and gravity direction [rad].
struct StartUncertainty {
  double velocity_mps = 0.0;
  double attitude_rad = 0.0;
};

StartUncertainty startUncertainty(const Tracks& tracks, const std::vector<Preintegrated>& motion, const SE3& T_B_C,
                                  const WindowSolution& s, double focal_px, double pixel_std_px) {
  const ReducedEquations reduced = reducedEquations(tracks, motion, T_B_C, s, focal_px, 0.0);
  const Matrix5 covariance = pixel_std_px * pixel_std_px * reduced.S.inverse();
  StartUncertainty u;
  u.velocity_mps = std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance.topLeftCorner<3, 3>()).eigenvalues()(2)));
  const double tangent = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(covariance.bottomRightCorner<2, 2>()).eigenvalues()(1);
  u.attitude_rad = std::sqrt(std::max(0.0, tangent)) / kGravityW.norm();
  if (!covariance.allFinite()) u.velocity_mps = u.attitude_rad = std::numeric_limits<double>::infinity();
  return u;
}

/// Levenberg-Marquardt on the reprojection errors from the linear solution; returns the
/// final RMS reprojection error [px].
double refine(const Tracks& tracks, const std::vector<Preintegrated>& motion, const SE3& T_B_C, double focal_px,
              WindowSolution& s, int& too_close) {
  double damping = 1e-3;
  Reprojection current = reprojection(tracks, motion, T_B_C, s, focal_px);
  for (int iteration = 0; iteration < 10; ++iteration) {
    const WindowSolution next = refinedStep(tracks, motion, T_B_C, s, focal_px, damping);
    const Reprojection after = reprojection(tracks, motion, T_B_C, next, focal_px);
    if (after.cost < current.cost && after.residuals == current.residuals) {
      const bool converged = current.cost - after.cost < 1e-6 * current.cost;
      s = next;
      current = after;
      damping = std::max(1e-7, damping * 0.1);
      if (converged) break;
    } else {
      damping *= 10.0;
    }
  }
  too_close = current.too_close;
  return current.residuals > 0 ? std::sqrt(current.squared_px / current.residuals) : 0.0;
}

/// Mean angle between the first and last rays of the tracks with enough observations
/// [rad] (rotation included: a pure rotation passes, the gravity check then refuses it).
double trackParallaxRad(const Tracks& tracks, int min_observations) {
  double sum = 0.0;
  int n = 0;
  for (const auto& [id, observations] : tracks) {
    if (static_cast<int>(observations.size()) < min_observations) continue;
    const Eigen::Vector3d first = observations.front().xy.homogeneous(), last = observations.back().xy.homogeneous();
    sum += std::atan2(first.cross(last).norm(), first.dot(last));
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

}  // namespace

DynamicInitResult initializeDynamic(const std::vector<ImuSample>& imu, const std::vector<DynamicInitFrame>& frames,
                                    const SE3& T_B_C, double focal_px, const DynamicInitOptions& options,
                                    const Eigen::Vector3d& gyro_bias) {
  DynamicInitResult result;
  // The frames must span the window (less a 10 % margin for frame-time jitter).
  if (static_cast<int>(frames.size()) < std::max(2, options.min_frames) ||
      nsToSeconds(frames.back().t_ns - frames.front().t_ns) < 0.9 * options.window_s) {
    result.reason = "window not filled yet";
    return result;
  }
  if (imu.size() < 2 || imu.front().t_ns > frames.front().t_ns || imu.back().t_ns < frames.back().t_ns) {
    result.reason = "the IMU does not cover the window";
    return result;
  }
  std::vector<TimestampNs> times;
  Tracks tracks;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    times.push_back(frames[k].t_ns);
    for (const FeatureObservation& o : frames[k].observations) tracks[o.id].push_back({k, o.xy});
  }
  const double parallax_deg = trackParallaxRad(tracks, options.min_observations) * 180.0 / M_PI;
  if (!(parallax_deg >= options.min_parallax_deg)) {
    std::ostringstream why;
    why << "too little parallax: " << parallax_deg << " deg < " << options.min_parallax_deg << " deg";
    result.reason = why.str();
    return result;
  }
  const std::vector<Preintegrated> motion = preintegrate(imu, times, gyro_bias);
  // Linear: unweighted first (depths unknown), then in image units with those depths;
  // then the reprojection errors themselves (the linear problem's noise is in its matrix).
  WindowSolution solution = solveWindow(tracks, motion, T_B_C, options, nullptr);
  if (solution.features >= options.min_features) solution = solveWindow(tracks, motion, T_B_C, options, &solution);
  result.features = solution.features;
  result.gravity_norm = solution.gravity_norm;
  if (solution.features < options.min_features) {
    result.reason = "only " + std::to_string(solution.features) + " features with enough observations";
    return result;
  }
  if (!std::isfinite(result.gravity_norm) || std::abs(result.gravity_norm - kGravityW.norm()) > options.max_gravity_error) {
    std::ostringstream why;
    why << "the window disagrees: unconstrained gravity " << result.gravity_norm << " m/s^2";
    result.reason = why.str();
    return result;
  }
  int too_close = 0;
  result.reprojection_rms_px = refine(tracks, motion, T_B_C, focal_px, solution, too_close);
  if (too_close > 0) {
    result.reason = "degenerate: " + std::to_string(too_close) + " observations of points behind or at the camera";
    return result;
  }
  if (!(result.reprojection_rms_px <= options.max_reprojection_rms_px)) {
    std::ostringstream why;
    why << "the window disagrees: reprojection RMS " << result.reprojection_rms_px << " px";
    result.reason = why.str();
    return result;
  }
  const StartUncertainty uncertainty = startUncertainty(tracks, motion, T_B_C, solution, focal_px, options.pixel_std_px);
  result.velocity_std_mps = uncertainty.velocity_mps;
  result.attitude_std_rad = uncertainty.attitude_rad;
  if (!(uncertainty.velocity_mps <= options.velocity_std_mps && uncertainty.attitude_rad <= options.attitude_std_rad)) {
    std::ostringstream why;
    why << "too little excitation: the window fixes velocity to " << uncertainty.velocity_mps << " m/s and gravity to "
        << uncertainty.attitude_rad << " rad (1 sigma), more than the start allows";
    result.reason = why.str();
    return result;
  }
  result.state = stateAtLastFrame(motion.back(), solution.v0, solution.g, frames.back().t_ns, gyro_bias);
  return result;
}

}  // namespace ssf
