#pragma once
// The 15-joint skeleton of one person candidate, from its depth points alone (first-detection
// initialisation; no model fit yet, see docs/perception.md for the method and its limits):
//  - body axes: up from gravity (config), lateral = camera x made horizontal, forward = away;
//  - stature from the blob's extent along up when both ends are in the image, else assumed;
//  - head = centroid of the top of the blob; shoulder centre and hip centre = centroids of
//    horizontal bands at anthropometric fractions of the stature (Drillis-Contini), shoulders
//    and hips at fixed lateral offsets from them; the person is assumed to face the camera
//    (their right = camera -x);
//  - wrists = the points of each side farthest from that side's shoulder within arm's reach;
//    feet = centroids of the bottom of each side; elbows and knees interpolated.
// Confidences say which of these are observed (an extended hand, a head in the image) and which
// are guessed (a hand against the body, feet below the image).
#include <array>
#include <cstdint>

#include "core/skeleton.hpp"
#include "firmware/perception/segmentation.hpp"

namespace aca::perception {

class SkeletonFit {
 public:
  // Fills joints, confidence and visible of out (not its time, sequence or person_detected).
  // stature_m: the person's estimated stature (person_track.hpp), assumed when an end of the
  // blob is outside the image; <= 0: config.default_stature_m.
  void fit(const std::array<std::uint16_t, kGridCells>& depth_mm,
           const std::array<std::uint16_t, kGridCells>& labels, const Component& person,
           const GridRays& rays, const BodyFrame& body, const PerceptionConfig& config,
           SkeletonMeasurement& out, float stature_m = 0.0f);

 private:
  struct BodyPoint {
    float h, s, f;  // along up, lateral, forward, relative to the centroid (m)
  };
  struct Band {
    float h_lo, h_hi;  // along up
    float s_lo, s_hi;  // lateral
  };
  // Mean of the points inside band; false when there are none.
  bool mean_in(const Band& band, BodyPoint& mean) const;
  // The point of side (sign -1 right, +1 left) farthest from `from` within reach, outside the
  // central band |s - s0| <= inner; false when there is none.
  bool farthest(const BodyPoint& from, float reach, float s0, float inner, float sign, float h_min,
                BodyPoint& best) const;

  std::array<BodyPoint, kGridCells> points_;
  int count_;
};

}  // namespace aca::perception
