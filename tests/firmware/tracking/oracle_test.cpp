// The firmware UKF against the textbook oracle (tests/reference/textbook_ukf): same inputs, same
// sigma points and weights, results equal to 1e-9.
#include <gtest/gtest.h>

#include <random>
#include <type_traits>
#include <vector>

#include "core/rt_state.hpp"
#include "firmware/tracking/euler_rotation.hpp"
#include "firmware/tracking/skeleton_model.hpp"
#include "firmware/tracking/ukf.hpp"
#include "tests/reference/textbook_ukf.hpp"
#include "tests/firmware/tracking/synthetic_skeleton.hpp"

namespace aca::tracking {
namespace {

using Model = SkeletonModel<Skeleton15Tree>;
using Filter = Ukf<Model>;
constexpr int N = Model::kStateSize;

// Skeleton joint of tree joint i (the head-rooted tree is the skeleton.hpp order itself).
template <typename Tree>
std::size_t skeleton_joint(int i) {
  if constexpr (std::is_same_v<Tree, HipRootedTree>)
    return static_cast<std::size_t>(HipRootedTree::kSkeletonJoint[static_cast<std::size_t>(i)]);
  return static_cast<std::size_t>(i);
}

template <typename Tree>
std::vector<int> parents() {
  return {Tree::kParent.begin(), Tree::kParent.end()};
}

// A plausible state: walker positions, root velocity, bone rates of a few rad/s.
template <typename Tree>
typename Ukf<SkeletonModel<Tree>>::State random_state(std::mt19937& rng) {
  std::normal_distribution<double> n01;
  const auto pose = test::walker_pose(0.3);
  typename Ukf<SkeletonModel<Tree>>::State x;
  for (int i = 0; i < kJointCount; ++i) {
    x.template segment<3>(6 * i) = pose[skeleton_joint<Tree>(i)];
    for (int c = 0; c < 3; ++c) x(6 * i + 3 + c) = (i == 0 ? 0.5 : 2.0) * n01(rng);
  }
  return x;
}

Eigen::MatrixXd random_spd(std::mt19937& rng, int n, double scale) {
  std::normal_distribution<double> n01;
  Eigen::MatrixXd a(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) a(r, c) = n01(rng);
  return scale * (a * a.transpose() / n + 0.1 * Eigen::MatrixXd::Identity(n, n));
}

TEST(EulerRotation, Eq17To19EqualsZyxComposition) {
  const Eigen::Vector3d theta(0.3, -0.7, 1.9);
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(theta.z(), Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(theta.y(), Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(theta.x(), Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  EXPECT_LT((rotation_from_euler(theta) - expected).norm(), 1e-14);
  EXPECT_NEAR(quaternion_from_half_angles(half_angles(theta)).norm(), 1.0, 1e-15);  // eq. 18
}

TEST(EulerRotation, SmallAngleSinCosEqualsTheLibraryToRounding) {
  for (int k = -3000; k <= 3000; ++k) {
    const double b = k * 1e-4;  // -0.3 .. 0.3 rad: both sides of kSmallAngle
    double s = 0.0, c = 0.0;
    small_angle_sincos(b, s, c);
    ASSERT_NEAR(s, std::sin(b), 1e-16) << b;
    ASSERT_NEAR(c, std::cos(b), 2.3e-16) << b;
  }
}

// The firmware filter on `Tree` against the textbook UKF with the same parent list.
template <typename Tree>
void expect_matches_textbook(unsigned seed) {
  using TFilter = Ukf<SkeletonModel<Tree>>;
  static TFilter g_filter;  // static: ~0.3 MB
  static typename TFilter::Cov g_cov;
  std::mt19937 rng(seed);
  const UkfParams params;
  reference::TextbookUkf oracle(N, params.alpha, params.beta, params.kappa);
  g_filter.set_params(params, 1e-9);
  const double dt = 1.0 / 30;
  g_filter.model().set_dt(dt);
  const typename TFilter::State x = random_state<Tree>(rng);
  const Eigen::MatrixXd p = random_spd(rng, N, 1e-3);
  g_cov = p;
  g_filter.reset(x, g_cov);
  oracle.x = x;
  oracle.p = p;

  const Eigen::MatrixXd q = random_spd(rng, N, 1e-5);
  g_cov = q;
  g_filter.predict(g_cov);
  const std::vector<int> tree = parents<Tree>();
  oracle.predict([&](const Eigen::VectorXd& s) { return reference::skeleton_process(s, dt, tree); },
                 q);
  EXPECT_LT((g_filter.x() - oracle.x).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((g_filter.p() - oracle.p).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT(oracle.p.cwiseAbs().maxCoeff(), 1e-4);  // the comparison is not between zeros

  // Masked update: joints 4, 7 and 11 unseen.
  typename TFilter::Meas z;
  typename TFilter::MeasCov r = TFilter::MeasCov::Zero();
  typename TFilter::MeasMask mask;
  std::vector<int> seen;
  std::normal_distribution<double> n01;
  for (int i = 0; i < kJointCount; ++i) {
    const bool use = i != 4 && i != 7 && i != 11;
    if (use) seen.push_back(i);
    for (int c = 0; c < 3; ++c) {
      z(3 * i + c) = oracle.x(6 * i + c) + 0.02 * n01(rng);
      r(3 * i + c, 3 * i + c) = 4e-4 * (1 + c);
      mask[static_cast<std::size_t>(3 * i + c)] = use;
    }
  }
  Eigen::VectorXd z_seen(3 * static_cast<int>(seen.size()));
  Eigen::MatrixXd r_seen = Eigen::MatrixXd::Zero(z_seen.size(), z_seen.size());
  for (std::size_t k = 0; k < seen.size(); ++k) {
    z_seen.segment<3>(3 * static_cast<int>(k)) = z.template segment<3>(3 * seen[k]);
    r_seen.block<3, 3>(3 * static_cast<int>(k), 3 * static_cast<int>(k)) =
        r.template block<3, 3>(3 * seen[k], 3 * seen[k]);
  }
  // The sigma-point form of the firmware filter on a copy, the exact linear form on the original.
  static TFilter sigma_copy;
  sigma_copy = g_filter;
  sigma_copy.update_sigma(z, r, mask);
  g_filter.update_linear(z, r, mask);
  oracle.update([&](const Eigen::VectorXd& s) { return reference::skeleton_positions(s, seen); },
                z_seen, r_seen);
  EXPECT_LT((g_filter.x() - oracle.x).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((g_filter.p() - oracle.p).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((sigma_copy.x() - oracle.x).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((sigma_copy.p() - oracle.p).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Oracle, PredictAndUpdateMatchTextbookTo1e9) {
  expect_matches_textbook<Skeleton15Tree>(7);
}

// The tracker's own tree (rooted at the hip centre, HumanTracker): same equality.
TEST(Oracle, HipRootedTreeMatchesTextbookTo1e9) {
  expect_matches_textbook<HipRootedTree>(11);
}

TEST(Oracle, ProcessRowsDependOnlyOnTheirBlockAndEarlierOnes) {
  // The time update skips the products' zeros on this promise (Model::kDependencyBlock).
  std::mt19937 rng(5);
  const Filter::State x = random_state<Skeleton15Tree>(rng);
  constexpr int kB = Model::kDependencyBlock;
  Filter::State y0, y;
  Model::propagate(x, 0.05, y0);
  for (int row = 0; row < N; ++row) {
    Filter::State xp = x;
    xp(row) += 0.3;
    Model::propagate(xp, 0.05, y);
    const int unchanged = (row / kB) * kB;
    if (unchanged > 0) {
      EXPECT_EQ((y - y0).head(unchanged).cwiseAbs().maxCoeff(), 0.0) << row;
    }
    EXPECT_GT((y - y0).segment<kB>(unchanged).cwiseAbs().maxCoeff(), 0.0) << row;
  }
}

TEST(Oracle, AffineRowsReallyAreAffine) {
  // The time update neglects the even part of the rows the model declares affine (root, rates).
  std::mt19937 rng(3);
  const Filter::State x = random_state<Skeleton15Tree>(rng);
  Filter::State d = Filter::State::Random();
  Filter::State y0, yp, ym;
  Model::propagate(x, 0.05, y0);
  Model::propagate(x + d, 0.05, yp);
  Model::propagate(x - d, 0.05, ym);
  const Filter::State even = yp + ym - 2 * y0;
  std::array<bool, N> nonlinear{};
  for (int r : Model::kNonlinearRow) nonlinear[static_cast<std::size_t>(r)] = true;
  for (int r = 0; r < N; ++r) {
    if (!nonlinear[static_cast<std::size_t>(r)]) {
      EXPECT_NEAR(even(r), 0.0, 1e-12) << r;
    }
  }
}

}  // namespace
}  // namespace aca::tracking
