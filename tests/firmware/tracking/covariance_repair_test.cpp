// The UKF's covariance repair (Ukf::factor_covariance): a covariance that fails its Cholesky
// factorisation gets jitter on the diagonal (spd_repairs), and one that jitter cannot save is
// reset to its diagonal (spd_resets). The 10^7-step soak never needed either (docs/
// reliability.md), so this is where the path is tested.
#include <gtest/gtest.h>

#include "firmware/tracking/skeleton_model.hpp"
#include "firmware/tracking/ukf.hpp"

namespace aca::tracking {
namespace {

using Filter = Ukf<SkeletonModel<Skeleton15Tree>>;

Filter& filter() {
  static Filter f;  // static: the 90-state filter's workspaces
  f.set_params(UkfParams{}, 1e-9);
  return f;
}

bool factors(const Filter::Cov& p) {
  static Filter::Cov l;
  l = p;
  return cholesky_lower_in_place(l);
}

TEST(CovarianceRepair, SlightlyIndefiniteGetsJitter) {
  Filter& f = filter();
  static Filter::Cov p;
  p = 1e-2 * Filter::Cov::Identity();
  p(3, 3) = -1e-12;  // rounding-sized: the jitter's first step covers it
  f.reset(Filter::State::Zero(), p);
  const auto before = f.counters();
  const Filter::Cov& l = f.factor_covariance();
  EXPECT_EQ(f.counters().spd_repairs, before.spd_repairs + 1);
  EXPECT_EQ(f.counters().spd_resets, before.spd_resets);
  EXPECT_TRUE(factors(f.p()));
  EXPECT_LT((l * l.transpose() - f.p()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(f.p()(3, 3), 0.0);
  EXPECT_NEAR(f.p()(0, 0), 1e-2, 1e-6);  // the rest barely moved
}

TEST(CovarianceRepair, BadlyBrokenIsResetToItsDiagonal) {
  Filter& f = filter();
  static Filter::Cov p;
  p = Filter::Cov::Identity();
  p(5, 5) = -1.0;  // far beyond 1 % of the mean diagonal
  p(5, 6) = p(6, 5) = 0.5;
  f.reset(Filter::State::Zero(), p);
  const auto before = f.counters();
  f.factor_covariance();
  EXPECT_EQ(f.counters().spd_resets, before.spd_resets + 1);
  EXPECT_TRUE(factors(f.p()));
  EXPECT_DOUBLE_EQ(f.p()(5, 5), 1.0);  // |diagonal|
  EXPECT_EQ(f.p()(5, 6), 0.0);
}

TEST(CovarianceRepair, ASoundCovarianceIsLeftAlone) {
  Filter& f = filter();
  static Filter::Cov p;
  p = 0.5 * Filter::Cov::Identity();
  f.reset(Filter::State::Zero(), p);
  const auto before = f.counters();
  f.factor_covariance();
  EXPECT_EQ(f.counters().spd_repairs, before.spd_repairs);
  EXPECT_EQ(f.p(), p);
}

}  // namespace
}  // namespace aca::tracking
