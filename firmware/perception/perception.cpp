#include "firmware/perception/perception.hpp"

#include <algorithm>
#include <cmath>

namespace aca::perception {

void Perception::configure(const PerceptionConfig& config) {
  config_ = config;
  intrinsics_ = kinect_intrinsics();
  rays_.init(intrinsics_);
  body_.up = config.up_kinect.normalized();
  const Eigen::Vector3f x = Eigen::Vector3f::UnitX();
  body_.lateral = (x - x.dot(body_.up) * body_.up).normalized();
  body_.forward = body_.up.cross(body_.lateral);
  if (body_.forward.z() < 0.0f) body_.forward = -body_.forward;
  reset();
}

void Perception::reset() {
  background_.reset();
  hidden_.reset();
  slots_.fill(TrackSlot{});
  last_track_id_ = 0;
  sequence_ = 0;
  has_grid_ = false;
  stored_ = false;
  check_left_ = 0;
  check_sum_ = {};
  latched_ = FrameVerdict::kProcessed;
  arm_at_boot_.fill(0);
  result_ = PerceptionResult{};
}

void Perception::mark_arm_at_boot() {
  for (int cell = 0; cell < kGridCells; ++cell) {
    const float z_m = background_.mean_mm(cell) * 1e-3f;
    arm_at_boot_[cell] =
        arm_.count() > 0 && z_m > 0.0f &&
                arm_.distance(rays_.point(cell, z_m)) < config_.self_filter_margin_m
            ? 1
            : 0;
  }
}

bool Perception::restore_background(const StoredBackground& stored) {
  reset();
  stored_ = true;
  if (check_stored_background(stored) != nullptr) {
    latched_ = FrameVerdict::kBackgroundRefused;  // never learn instead: the boot asked for it
    return false;
  }
  background_.restore(stored);
  stored_ = true;
  check_left_ = config_.check_frames;
  return true;
}

const char* to_string(FrameVerdict v) {
  static constexpr const char* kNames[kFrameVerdictCount] = {
      "learning", "no_readings",        "repeated",      "processed",   "truncated",
      "checking", "background_refused", "scene_shifted", "view_blocked"};
  const auto i = static_cast<std::size_t>(v);
  return i < static_cast<std::size_t>(kFrameVerdictCount) && kNames[i] != nullptr ? kNames[i]
                                                                                  : "unknown";
}

const PerceptionResult& Perception::finish(FrameVerdict verdict) {
  result_.verdict = verdict;
  ++result_.verdict_counts[static_cast<std::size_t>(verdict)];
  return result_;
}

// Nothing in front of the background makes a cell read farther than it: a share of such cells
// is the camera looking elsewhere (bumped, or a stored background of another pose or cell).
bool Perception::scene_agrees() {
  if (latched_ != FrameVerdict::kProcessed) {
    finish(latched_);
    return false;
  }
  if (stored_ && check_left_ == config_.check_frames) mark_arm_at_boot();
  const BackgroundModel::Agreement a = background_.agreement(depth_mm_, arm_at_boot_, config_);
  result_.farther_share = a.compared > 0 ? static_cast<float>(a.farther) / a.compared : 0.0f;
  if (check_left_ > 0) {
    check_sum_.compared += a.compared;
    check_sum_.farther += a.farther;
    if (--check_left_ == 0 &&
        check_sum_.farther > config_.scene_shift_share * check_sum_.compared) {
      latched_ = FrameVerdict::kBackgroundRefused;
    }
    // A stored background that agrees with almost nothing (nothing compared) is refused too.
    if (check_left_ == 0 && check_sum_.compared == 0) latched_ = FrameVerdict::kBackgroundRefused;
    finish(check_left_ == 0 && latched_ != FrameVerdict::kProcessed ? latched_
                                                                    : FrameVerdict::kChecking);
    return false;
  }
  // A learned background holds whatever moved while it was learned, whose leaving reads farther:
  // the bump is judged against a stored one only.
  if (stored_ && result_.farther_share > config_.scene_shift_share) {
    latched_ = FrameVerdict::kSceneShifted;
    finish(latched_);
    return false;
  }
  return true;
}

// One pass: the grid's cells from the frame, their readings counted, and whether the grid is the
// previous frame's again (compared in place before each cell is overwritten: exact, and no extra
// pass or serial digest over the grid).
int Perception::subsample(const hal::DepthFrame& frame) {
  int valid = 0;
  std::uint16_t differs = has_grid_ ? 0 : 1;
  for (int row = 0; row < kGridHeight; ++row) {
    const std::uint16_t* in =
        &frame.depth_mm[static_cast<std::size_t>(row * kGridStep * hal::kDepthWidth)];
    std::uint16_t* grid = &depth_mm_[static_cast<std::size_t>(row * kGridWidth)];
    float* grid_f = &depth_f_[static_cast<std::size_t>(row * kGridWidth)];
    for (int col = 0; col < kGridWidth; ++col) {
      const std::uint16_t z = in[col * kGridStep];
      differs |= static_cast<std::uint16_t>(grid[col] ^ z);
      grid[col] = z;
      grid_f[col] = z;
      valid += z != hal::kNoDepth ? 1 : 0;
    }
  }
  repeated_ = differs == 0;
  has_grid_ = true;
  return valid;
}

// Background cells are updated in the same pass (the background follows the scene at
// background_alpha): a cell's update touches only its own statistics, which nothing after the
// classification reads this frame. Most cells are plain background: a packet of them at a time.
void Perception::classify_cells() {
  int foreground = 0, robot = 0;
  for (int cell = 0; cell < kGridCells; cell += BackgroundModel::kBlock) {
    if (background_.update_if_background(cell, &depth_f_[static_cast<std::size_t>(cell)], config_,
                                         config_.background_alpha)) {
      for (int k = 0; k < BackgroundModel::kBlock; ++k) mask_[cell + k] = kCellBackground;
      continue;
    }
    classify_block(cell, foreground, robot);
  }
  result_.foreground_cells = foreground;
  result_.robot_cells = robot;
}

bool Perception::confirmed_scenery(int cell, std::uint16_t z_mm) const {
  const Eigen::Vector3f p = base_from_kinect_ * rays_.point(cell, z_mm * 1e-3f);
  const bool inside = (p.array() >= config_.fence_min_base_m.array()).all() &&
                      (p.array() <= config_.fence_max_base_m.array()).all();
  return !inside || p.z() < config_.fence_min_base_m.z() + config_.floor_margin_m;
}

// Readings inside the fence above its floor are segmented as foreground (the arm's are the
// robot's, learned: it stands still while the background is learned); where they make a person
// candidate nothing is learned, so a person in view at boot stays foreground however still.
void Perception::learn_frame() {
  for (int cell = 0; cell < kGridCells; ++cell) {
    const std::uint16_t z = depth_mm_[cell];
    mask_[cell] = kCellBackground;
    if (z == hal::kNoDepth || confirmed_scenery(cell, z)) continue;
    const float d = arm_.count() > 0 ? arm_.distance(rays_.point(cell, z * 1e-3f)) : 1e9f;
    arm_distance_m_[cell] = d;
    mask_[cell] = d < config_.self_filter_margin_m ? kCellRobot : kCellForeground;
  }
  const int n =
      segmentation_.run(depth_mm_, mask_, arm_distance_m_, rays_, intrinsics_, body_, config_);
  if (background_.frames_learned() == 0) arm_at_boot_.fill(0);
  for (int cell = 0; cell < kGridCells; ++cell) arm_at_boot_[cell] |= mask_[cell] == kCellRobot;
  std::array<bool, kMaxCandidates + 1> standing{};  // by label
  for (int i = 0; i < n; ++i) {
    const Component& c = segmentation_.candidate(i);
    if (c.label > kMaxCandidates) continue;
    standing[c.label] = c.up_max_m - c.up_min_m >= config_.learn_person_min_extent_m ||
                        c.row_min == 0 || c.row_max == kGridHeight - 1;
  }
  const auto& labels = segmentation_.labels();
  for (int cell = 0; cell < kGridCells; ++cell) {
    const std::uint16_t l = labels[cell];
    skip_[cell] = l != 0 && l <= kMaxCandidates && standing[l] ? 1 : 0;
  }
  background_.learn(depth_mm_, skip_);
}

// True (and the cell updated as background) unless the cell is foreground.
bool Perception::classify_background(int cell) {
  const std::uint16_t z_mm = depth_mm_[cell];
  // A cell never learned (a person stood there at boot) learns the scenery once it shows.
  const bool scenery =
      z_mm != hal::kNoDepth && !background_.has_background(cell) && confirmed_scenery(cell, z_mm);
  if (!scenery && background_.is_foreground(cell, z_mm, config_)) return false;
  mask_[cell] = kCellBackground;
  background_.update(cell, z_mm, config_.background_alpha);
  return true;
}

// The block's foreground cells' arm distances a packet at a time (the block is one row's run
// of cells); a cell's classification touches only its own statistics, so the order within the
// block does not matter.
void Perception::classify_block(int cell, int& foreground, int& robot) {
  namespace pk = Eigen::internal;
  static_assert(BackgroundModel::kBlock == ArmDistance::kLanes &&
                kGridWidth % ArmDistance::kLanes == 0);
  std::array<bool, ArmDistance::kLanes> front{};
  bool any = false;
  for (int k = 0; k < ArmDistance::kLanes; ++k) {
    front[k] = !classify_background(cell + k);
    any = any || front[k];
  }
  if (!any) return;
  const auto i = static_cast<std::size_t>(cell);
  const ArmDistance::Packet z_m = pk::pmul(pk::ploadu<ArmDistance::Packet>(&depth_f_[i]),
                                           pk::pset1<ArmDistance::Packet>(1e-3f));
  const ArmDistance::Packet x = pk::pmul(
      pk::ploadu<ArmDistance::Packet>(&rays_.x[static_cast<std::size_t>(cell % kGridWidth)]), z_m);
  const ArmDistance::Packet y = pk::pmul(
      pk::pset1<ArmDistance::Packet>(rays_.y[static_cast<std::size_t>(cell / kGridWidth)]), z_m);
  std::array<float, ArmDistance::kLanes> d;
  pk::pstoreu(d.data(), arm_.distances(x, y, z_m));  // 1e9 in every lane without capsules
  for (int k = 0; k < ArmDistance::kLanes; ++k) {
    if (!front[k]) continue;
    arm_distance_m_[cell + k] = d[k];
    if (d[k] < config_.self_filter_margin_m) {
      mask_[cell + k] = kCellRobot;
      ++robot;
    } else {
      mask_[cell + k] = kCellForeground;
      ++foreground;
    }
  }
}

// The tracked people. Each active track slot is matched to the candidate nearest where its person
// should be: his last centroid, or that moved on at his last velocity (a walker hidden by the
// arm or by the other person goes on walking; one who stopped stays), within the gate, which
// widens the longer he is unseen. The nearest slot-candidate pair is matched first (so in a
// crossing each person keeps the candidate nearest his own track). A candidate no track claims
// takes a free slot (the largest first: who is tracked first, as before); a slot whose person
// stays unseen for track_hold_s is freed.
void Perception::choose_tracked(TimeNs capture_time, std::array<int, kMaxTrackedPeople>& chosen) {
  chosen.fill(-1);
  const int n = segmentation_.candidates();
  std::array<bool, kMaxCandidates> taken{};
  for (TrackSlot& slot : slots_) {
    if (slot.active &&
        static_cast<float>(to_seconds(capture_time - slot.seen_ns)) > config_.track_hold_s) {
      slot = TrackSlot{};
    }
  }
  // Greedy on distance: at most kMaxTrackedPeople rounds.
  for (int round = 0; round < kMaxTrackedPeople; ++round) {
    int best_slot = -1, best_cand = -1;
    float best_d = 0.0f;
    for (int k = 0; k < kMaxTrackedPeople; ++k) {
      const TrackSlot& slot = slots_[static_cast<std::size_t>(k)];
      if (!slot.active || chosen[static_cast<std::size_t>(k)] >= 0) continue;
      const float unseen_s =
          std::max(0.0f, static_cast<float>(to_seconds(capture_time - slot.seen_ns)));
      const Eigen::Vector3f moved_on =
          slot.centroid_kinect_m +
          std::min(unseen_s, config_.track_hold_s) * slot.velocity_kinect_mps;
      const float gate =
          config_.track_gate_m + config_.track_gate_growth_mps * std::max(0.0f, unseen_s - 0.05f);
      for (int i = 0; i < n && i < kMaxCandidates; ++i) {
        if (taken[static_cast<std::size_t>(i)]) continue;
        const Eigen::Vector3f& c = segmentation_.candidate(i).centroid_kinect_m;
        const float d = std::min((c - slot.centroid_kinect_m).norm(), (c - moved_on).norm());
        if (d < gate && (best_slot < 0 || d < best_d)) {
          best_slot = k, best_cand = i, best_d = d;
        }
      }
    }
    if (best_slot < 0) break;
    chosen[static_cast<std::size_t>(best_slot)] = best_cand;
    taken[static_cast<std::size_t>(best_cand)] = true;
  }
  // One track alone, unseen while someone is seen: the track jumped (a blob merged or split)
  // and, as with a single track, is started afresh on the largest candidate (a new id). With
  // two tracks each keeps his slot while hidden.
  int active = 0, lone = -1;
  for (int k = 0; k < kMaxTrackedPeople; ++k) {
    if (slots_[static_cast<std::size_t>(k)].active) ++active, lone = k;
  }
  std::array<int, kMaxTrackedPeople> order{};
  for (int k = 0; k < kMaxTrackedPeople; ++k) order[static_cast<std::size_t>(k)] = k;
  if (active == 1 && chosen[static_cast<std::size_t>(lone)] < 0 && n > 0) {
    slots_[static_cast<std::size_t>(lone)].active = false;
    std::swap(order[0], order[static_cast<std::size_t>(lone)]);  // the jumped track first
  }
  // Free slots, in order, take the largest unclaimed candidates.
  for (const int k : order) {
    if (slots_[static_cast<std::size_t>(k)].active) continue;
    int best = -1;
    for (int i = 0; i < n && i < kMaxCandidates; ++i) {
      if (taken[static_cast<std::size_t>(i)]) continue;
      if (best < 0 || segmentation_.candidate(i).area_m2 > segmentation_.candidate(best).area_m2)
        best = i;
    }
    if (best < 0) break;
    chosen[static_cast<std::size_t>(k)] = best;
    taken[static_cast<std::size_t>(best)] = true;
  }
  // The slots follow their people: the centroid's velocity low-passed over about three frames
  // (a merged or split blob jumps its centroid), and only between frames close in time.
  for (int k = 0; k < kMaxTrackedPeople; ++k) {
    const int i = chosen[static_cast<std::size_t>(k)];
    if (i < 0) continue;
    TrackSlot& slot = slots_[static_cast<std::size_t>(k)];
    const Eigen::Vector3f& c = segmentation_.candidate(i).centroid_kinect_m;
    const float dt = static_cast<float>(to_seconds(capture_time - slot.seen_ns));
    if (!slot.active) {
      slot.velocity_kinect_mps.setZero();
      slot.person.reset();
      slot.id = ++last_track_id_;
    } else if (dt > 1e-3f && dt < 0.1f) {
      constexpr float kMaxSpeedMps = 2.5f;  // faster than any walk: the blob jumped
      Eigen::Vector3f v = (c - slot.centroid_kinect_m) / dt;
      if (v.norm() > kMaxSpeedMps) v *= kMaxSpeedMps / v.norm();
      slot.velocity_kinect_mps += 0.35f * (v - slot.velocity_kinect_mps);
    }
    slot.active = true;
    slot.seen_ns = capture_time;
    slot.centroid_kinect_m = c;
    slot.person.observe_motion(slot.velocity_kinect_mps, body_.up);
  }
}

// Foreground that is no person (and not the robot) becomes background once it stayed put for
// absorb_after_s; a person candidate's cells never do, however long the person stands still
// (background cells were updated by classify_cells).
void Perception::absorb_lasting_changes() {
  const auto& labels = segmentation_.labels();
  const int frames_needed =
      std::max(1, static_cast<int>(std::lround(config_.absorb_after_s * kFrameRateHz)));
  for (int cell = 0; cell < kGridCells; ++cell) {
    if (mask_[cell] == kCellForeground && labels[cell] == Segmentation::kNoise) {
      background_.absorb_if_lasting(cell, depth_mm_[cell], frames_needed, config_);
    } else {
      background_.forget_pending(cell);
    }
  }
}

namespace {

void keep_nearer(const Component& c, NearestPoint& p) {
  if (p.valid && c.nearest_m >= p.distance_m) return;
  p.valid = true;
  p.distance_m = c.nearest_m;
  p.p_kinect_m = c.nearest_kinect_m.cast<double>();
}

void add_untracked(const Component& c, NearestSlots<NearestPoint>& slots) {
  NearestPoint p;
  keep_nearer(c, p);
  slots.add(p, p.distance_m);
}

}  // namespace

// Every candidate counts for the nearest point (r.nearest_*: a person's). For safety it is split
// by whom it belongs to, because the tracked person's grows at the tracked speed and everyone
// else at the worst case; each other candidate is a person of his own (one slot each: a retreat
// from one must not close on another), and the nearest piece that may be part of a person
// joins them.
void Perception::find_nearest_points(PerceptionResult& r) const {
  r.tracked_nearest = NearestPoint{};
  r.untracked_nearest.clear();
  r.second_nearest = NearestPoint{};
  if (arm_.count() == 0) return;
  NearestPoint all;
  for (int i = 0; i < r.candidates; ++i) {
    const Component& c = segmentation_.candidate(i);
    keep_nearer(c, all);
    if (i == r.tracked) {
      keep_nearer(c, r.tracked_nearest);
    } else if (i == r.tracked_second) {
      keep_nearer(c, r.second_nearest);
    } else {
      add_untracked(c, r.untracked_nearest);
    }
  }
  if (segmentation_.has_obstacle())
    add_untracked(segmentation_.nearest_obstacle(), r.untracked_nearest);
  r.has_nearest = all.valid;
  r.nearest_m = all.distance_m;
  r.nearest_kinect_m = all.p_kinect_m;
}

// This frame's readings, then the people no longer seen who cannot have left (each in a slot
// of his own, grown by how far he may have walked since).
void Perception::hold_hidden_people(PerceptionResult& r, TimeNs now_ns) {
  if (arm_.count() == 0) return;
  std::array<Eigen::Vector3f, HiddenPeople::kMaxReadings> seen;
  std::size_t n = 0;
  if (r.tracked_nearest.valid) seen[n++] = r.tracked_nearest.p_kinect_m.cast<float>();
  if (r.second_nearest.valid) seen[n++] = r.second_nearest.p_kinect_m.cast<float>();
  for (const NearestPoint& p : r.untracked_nearest) seen[n++] = p.p_kinect_m.cast<float>();
  hidden_.update({seen.data(), n}, now_ns, arm_,
                 GridView{depth_mm_, mask_, segmentation_.labels(), intrinsics_}, config_.hidden);
  for (int i = 0; i < hidden_.count(); ++i) {
    const HeldPerson& h = hidden_.held(i);
    NearestPoint p;
    p.valid = true;
    p.distance_m = arm_.distance(h.p_kinect_m);
    p.p_kinect_m = h.p_kinect_m.cast<double>();
    p.hidden_reach_m = config_.hidden.speed_mps * to_seconds(now_ns - h.last_seen_ns);
    r.untracked_nearest.add(p, p.distance_m);
  }
}

// The first-detection initialisation, replaced by the body model's fit when the tracker's
// prediction is for this person (its joints' mean within the track gate of the candidate's
// centroid) and the fit (from the prediction or from the initialisation) converges.
//
// The person's own skeleton (person_track.hpp): the initialisation assumes his stature when an
// end of him is cut off, and is turned to his facing; the fit uses his bones; the result is
// turned to his facing (a prediction may carry the sides of a time before it was known); then
// his facing and stature take this frame's evidence.
void Perception::fit_skeleton(const Component& person, const SkeletonPrior* prior,
                              PersonTrack& track, SkeletonMeasurement& out,
                              SkeletonSource& source) {
  skeleton_fit_.fit(depth_mm_, segmentation_.labels(), person, rays_, body_, config_, out,
                    track.stature_m());
  track.orient(out, body_.up);
  source = SkeletonSource::kInitialisation;
  if (config_.model_fit && prior != nullptr && prior->valid) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& j : prior->joint_kinect_m) mean += j / kJointCount;
    const bool matches =
        (mean.cast<float>() - person.centroid_kinect_m).norm() < config_.track_gate_m;
    // The prediction turned to his facing too: the tracker may still hold the sides of a time
    // before it was known (it takes the turned measurements back joint by joint).
    SkeletonPrior& start = oriented_prior_;
    start = *prior;
    track.orient(start.joint_kinect_m, body_.up);
    if (matches && model_fit_.fit(depth_mm_, segmentation_.labels(), person, rays_, start, out,
                                  track.bone_scale())) {
      source = SkeletonSource::kModelFit;
      track.orient(out, body_.up);
    }
  }
  const bool from_prediction =
      source == SkeletonSource::kModelFit && model_fit_.report().from_prediction;
  track.observe_skeleton(out, from_prediction, body_.up);
  // A stature sample: the head inside the image, the fitted pose standing upright.
  float top_m = 0.0f, hip_m = 0.0f, head_m = 0.0f;
  const auto up_of = [this, &out](Joint j) {
    return out.joint_kinect_m[static_cast<std::size_t>(index(j))].cast<float>().dot(body_.up);
  };
  if (source == SkeletonSource::kModelFit && person.row_min > 0 &&
      out.visible[static_cast<std::size_t>(index(Joint::kHead))] &&
      height_above_floor(person.up_max_m, top_m) &&
      height_above_floor(up_of(Joint::kHipCenter), hip_m) &&
      height_above_floor(up_of(Joint::kHead), head_m) && upright(out, body_.up, hip_m, top_m) &&
      top_m - head_m < PersonTrack::kHeadBelowTopMax * top_m) {
    track.observe_stature(top_m);
  }
}

