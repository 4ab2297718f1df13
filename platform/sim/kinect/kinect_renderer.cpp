#include "platform/sim/kinect/kinect_renderer.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>

#include "core/kinect_disparity.hpp"
#include "platform/sim/kinect/ray_cast.hpp"

namespace aca::sim {

namespace {

constexpr double kNearClipM = 0.05;  // nearer parts of a primitive are not drawn at all
static_assert(kMiss == KinectRenderer::kNoSurfaceM);

// Nearest positive hit of a ray (origin, dir) with a plane or an axis-aligned box, or kMiss.
double hit_plane(const Plane& plane, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) {
  const double denom = plane.normal_base.dot(dir);
  if (std::fabs(denom) < 1e-12) return kMiss;
  const double t = plane.normal_base.dot(plane.point_base_m - origin) / denom;
  return t > 0.0 ? t : kMiss;
}

double hit_box(const Box& box, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) {
  double t_in = -1e30;
  double t_out = 1e30;
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(dir[i]) < 1e-12) {
      if (origin[i] < box.min_base_m[i] || origin[i] > box.max_base_m[i]) return kMiss;
      continue;
    }
    double t0 = (box.min_base_m[i] - origin[i]) / dir[i];
    double t1 = (box.max_base_m[i] - origin[i]) / dir[i];
    if (t0 > t1) std::swap(t0, t1);
    t_in = std::max(t_in, t0);
    t_out = std::min(t_out, t1);
  }
  return (t_in <= t_out && t_in > 0.0) ? t_in : kMiss;
}

bool is_jump(float za, float zb) {
  return std::fabs(za - zb) >
         KinectRenderer::kEdgeJumpM + KinectRenderer::kEdgeJumpRel * std::min(za, zb);
}

// Calls fn(c0, c1) for the parts of [col0, col1) outside the row's done span [done0, done1),
// then grows the done span by them when the two form one interval (else keeps the longer one).
// Work handed out twice would only be repeated, never changed (a ray cast or an edge test gives
// the same answer again): skipping it changes no pixel.
template <class Fn>
void for_new_columns(int col0, int col1, int& done0, int& done1, const Fn& fn) {
  if (col0 >= col1) return;
  const bool none = done0 >= done1;
  if (none || col1 < done0 || col0 > done1) {
    fn(col0, col1);
    if (none || col1 - col0 > done1 - done0) {
      done0 = col0;
      done1 = col1;
    }
    return;
  }
  if (col0 < done0) fn(col0, done0);
  if (col1 > done1) fn(done1, col1);
  done0 = std::min(done0, col0);
  done1 = std::max(done1, col1);
}

}  // namespace

KinectRenderer::KinectRenderer(KinectResolution resolution, const KinectBackground& background,
                               const Eigen::Isometry3d& base_from_kinect, std::uint64_t seed)
    : k_(kinect_intrinsics(resolution)), background_(background), rng_(seed) {
  for (int raw = 0; raw < static_cast<int>(raw_to_mm_lut_.size()); ++raw) {
    const double mm = raw_to_mm(static_cast<std::uint16_t>(raw));
    raw_to_mm_lut_[raw] = static_cast<std::uint16_t>(std::min(std::lround(mm), 65535L));
  }
  for (int col = 0; col < k_.width; ++col) ray_x_[col] = static_cast<float>((col - k_.cx) / k_.fx);
  for (int row = 0; row < k_.height; ++row) ray_y_[row] = static_cast<float>((row - k_.cy) / k_.fy);
  set_pose(base_from_kinect);
}

void KinectRenderer::set_pose(const Eigen::Isometry3d& base_from_kinect) {
  base_from_kinect_ = base_from_kinect;
  kinect_from_base_ = base_from_kinect.inverse();
  precompute_background();
}

void KinectRenderer::set_background(const KinectBackground& background) {
  background_ = background;
  precompute_background();
}

