// The UKF's update with arbitrary measurements: the synthetic walker's frames, each edited by the
// input (time step, which joints are visible and how confident, joints replaced by arbitrary
// doubles: NaN, inf, 1e300, outliers). The estimate never holds a NaN and the covariance stays
// symmetric positive definite.
#include <Eigen/Cholesky>
#include <cmath>
#include <random>

#include "firmware/common/camera_pose.hpp"
#include "firmware/tracking/human_tracker.hpp"
#include "tests/fuzz/fuzz_entries.hpp"
#include "tests/firmware/tracking/synthetic_skeleton.hpp"

namespace aca::fuzz {
namespace {

HumanTracker g_tracker;  // ~0.5 MB: static, as in the firmware
constexpr int kMaxFrames = 48;

bool covariance_is_spd() {
  const auto& p = g_tracker.tracker().filter().p();
  if (!p.allFinite()) return false;
  const double scale = p.cwiseAbs().maxCoeff();
  if ((p - p.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) return false;
  const Eigen::MatrixXd dynamic = p;
  return dynamic.llt().info() == Eigen::Success;
}

}  // namespace

int ukf(const std::uint8_t* data, std::size_t size) {
  Bytes input(data, size);
  const Eigen::Isometry3d pose = base_from_kinect(CameraMount{});
  g_tracker.configure(TrackingConfig{}, pose);
  TimeNs t = 0;
  for (int frame = 0; frame < kMaxFrames && !input.empty(); ++frame) {
    // Time step: 0-255 ms, or (top bit) a jump of up to 65 s, or (0xFF) backwards.
    const auto step = input.take<std::uint8_t>();
    t += step == 0xFF    ? -33 * kNsPerMs
         : (step & 0x80) ? static_cast<TimeNs>(step & 0x7F) * 512 * kNsPerMs
                         : static_cast<TimeNs>(step) * kNsPerMs;
    SkeletonMeasurement m;
    m.time_ns = t;
    m.sequence = static_cast<std::uint32_t>(frame);
    m.person_detected = true;
    const auto truth = test::walker_pose(to_seconds(t));
    const auto visible = input.take<std::uint16_t>();
    const auto edited = input.take<std::uint16_t>();
    for (std::size_t i = 0; i < kJointCount; ++i) {
      m.joint_kinect_m[i] = truth[i];
      m.visible[i] = (visible >> i & 1) != 0;
      m.confidence[i] = static_cast<float>(input.take<std::uint8_t>()) / 255.0f;
      if ((edited >> i & 1) != 0) {
        for (int k = 0; k < 3; ++k) m.joint_kinect_m[i][k] = input.take<double>();
      }
    }
    const auto mode = input.take<std::uint8_t>();
    if ((mode & 1) != 0) {
      g_tracker.begin_update(m);
      g_tracker.finish_update();
    } else {
      g_tracker.update(m);
    }
    const HumanEstimate& e = g_tracker.predict_to(t + static_cast<TimeNs>(mode >> 1) * kNsPerMs);
    for (std::size_t i = 0; i < kJointCount; ++i) {
      require(e.joint_base_m[i].allFinite() && e.velocity_base_mps[i].allFinite(),
              "finite estimate");
      require(e.joint_cov_base_m2[i].allFinite(), "finite joint covariance");
    }
    // P means something only while a person is tracked (never initialised: no usable joint yet).
    if (g_tracker.tracker().tracked())
      require(covariance_is_spd(), "P symmetric positive definite while tracking");
  }
  return 0;
}

}  // namespace aca::fuzz
