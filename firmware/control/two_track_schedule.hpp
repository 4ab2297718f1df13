#pragma once
// The control loop's schedule of its two trackers' filter steps (docs/tracking.md "Two tracks"):
// one part of a step a cycle (begin_update, then continue_update twice), the first tracker's
// parts before the second's.
//
//   frame's cycle: first.begin_update(frame); the second's measurement waits (latest wins)
//   other cycles:  the first's pending part, else the second's, else second.begin_update(waiting)
//
// The first track's timing is that of a single track (a frame that comes while the first's own
// step is pending completes it in begin_update, as with one track). A newer frame that comes
// while the second's measurement still waits replaces it: the older is skip_update()d (the
// scheduler's skip, not a sensor dropout, for his confirmation count). The second fuses each
// frame he begins at most kSecondTrackLagCycles after the first would (second_track_config adds
// them to his T_r and dropout bound): when the first's parts of new frames would push his
// pending part past that deadline, it runs beside the first's (a forced part, counted: it takes
// three frames within about ten cycles). So a cycle runs parts of both trackers' steps only
// then; until 2026-12-22 every frame that came before the second's waiting step began did (a
// "catch-up": his begin beside the first's, up to four parts in one cycle with the first's own
// finish).
//
// Tracker: begin_update(const Measurement&), continue_update(), update_pending(),
// skip_update(const Measurement&) (HumanTracker). Measurement: person_detected.
#include <cstdint>

#include "firmware/tracking/human_tracker.hpp"

namespace aca {

// What a cycle of the schedule did beyond its one part.
struct TwoTrackCycle {
  bool superseded = false;   // the second's waiting measurement, with a person, was replaced
  bool forced_part = false;  // the second's part ran beside the first's (his lag bound)
};

template <class Tracker, class Measurement>
class TwoTrackSchedule {
 public:
  // A frame's second-track step is fused at most this many cycles after the frame's cycle.
  static constexpr int kSecondFusionDeadline = kUpdateParts - 1 + kSecondTrackLagCycles;

  void reset() {
    waiting_ = false;
    second_left_ = 0;
    cycle_ = 0;
  }

  // One cycle; first_m and second_m are read only when new_frame.
  TwoTrackCycle run_cycle(bool new_frame, const Measurement& first_m, const Measurement& second_m,
                          Tracker& first, Tracker& second) {
    TwoTrackCycle done;
    bool first_ran = true;
    if (new_frame) {
      done.superseded = waiting_ && pending_.person_detected;
      if (waiting_) second.skip_update(pending_);
      first.begin_update(first_m);
      pending_ = second_m;
      pending_cycle_ = cycle_;
      waiting_ = true;
    } else if (first.update_pending()) {
      first.continue_update();
    } else {
      first_ran = false;
    }
    if (!second.update_pending()) second_left_ = 0;
    if (first_ran) {
      // The cycles left to his deadline after this one no longer hold his parts left.
      if (second_left_ > 0 && second_deadline_ - cycle_ < second_left_) {
        continue_second(second);
        done.forced_part = true;
      }
    } else if (second_left_ > 0) {
      continue_second(second);
    } else if (waiting_) {
      second.begin_update(pending_);
      waiting_ = false;
      second_left_ = second.update_pending() ? kUpdateParts - 1 : 0;
      second_deadline_ = pending_cycle_ + kSecondFusionDeadline;
    }
    ++cycle_;
    return done;
  }

  bool waiting() const { return waiting_; }

 private:
  void continue_second(Tracker& second) {
    second.continue_update();
    --second_left_;
  }

  Measurement pending_{};
  std::int64_t pending_cycle_ = 0;    // the waiting measurement's frame cycle
  std::int64_t second_deadline_ = 0;  // the cycle by which the second's step is fused
  std::int64_t cycle_ = 0;
  int second_left_ = 0;  // parts left of his step
  bool waiting_ = false;
};

}  // namespace aca
