#pragma once
// Simulated Kinect v1 depth renderer: ray-casts the static background once per camera pose and
// the moving primitives (arm capsules, human cylinders) every frame, inside each primitive's
// screen-space bounding rectangle only, then applies the sensor model:
//   - readings only where the true depth z lies in [0.8 m, 4.0 m] (nearer or farther: kNoDepth);
//   - axial noise sigma_z(z) of Nguyen et al. 2012 (noise.hpp), drawn in disparity space;
//   - 11-bit disparity quantisation (core/kinect_disparity.hpp), output in mm;
//   - no reading on both pixels of every depth discontinuity (silhouette edges).
// Depth is z along the optical axis (not the ray length), as the Kinect reports it.
// All buffers are members (about 3 MB): allocate the renderer once at boot; render() never
// touches the heap. Same seed and same sequence of scenes -> byte-identical frames.
#include <array>
#include <cstdint>
#include <span>

#include <Eigen/Geometry>

#include "core/kinect_intrinsics.hpp"
#include "platform/sim/kinect/background.hpp"
#include "platform/sim/kinect/noise.hpp"
#include "platform/sim/kinect/primitives.hpp"
#include "platform/sim/kinect/ray_cast.hpp"

namespace aca::sim {

// What moves in front of the camera this frame, in the base frame.
struct KinectScene {
  std::span<const Capsule> capsules;
  std::span<const Cylinder> cylinders;
};

class KinectRenderer {
 public:
  static constexpr int kMaxPixels = 640 * 480;
  static constexpr float kMinRangeM = 0.8f;
  static constexpr float kMaxRangeM = 4.0f;
  // Neighbouring pixels whose true depths differ by more than kEdgeJumpM + kEdgeJumpRel * z are a
  // silhouette edge: both lose their reading. Loose enough that a floor seen at a grazing angle
  // at 4 m (about 20 mm per pixel) stays whole.
  static constexpr float kEdgeJumpM = 0.05f;
  static constexpr float kEdgeJumpRel = 0.03f;
  // True depth of a pixel that sees no surface at all.
  static constexpr float kNoSurfaceM = 1.0e6f;

  KinectRenderer(KinectResolution resolution, const KinectBackground& background,
                 const Eigen::Isometry3d& base_from_kinect, std::uint64_t seed);

  // Both recompute the background depth and its edge mask (a few ms: not per frame).
  void set_pose(const Eigen::Isometry3d& base_from_kinect);
  void set_background(const KinectBackground& background);
  void reseed(std::uint64_t seed) { rng_.reseed(seed); }

  // Renders one frame: out_mm holds width*height depths in mm, row-major, 0 = no reading; with
  // block 2 each reading fills a 2x2 square of an image twice as wide and high (1 or 2).
  void render(const KinectScene& scene, std::span<std::uint16_t> out_mm, int block = 1);

  const KinectIntrinsics& intrinsics() const { return k_; }
  int pixel_count() const { return k_.width * k_.height; }
  // Noise-free depth (m) of pixel (col, row) in the last render, before range limits and dropout.
  float true_depth_m(int col, int row) const { return z_[row * k_.width + col]; }
  // Whether pixel (col, row) lost its reading to a silhouette edge in the last render.
  bool edge_dropped(int col, int row) const { return drop_[row * k_.width + col] != 0; }

 private:
  struct Rect {
    int col0 = 0, row0 = 0, col1 = 0, row1 = 0;  // [col0, col1) x [row0, row1)
    bool empty() const { return col0 >= col1 || row0 >= row1; }
  };
  Rect screen_rect(const Eigen::Vector3d& a_kinect, const Eigen::Vector3d& b_kinect,
                   double radius_m) const;
  static constexpr int kMaxPieces = 16;
  template <class Fn>
  void for_each_rect(const Eigen::Vector3d& a_kinect, const Eigen::Vector3d& b_kinect,
                     double radius_m, const Fn& fn) const;
  template <class Hit>
  void raster(const Eigen::Vector3d& a_base, const Eigen::Vector3d& b_base, double radius_m,
              const Hit& make_hit);
  void draw(const Capsule& capsule);
  void draw(const Cylinder& cylinder);
  template <class Primitive>
  void mark_edges_around(const Primitive& primitive);
  // skip_done: leave out the columns of each row's done span, and add the rest to it.
  void mark_edges(Rect rect, bool skip_done);
  void mark_edges_in_row(int row, int col0, int col1);
  void clear_done_spans();
  // Sensor-model inputs of a pixel: ideal disparity and its noise, or d0 = 2047 (no reading).
  struct PixelModel {
    float d0 = 0.0f;
    float sigma_d = 0.0f;
  };
  static PixelModel pixel_model(float z_m, bool dropped);
  void mark_dirty(const Rect& rect);
  void restore_dirty_rows();
  void update_dirty_models();
  template <int block>
  void apply_sensor_model(std::span<std::uint16_t> out_mm);
  void precompute_background();

  KinectIntrinsics k_;
  KinectBackground background_;
  Eigen::Isometry3d base_from_kinect_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d kinect_from_base_ = Eigen::Isometry3d::Identity();
  Xoshiro256 rng_;
  NormalTable normal_;
  std::array<std::uint16_t, 2048> raw_to_mm_lut_{};  // rounded mm of each raw value, 0 = none
  // (col - cx) / fx; padded for the ray casts' last packet of a row
  std::array<float, 640 + kRayLanes> ray_x_{};
  std::array<float, 480> ray_y_{};  // (row - cy) / fy
  // The background's true depth, edge mask and sensor-model inputs, once per pose. Each frame
  // works on copies and puts back only the rows' column spans the primitives touched.
  std::array<float, kMaxPixels> background_z_{};
  std::array<std::uint8_t, kMaxPixels> background_drop_{};
  std::array<PixelModel, kMaxPixels> background_model_{};
  std::array<float, kMaxPixels> z_{};
  std::array<std::uint8_t, kMaxPixels> drop_{};
  std::array<PixelModel, kMaxPixels> model_{};
  std::array<int, 480> dirty_col0_{};  // per row: columns [col0, col1) differ from background
  std::array<int, 480> dirty_col1_{};
  std::array<int, 480> done_col0_{};  // per row: columns [col0, col1) already cast, or tested for
  std::array<int, 480> done_col1_{};  // edges (for_new_columns in the .cpp)
};

}  // namespace aca::sim
