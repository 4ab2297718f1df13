// The renderer's depth noise on a flat wall facing the camera at 1, 2 and 3 m against the model
// sigma_z = 1.2 mm + 1.9 mm (z - 0.4 m)^2 (Nguyen et al. 2012) plus 11-bit quantisation.
//
// Every pixel of the wall has the same true depth z, so every pixel's reading follows the same
// law: the normal N(d0, sigma_d) in disparity, rounded to an integer, then mapped to mm. The
// expected standard deviation of that law is computed here exactly, independently of the
// renderer (erf, not its lookup tables), and the measured one over 307200 pixels must match it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/kinect_disparity.hpp"
#include "tests/platform/sim/kinect/kinect_test_scenes.hpp"

namespace aca::sim {
namespace {

struct Moments {
  double mean_mm = 0.0;
  double std_mm = 0.0;
};

double normal_cdf(double x) {
  return 0.5 * std::erfc(-x / std::sqrt(2.0));
}

Moments expected_quantised_moments(double z_m) {
  const double step = -kDisparityC1;
  const double d0 = (kDisparityC0 - 1.0 / z_m) / step;
  const double sigma_d = (1.2e-3 + 1.9e-3 * (z_m - 0.4) * (z_m - 0.4)) / (step * z_m * z_m);
  double sum = 0.0;
  double sum_sq = 0.0;
  for (int k = static_cast<int>(d0) - 20; k <= static_cast<int>(d0) + 20; ++k) {
    const double p = normal_cdf((k + 0.5 - d0) / sigma_d) - normal_cdf((k - 0.5 - d0) / sigma_d);
    const double mm = std::round(raw_to_mm(static_cast<std::uint16_t>(k)));
    sum += p * mm;
    sum_sq += p * mm * mm;
  }
  return {sum, std::sqrt(sum_sq - sum * sum)};
}

Moments measured_moments(double z_m, std::uint64_t seed) {
  auto r = test::make_renderer(test::wall_at(z_m), seed);
  std::vector<std::uint16_t> img(r->pixel_count());
  r->render(KinectScene{}, img);
  double sum = 0.0;
  double sum_sq = 0.0;
  for (std::uint16_t v : img) {
    EXPECT_NE(v, hal::kNoDepth);
    sum += v;
    sum_sq += static_cast<double>(v) * v;
  }
  const double n = static_cast<double>(img.size());
  const double mean = sum / n;
  return {mean, std::sqrt(sum_sq / n - mean * mean)};
}

TEST(KinectNoise, FlatWallAt1_2_3mMatchesModelWithQuantisation) {
  for (double z_m : {1.0, 2.0, 3.0}) {
    const double model_mm = kinect_sigma_z_m(z_m) * 1000.0;
    const double step_mm = -kDisparityC1 * z_m * z_m * 1000.0;
    const Moments expected = expected_quantised_moments(z_m);
    const Moments measured = measured_moments(z_m, 11);
    std::printf(
        "wall %.1f m: measured std %.2f mm, model sigma_z %.2f mm, model + quantisation "
        "%.2f mm (step %.1f mm), mean error %+.2f mm\n",
        z_m, measured.std_mm, model_mm, expected.std_mm, step_mm, measured.mean_mm - z_m * 1000.0);
    EXPECT_NEAR(measured.std_mm, expected.std_mm, 0.02 * expected.std_mm) << "z " << z_m;
    EXPECT_NEAR(measured.mean_mm, expected.mean_mm, 0.02 * expected.std_mm) << "z " << z_m;
    // Quantisation can only add to the model's noise, by at most about a step.
    EXPECT_GT(measured.std_mm, 0.9 * model_mm);
    EXPECT_LT(measured.std_mm, model_mm + step_mm);
  }
}

// The model is range dependent: the std must grow roughly with z^2, so a renderer with a
// constant noise (or none) fails here even if it got one distance right.
TEST(KinectNoise, NoiseGrowsWithRange) {
  const double s1 = measured_moments(1.0, 3).std_mm;
  const double s3 = measured_moments(3.0, 3).std_mm;
  EXPECT_GT(s3, 5.0 * s1);
}

}  // namespace
}  // namespace aca::sim
