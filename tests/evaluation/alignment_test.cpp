#include "ssf/evaluation/alignment.h"

#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "ssf/evaluation/absolute_error.h"
#include "ssf/evaluation/statistics.h"
#include "synthetic_trajectories.h"

namespace ssf::evaluation {
namespace {

using test::rotX;
using test::rotZ;

double rotationDistance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return so3::log(Eigen::Matrix3d(a.transpose() * b)).norm();
}

/// est = S^-1 (gt) with S = (s, R, t): positions p_est = R^T (p_gt - t) / s, rotations R^T R_gt;
/// plus isotropic position noise of `sigma_m`.
std::vector<SE3> transformedEstimate(const std::vector<SE3>& gt, const Similarity& S, double sigma_m, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_m);
  std::vector<SE3> est;
  for (const auto& T : gt) {
    const Eigen::Vector3d n(noise(rng), noise(rng), noise(rng));
    est.emplace_back(Eigen::Matrix3d(S.R.transpose() * T.rotationMatrix()),
                     Eigen::Vector3d(S.R.transpose() * (T.translation() - S.t) / S.scale + n));
  }
  return est;
}

Similarity knownTransform(double scale) {
  Similarity S;
  S.R = so3::exp(Eigen::Vector3d(0.3, -0.7, 1.9));
  S.t = Eigen::Vector3d(4.0, -2.5, 0.75);
  S.scale = scale;
  return S;
}

TEST(Umeyama, RecoversAHandBuiltSimilarityExactly) {
  // Four points (origin and unit axes) scaled by 2, turned 90 deg about z, moved by (1, 2, 3).
  const std::vector<Eigen::Vector3d> source = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::vector<Eigen::Vector3d> target;
  for (const auto& p : source) target.push_back(2.0 * Eigen::Vector3d(-p.y(), p.x(), p.z()) + Eigen::Vector3d(1, 2, 3));
  const Similarity S = umeyama(source, target, true);
  EXPECT_NEAR(S.scale, 2.0, 1e-12);
  const Eigen::Matrix3d expected_R = (Eigen::Matrix3d() << 0, -1, 0, 1, 0, 0, 0, 0, 1).finished();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(S.R(r, c), expected_R(r, c), 1e-12) << r << "," << c;
    EXPECT_NEAR(S.t(r), Eigen::Vector3d(1, 2, 3)(r), 1e-12);
  }
}

TEST(Umeyama, AgreesWithEigensImplementationOnNoisyPoints) {
  // Eigen::umeyama is an independent implementation of the same closed form.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  std::vector<Eigen::Vector3d> source;
  std::vector<Eigen::Vector3d> target;
  const Similarity S = knownTransform(1.7);
  Eigen::Matrix3Xd src(3, 40);
  Eigen::Matrix3Xd dst(3, 40);
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const Eigen::Vector3d q = S.apply(p) + 0.05 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    source.push_back(p);
    target.push_back(q);
    src.col(i) = p;
    dst.col(i) = q;
  }
  for (const bool with_scale : {false, true}) {
    const Similarity ours = umeyama(source, target, with_scale);
    const Eigen::Matrix4d theirs = Eigen::umeyama(src, dst, with_scale);
    const Eigen::Matrix3d sR = ours.scale * ours.R;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(sR(r, c), theirs(r, c), 1e-10);
      EXPECT_NEAR(ours.t(r), theirs(r, 3), 1e-10);
    }
  }
}

TEST(Umeyama, NeverReturnsAReflection) {
  // Mirrored points: the best proper rotation has det +1.
  const std::vector<Eigen::Vector3d> source = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  std::vector<Eigen::Vector3d> target;
  for (const auto& p : source) target.emplace_back(p.x(), p.y(), -p.z());
  EXPECT_NEAR(umeyama(source, target, false).R.determinant(), 1.0, 1e-12);
}

TEST(Alignment, Se3AlignsATransformedNoisyGroundTruthBack) {
  const std::vector<SE3> gt = test::wigglyTrajectory(300);
  const Similarity S = knownTransform(1.0);
  const std::vector<SE3> est = transformedEstimate(gt, S, 0.001, 42);  // 1 mm noise
  const Similarity found = align(gt, est, AlignmentMethod::kSe3);
  // With 300 points over ~10 m and 1 mm noise the estimate is good to ~1e-4 rad / ~1e-4 m.
  EXPECT_LT(rotationDistance(found.R, S.R), 5e-4);
  EXPECT_LT((found.t - S.t).norm(), 2e-3);
  EXPECT_DOUBLE_EQ(found.scale, 1.0);
  std::vector<SE3> aligned;
  for (const auto& T : est) aligned.push_back(found.apply(T));
  // The residual is the noise: RMSE ~ sqrt(3) * 1 mm.
  const ErrorStatistics ate = computeStatistics(absoluteErrors(gt, aligned).translation_m);
  EXPECT_NEAR(ate.rmse, std::sqrt(3.0) * 0.001, 0.0003);
}