void KinectRenderer::precompute_background() {
  const Eigen::Vector3d origin = base_from_kinect_.translation();
  const Eigen::Matrix3d rotation = base_from_kinect_.linear();
  for (int row = 0; row < k_.height; ++row) {
    for (int col = 0; col < k_.width; ++col) {
      const Eigen::Vector3d dir = rotation * Eigen::Vector3d(ray_x_[col], ray_y_[row], 1.0);
      double t = kMiss;
      for (int i = 0; i < background_.plane_count; ++i)
        t = std::min(t, hit_plane(background_.planes[i], origin, dir));
      for (int i = 0; i < background_.box_count; ++i)
        t = std::min(t, hit_box(background_.boxes[i], origin, dir));
      z_[row * k_.width + col] = static_cast<float>(t);  // dir has z = 1: t is the depth
    }
  }
  std::fill(drop_.begin(), drop_.end(), std::uint8_t{0});
  mark_edges(Rect{0, 0, k_.width, k_.height}, false);
  for (int i = 0; i < pixel_count(); ++i) model_[i] = pixel_model(z_[i], drop_[i] != 0);
  std::copy_n(z_.begin(), pixel_count(), background_z_.begin());
  std::copy_n(drop_.begin(), pixel_count(), background_drop_.begin());
  std::copy_n(model_.begin(), pixel_count(), background_model_.begin());
  std::fill(dirty_col0_.begin(), dirty_col0_.end(), k_.width);
  std::fill(dirty_col1_.begin(), dirty_col1_.end(), 0);
}

KinectRenderer::PixelModel KinectRenderer::pixel_model(float z_m, bool dropped) {
  if (dropped || !(z_m >= kMinRangeM && z_m <= kMaxRangeM)) {
    return PixelModel{static_cast<float>(kRawNoReading), 0.0f};
  }
  // d0 = (C0 - 1/z) / 0.00307 and sigma_d = sigma_z * |dd/dz| = sigma_z / (0.00307 z^2).
  const double step = -kDisparityC1;
  const double z = z_m;
  return PixelModel{static_cast<float>((kDisparityC0 - 1.0 / z) / step),
                    static_cast<float>(kinect_sigma_z_m(z) / (step * z * z))};
}

void KinectRenderer::mark_dirty(const Rect& rect) {
  for (int row = rect.row0; row < rect.row1; ++row) {
    dirty_col0_[row] = std::min(dirty_col0_[row], rect.col0);
    dirty_col1_[row] = std::max(dirty_col1_[row], rect.col1);
  }
}

void KinectRenderer::restore_dirty_rows() {
  for (int row = 0; row < k_.height; ++row) {
    const int col0 = dirty_col0_[row];
    const int n = dirty_col1_[row] - col0;
    if (n <= 0) continue;
    const int i = row * k_.width + col0;
    std::copy_n(&background_z_[i], n, &z_[i]);
    std::copy_n(&background_drop_[i], n, &drop_[i]);
    std::copy_n(&background_model_[i], n, &model_[i]);
    dirty_col0_[row] = k_.width;
    dirty_col1_[row] = 0;
  }
}

void KinectRenderer::update_dirty_models() {
  for (int row = 0; row < k_.height; ++row) {
    for (int i = row * k_.width + dirty_col0_[row]; i < row * k_.width + dirty_col1_[row]; ++i) {
      // Only pixels a primitive or its edge changed; the rest still hold the background's.
      if (z_[i] != background_z_[i] || drop_[i] != background_drop_[i]) {
        model_[i] = pixel_model(z_[i], drop_[i] != 0);
      }
    }
  }
}

KinectRenderer::Rect KinectRenderer::screen_rect(const Eigen::Vector3d& a_kinect,
                                                 const Eigen::Vector3d& b_kinect,
                                                 double radius_m) const {
  // The primitive lies in the box around its segment grown by the radius; the box's image lies
  // in the hull of its projected corners, whose extremes are at the near or far z.
  const Eigen::Vector3d lo = a_kinect.cwiseMin(b_kinect).array() - radius_m;
  const Eigen::Vector3d hi = a_kinect.cwiseMax(b_kinect).array() + radius_m;
  if (hi.z() < kNearClipM) return Rect{};
  const double z_near = std::max(lo.z(), kNearClipM);
  const double z_far = hi.z();
  const double u_min = k_.fx * std::min(lo.x() / z_near, lo.x() / z_far) + k_.cx;
  const double u_max = k_.fx * std::max(hi.x() / z_near, hi.x() / z_far) + k_.cx;
  const double v_min = k_.fy * std::min(lo.y() / z_near, lo.y() / z_far) + k_.cy;
  const double v_max = k_.fy * std::max(hi.y() / z_near, hi.y() / z_far) + k_.cy;
  auto clamp_index = [](double v, int limit) {
    return static_cast<int>(std::clamp(v, 0.0, static_cast<double>(limit)));
  };
  return Rect{clamp_index(std::ceil(u_min), k_.width), clamp_index(std::ceil(v_min), k_.height),
              clamp_index(std::floor(u_max) + 1.0, k_.width),
              clamp_index(std::floor(v_max) + 1.0, k_.height)};
}

