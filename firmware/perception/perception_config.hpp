#pragma once
// Tunables of the depth perception pipeline (defaults documented in docs/perception.md).
#include <Eigen/Core>

namespace aca::perception {

// Background learning takes at most this many frames (about 5.5 minutes at 30 Hz).
inline constexpr int kMaxLearnFrames = 10000;
// The Kinect's depth stream rate: perception's times are in frames of it.
inline constexpr float kFrameRateHz = 30.0f;

// People who vanish from the view near the arm (hidden_people.hpp).
struct HiddenPeopleConfig {
  // A reading not found again within this distance of the arm is held (the reaction chain's
  // entry distance, docs/suites.md: D_HR_min + S_p at 1.6 m/s + one frame = 0.893 m).
  float hold_within_m = 0.9f;
  // Where a person can be a frame later: the nearest point of his body moves over its surface
  // (a body cylinder's radius, the position-only player's 0.3 m) plus walking at speed_mps.
  float body_radius_m = 0.3f;
  float speed_mps = 1.6f;  // ISO 13855 K, as for every untracked person
  // A reading this much farther than a held person's point: the camera sees past his place
  // (twice the disparity step at 4 m, 2 x 0.049 m).
  float see_past_margin_m = 0.1f;
};

struct PerceptionConfig {
  // Background: the first learn_frames frames are taken as the empty scene.
  int learn_frames = 30;           // 1..kMaxLearnFrames
  float background_alpha = 0.02f;  // per-frame update weight of background cells
  // Foreground that is no person and stays put this long (an object put down) becomes
  // background; until then it is an obstacle. At the Kinect's kFrameRateHz.
  float absorb_after_s = 30.0f;
  float min_margin_mm = 80.0f;       // a reading this much in front of the background is foreground
  float sigma_factor = 3.0f;         // ... or this many background standard deviations
  float quantisation_factor = 4.0f;  // ... or this many disparity steps, whichever is largest
  // A stored background (stored_background.hpp) is checked against the first check_frames
  // frames: a share of the compared cells above scene_shift_share reading farther than it (by
  // the same margins) is a moved camera or a changed cell, and the background is refused. After
  // that (or after learning) a frame over the share is a bumped camera: perception stops.
  int check_frames = 10;
  // Tuned on: the walk-in recording's noise floor against its own empty frames, 0.01 % (0.04 %
  // at most with the person in view), and the shares of shifted views (real: 0.6 % at 1 degree,
  // 1.4 % at 2, 6 % at 3; the simulated cell, mostly floor and walls: 2 % at 3 degrees).
  float scene_shift_share = 0.005f;
  // A frame whose cells are nearer than the background in this share of the grid: something in
  // front of the lens (the view of the cell is blocked).
  float view_blocked_share = 0.6f;
  // Without a stored background, learning never takes a person in: a reading is confirmed
  // scenery, learned at once, when it lies outside the cell's fence (a box in the robot's base
  // frame, [commissioning] cell_min_base_m / cell_max_base_m) or on its floor (within
  // floor_margin_m of the fence's lower face); other readings are learned during learning only
  // where no person candidate stands, and afterwards only as lasting changes (absorb_after_s).
  Eigen::Vector3f fence_min_base_m{-1.5f, -1.5f, 0.0f};
  Eigen::Vector3f fence_max_base_m{1.5f, 1.5f, 2.0f};
  float floor_margin_m = 0.05f;
  // ... where no person candidate stands that is this tall along up, or cut off by the image's
  // top or bottom: a standing person. A lower one is furniture (a table) or a person sitting or
  // crouching at boot, which only a stored background tells apart.
  float learn_person_min_extent_m = 1.0f;
  // Segmentation: neighbours join a component when their depths differ by less than
  // continuity_mm + continuity_steps disparity steps.
  float continuity_mm = 100.0f;
  float continuity_steps = 6.0f;
  float min_area_m2 = 0.08f;  // a person's visible part (a partly occluded torso or a leg)
  float max_area_m2 = 3.0f;
  float min_extent_m = 0.5f;  // extent along up (a person is tall; a box or a cable is not)
  float max_width_m = 2.5f;
  // A component that is no person but has at least a hand's visible area may still be part of
  // one (a person cut into pieces where the arm occludes him): safety keeps away from it.
  float min_obstacle_area_m2 = 0.01f;
  // Self-filter: points within this distance of the arm's capsules are the robot, not a person.
  float self_filter_margin_m = 0.05f;
  // Tracked candidates (two tracks, kMaxTrackedPeople): each track takes the candidate whose
  // centroid is within this of the track's centroid (its last one, or that moved on at its last
  // velocity while unseen); the gate widens by track_gate_growth_mps per second unseen.
  float track_gate_m = 0.6f;
  float track_gate_growth_mps = 1.0f;
  // A track whose person is not seen (occluded by the arm or by the other person, or gone)
  // keeps its slot this long (the tracker's lost_timeout_s): a person who reappears within it is
  // the same track; one who appears elsewhere takes a free slot.
  float track_hold_s = 1.0f;
  // Skeleton: stature assumed when the person's top or bottom is outside the image.
  float default_stature_m = 1.70f;
  // Skeleton: fit the body model from the tracker's prediction when one is given
  // (body_model_fit.hpp); false: the first-detection initialisation in every frame.
  bool model_fit = true;
  HiddenPeopleConfig hidden;
  // Up direction (against gravity) in the Kinect frame; for a mount, R_kinect_base * (0, 0, 1).
  Eigen::Vector3f up_kinect{0.0f, -1.0f, 0.0f};
};

}  // namespace aca::perception