bool Perception::height_above_floor(float up_kinect_m, float& height_m) const {
  const Eigen::Vector3f vertical = base_from_kinect_.linear().row(2).transpose();
  if (vertical.dot(body_.up) < 0.999f) return false;
  height_m = up_kinect_m + base_from_kinect_.translation().z() - config_.fence_min_base_m.z();
  return true;
}

const PerceptionResult& Perception::process(const hal::DepthFrame& frame,
                                            std::span<const Capsule> capsules_base,
                                            const Eigen::Isometry3d& base_from_kinect,
                                            const SkeletonPrior* prior,
                                            const SkeletonPrior* second_prior) {
  PerceptionResult& r = result_;
  r.skeleton.sequence = ++sequence_;
  for (SkeletonMeasurement* m : {&r.skeleton, &r.second_skeleton}) {
    m->time_ns = frame.capture_time;
    m->sequence = r.skeleton.sequence;
    m->person_detected = false;
    m->visible.fill(false);
    m->confidence.fill(0.0f);
  }
  r.candidates = 0;
  r.tracked = r.tracked_second = -1;
  r.skeleton_source = r.second_skeleton_source = SkeletonSource::kNone;
  r.has_nearest = false;
  r.tracked_nearest = NearestPoint{};
  r.second_nearest = NearestPoint{};
  r.untracked_nearest.clear();
  r.foreground_cells = r.robot_cells = 0;
  r.farther_share = 0.0f;
  if (frame.missing_pixels != 0) return finish(FrameVerdict::kTruncated);
  r.valid_cells = subsample(frame);
  const bool repeated = repeated_;
  base_from_kinect_ = base_from_kinect.cast<float>();
  arm_.set(capsules_base, base_from_kinect);
  if (!stored_ && background_.frames_learned() < config_.learn_frames) {
    learn_frame();
    if (background_.frames_learned() == config_.learn_frames) background_.finish_learning();
    return finish(FrameVerdict::kLearning);
  }
  if (r.valid_cells == 0) return finish(FrameVerdict::kNoReadings);
  if (repeated) return finish(FrameVerdict::kRepeated);
  if (!scene_agrees()) return r;
  classify_cells();
  if (r.foreground_cells + r.robot_cells > config_.view_blocked_share * kGridCells) {
    return finish(FrameVerdict::kViewBlocked);
  }
  r.candidates =
      segmentation_.run(depth_mm_, mask_, arm_distance_m_, rays_, intrinsics_, body_, config_);
  std::array<int, kMaxTrackedPeople> chosen{};
  choose_tracked(frame.capture_time, chosen);
  r.tracked = chosen[0];
  r.tracked_second = chosen[1];
  for (std::size_t k = 0; k < slots_.size(); ++k)
    r.track_id[k] = slots_[k].active ? slots_[k].id : 0;
  find_nearest_points(r);
  hold_hidden_people(r, frame.capture_time);
  // The second first, so that model_fit().report() stays the first track's.
  if (r.tracked_second >= 0) {
    fit_skeleton(segmentation_.candidate(r.tracked_second), second_prior, slots_[1].person,
                 r.second_skeleton, r.second_skeleton_source);
    r.second_skeleton.person_detected = true;
  }
  if (r.tracked >= 0) {
    fit_skeleton(segmentation_.candidate(r.tracked), prior, slots_[0].person, r.skeleton,
                 r.skeleton_source);
    r.skeleton.person_detected = true;
  }
  absorb_lasting_changes();
  return finish(FrameVerdict::kProcessed);
}

}  // namespace aca::perception