template <class Fn>
void KinectRenderer::for_each_rect(const Eigen::Vector3d& a_kinect, const Eigen::Vector3d& b_kinect,
                                   double radius_m, const Fn& fn) const {
  // A long oblique link has a big, mostly empty bounding rectangle. Cut the segment into pieces
  // about as long as the primitive is thick on screen: the pieces' capsules cover the primitive
  // (capsule or cylinder), and their rectangles hug it.
  const Rect whole = screen_rect(a_kinect, b_kinect, radius_m);
  if (whole.empty()) return;
  const double z_near = std::max(std::min(a_kinect.z(), b_kinect.z()), kNearClipM);
  const double thickness_px = 2.0 * radius_m * k_.fx / z_near + 4.0;
  const double length_px = std::max(whole.col1 - whole.col0, whole.row1 - whole.row0);
  const int pieces = std::clamp(static_cast<int>(length_px / thickness_px), 1, kMaxPieces);
  if (pieces == 1) {
    fn(whole);
    return;
  }
  const Eigen::Vector3d step = (b_kinect - a_kinect) / pieces;
  for (int i = 0; i < pieces; ++i) {
    const Rect rect = screen_rect(a_kinect + step * i, a_kinect + step * (i + 1), radius_m);
    if (!rect.empty()) fn(rect);
  }
}

template <class Hit>
void KinectRenderer::raster(const Eigen::Vector3d& a_base, const Eigen::Vector3d& b_base,
                            double radius_m, const Hit& make_hit) {
  const Eigen::Vector3d a_kinect = kinect_from_base_ * a_base;
  const Eigen::Vector3d b_kinect = kinect_from_base_ * b_base;
  const auto hit = make_hit(a_kinect, b_kinect, radius_m);
  // A primitive's pieces' rectangles overlap: each pixel is cast once per primitive.
  clear_done_spans();
  for_each_rect(a_kinect, b_kinect, radius_m, [&](const Rect& rect) {
    mark_dirty(rect);
    for (int row = rect.row0; row < rect.row1; ++row) {
      const float y = ray_y_[row];
      float* z_row = &z_[row * k_.width];
      std::uint8_t* drop_row = &drop_[row * k_.width];
      int col0 = rect.col0;
      int col1 = rect.col1;
      hit.narrow_row_span(y, k_.fx, k_.cx, &col0, &col1);
      for_new_columns(col0, col1, done_col0_[row], done_col1_[row], [&](int c0, int c1) {
        // A packet of pixels at a time; the last packet's lanes past c1 are cast and ignored.
        for (int col = c0; col < c1; col += kRayLanes) {
          std::array<float, kRayLanes> t;
          pk::pstoreu(t.data(), hit(pk::ploadu<RayPacket>(&ray_x_[col]), y));
          const int lanes = std::min(kRayLanes, c1 - col);
          for (int k = 0; k < lanes; ++k) {
            if (t[k] < z_row[col + k]) {  // nearer: the background's edge mark no longer applies
              z_row[col + k] = t[k];
              drop_row[col + k] = 0;
            }
          }
        }
      });
    }
  });
}

void KinectRenderer::clear_done_spans() {
  std::fill_n(done_col0_.begin(), k_.height, 0);
  std::fill_n(done_col1_.begin(), k_.height, 0);
}

void KinectRenderer::draw(const Capsule& capsule) {
  raster(capsule.a_base_m, capsule.b_base_m, capsule.radius_m,
         [](const auto& a, const auto& b, double r) { return CapsuleRay(a, b, r); });
}

void KinectRenderer::draw(const Cylinder& cylinder) {
  raster(cylinder.a_base_m, cylinder.b_base_m, cylinder.radius_m,
         [](const auto& a, const auto& b, double r) { return CylinderRay(a, b, r); });
}