TEST(Alignment, Sim3AlignsAScaledTransformedNoisyGroundTruthBack) {
  const std::vector<SE3> gt = test::wigglyTrajectory(300);
  const Similarity S = knownTransform(2.5);
  const std::vector<SE3> est = transformedEstimate(gt, S, 0.001, 43);
  const Similarity found = align(gt, est, AlignmentMethod::kSim3);
  EXPECT_NEAR(found.scale, 2.5, 2.5e-3);
  EXPECT_LT(rotationDistance(found.R, S.R), 5e-4);
  EXPECT_LT((found.t - S.t).norm(), 5e-3);
  // SE3 alone cannot undo the scale: the residual stays large.
  const Similarity rigid = align(gt, est, AlignmentMethod::kSe3);
  std::vector<SE3> aligned;
  for (const auto& T : est) aligned.push_back(rigid.apply(T));
  EXPECT_GT(computeStatistics(absoluteErrors(gt, aligned).translation_m).rmse, 0.5);
}

TEST(Alignment, FirstNUsesOnlyTheFirstPoses) {
  const std::vector<SE3> gt = test::wigglyTrajectory(100);
  const Similarity S = knownTransform(1.0);
  std::vector<SE3> est = transformedEstimate(gt, S, 0.0, 1);
  // Corrupt the second half: aligning on the first 50 poses must not see it.
  for (std::size_t i = 50; i < est.size(); ++i) est[i] = SE3(est[i].rotation(), est[i].translation() + Eigen::Vector3d(3, 0, 0));
  const Similarity first_half = align(gt, est, AlignmentMethod::kSe3, 50);
  EXPECT_LT(rotationDistance(first_half.R, S.R), 1e-9);
  EXPECT_LT((first_half.t - S.t).norm(), 1e-9);
  const Similarity all = align(gt, est, AlignmentMethod::kSe3, 0);
  EXPECT_GT((all.t - S.t).norm(), 0.1);
}

TEST(Alignment, PosYawRecoversYawAndTranslationAndLeavesBodyRollInTheError) {
  // est = Tyaw^-1 * gt * Rx(delta): a world yaw/translation offset posyaw can remove,
  // and a body roll error (positions unaffected) that must stay in the rotation ATE.
  const std::vector<SE3> gt = test::wigglyTrajectory(200);
  Similarity yaw;
  yaw.R = rotZ(0.9);
  yaw.t = Eigen::Vector3d(1.0, -2.0, 0.5);
  const double delta = 0.05;  // rad of roll
  std::vector<SE3> est;
  for (const auto& T : gt) {
    est.emplace_back(Eigen::Matrix3d(yaw.R.transpose() * T.rotationMatrix() * rotX(delta)),
                     Eigen::Vector3d(yaw.R.transpose() * (T.translation() - yaw.t)));
  }
  const Similarity found = align(gt, est, AlignmentMethod::kPosYaw);
  EXPECT_LT(rotationDistance(found.R, yaw.R), 1e-12);
  EXPECT_LT((found.t - yaw.t).norm(), 1e-12);
  std::vector<SE3> aligned;
  for (const auto& T : est) aligned.push_back(found.apply(T));
  const PoseErrorSeries errors = absoluteErrors(gt, aligned);
  for (std::size_t i = 0; i < errors.rotation_deg.size(); ++i) {
    ASSERT_NEAR(errors.rotation_deg[i], delta * 180.0 / M_PI, 1e-9) << i;
    ASSERT_NEAR(errors.translation_m[i], 0.0, 1e-12) << i;
  }
}

TEST(Alignment, PosYawCannotRemoveAWorldTiltButSe3Can) {
  const std::vector<SE3> gt = test::wigglyTrajectory(200);
  Similarity tilt;
  tilt.R = rotZ(0.4) * rotX(0.1);  // yaw plus 0.1 rad of world roll
  tilt.t = Eigen::Vector3d(0.3, 0.2, -0.1);
  std::vector<SE3> est;
  for (const auto& T : gt) {
    est.emplace_back(Eigen::Matrix3d(tilt.R.transpose() * T.rotationMatrix()),
                     Eigen::Vector3d(tilt.R.transpose() * (T.translation() - tilt.t)));
  }
  const Similarity posyaw = align(gt, est, AlignmentMethod::kPosYaw);
  EXPECT_NEAR(posyaw.R(2, 2), 1.0, 1e-15);  // a pure yaw: roll and pitch untouched
  EXPECT_NEAR(posyaw.R(0, 2), 0.0, 1e-15);
  std::vector<SE3> aligned;
  for (const auto& T : est) aligned.push_back(posyaw.apply(T));
  // Every rotation error keeps at least the 0.1 rad of roll (angle(Rz(a) Rx(b)) >= |b|).
  for (const double e : absoluteErrors(gt, aligned).rotation_deg) ASSERT_GE(e, 0.1 * 180.0 / M_PI - 1e-9);
  const Similarity se3 = align(gt, est, AlignmentMethod::kSe3);
  EXPECT_LT(rotationDistance(se3.R, tilt.R), 1e-10);
}

TEST(Alignment, NoneIsTheIdentity) {
  const std::vector<SE3> gt = test::wigglyTrajectory(10);
  const Similarity S = align(gt, gt, AlignmentMethod::kNone);
  EXPECT_EQ(S.R, Eigen::Matrix3d::Identity());
  EXPECT_EQ(S.t, Eigen::Vector3d::Zero());
  EXPECT_EQ(S.scale, 1.0);
}

TEST(Alignment, MethodNamesRoundTrip) {
  for (const auto m : {AlignmentMethod::kNone, AlignmentMethod::kSe3, AlignmentMethod::kSim3, AlignmentMethod::kPosYaw}) {
    EXPECT_EQ(alignmentMethodFromString(toString(m)), m);
  }
  EXPECT_FALSE(alignmentMethodFromString("sim(3)"));
}

}  // namespace
}  // namespace ssf::evaluation