template <class Primitive>
void KinectRenderer::mark_edges_around(const Primitive& p) {
  for_each_rect(kinect_from_base_ * p.a_base_m, kinect_from_base_ * p.b_base_m, p.radius_m,
                [this](const Rect& rect) { mark_edges(rect, true); });
}

void KinectRenderer::mark_edges(Rect rect, bool skip_done) {
  // A changed pixel can make an edge with its left or upper neighbour too: grow by one.
  rect.col0 = std::max(rect.col0 - 1, 0);
  rect.row0 = std::max(rect.row0 - 1, 0);
  rect.col1 = std::min(rect.col1 + 1, k_.width);  // the right and lower neighbours change too
  rect.row1 = std::min(rect.row1 + 1, k_.height);
  mark_dirty(rect);
  for (int row = rect.row0; row < rect.row1; ++row) {
    if (!skip_done) {
      mark_edges_in_row(row, rect.col0, rect.col1);
      continue;
    }
    for_new_columns(rect.col0, rect.col1, done_col0_[row], done_col1_[row],
                    [&](int c0, int c1) { mark_edges_in_row(row, c0, c1); });
  }
}

// Pixels [col0, col1) of the row against their right and lower neighbours.
void KinectRenderer::mark_edges_in_row(int row, int col0, int col1) {
  const int w = k_.width;
  const float* z = &z_[row * w];
  std::uint8_t* drop = &drop_[row * w];
  const bool has_below = row + 1 < k_.height;
  for (int col = col0; col < col1; ++col) {
    if (col + 1 < w && is_jump(z[col], z[col + 1])) drop[col] = drop[col + 1] = 1;
    if (has_below && is_jump(z[col], z[col + w])) drop[col] = drop[col + w] = 1;
  }
}

template <int block>
void KinectRenderer::apply_sensor_model(std::span<std::uint16_t> out_mm) {
  // Branch-free per pixel: noisy disparity, rounded; no-reading pixels have d0 = 2047 and no
  // noise, and the lookup table maps 2047 (and every raw value without a depth) to 0. Each
  // reading fills its block x block square of the output (block 2: the 640x480 frame of a
  // 320x240 rendering, written here rather than in a second pass over a copy).
  const int w = k_.width;
  const int out_w = w * block;
  for (int row = 0; row < k_.height; ++row) {
    const PixelModel* model = &model_[static_cast<std::size_t>(row * w)];
    std::uint16_t* out = &out_mm[static_cast<std::size_t>(row * block * out_w)];
    for (int col = 0; col < w; col += 4) {  // width is a multiple of 4: one 64-bit draw per 4
      const std::uint64_t bits = rng_.next();
      for (int j = 0; j < 4; ++j) {
        const PixelModel& m = model[col + j];
        const float d =
            m.d0 + 0.5f + m.sigma_d * normal_[static_cast<std::uint32_t>(bits >> (16 * j))];
        const int raw = std::min(static_cast<int>(d), int{kRawNoReading});
        const std::uint16_t mm = raw_to_mm_lut_[static_cast<std::size_t>(raw)];
        for (int b = 0; b < block; ++b) out[(col + j) * block + b] = mm;
      }
    }
    for (int b = 1; b < block; ++b) std::copy_n(out, out_w, out + b * out_w);
  }
}

void KinectRenderer::render(const KinectScene& scene, std::span<std::uint16_t> out_mm, int block) {
  assert((block == 1 || block == 2) &&
         static_cast<int>(out_mm.size()) >= pixel_count() * block * block);
  restore_dirty_rows();
  for (const Capsule& capsule : scene.capsules) draw(capsule);
  for (const Cylinder& cylinder : scene.cylinders) draw(cylinder);
  // Edges only once every primitive is in: a later one may cover an earlier one's silhouette.
  // Each pixel's edge test once, however many primitives' rectangles hold it.
  clear_done_spans();
  for (const Capsule& capsule : scene.capsules) mark_edges_around(capsule);
  for (const Cylinder& cylinder : scene.cylinders) mark_edges_around(cylinder);
  update_dirty_models();
  if (block == 2) {
    apply_sensor_model<2>(out_mm);
  } else {
    apply_sensor_model<1>(out_mm);
  }
}

}  // namespace aca::sim
