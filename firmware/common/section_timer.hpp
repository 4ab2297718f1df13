#pragma once
// Time spent in one kind of code section, summed over a cycle: how the loop reports a part of a
// stage that is spread over many calls (the inverse-kinematics solves inside the planners). PX4's
// perf counters, in spirit: the section is marked where it runs, the owner of the clock installs
// the stopwatch around the code it times and takes the sum. Without a stopwatch (tests, tools) a
// section costs one branch. One loop per process: the timers are not shared between threads.
#include "core/time.hpp"
#include "hal/clock.hpp"

namespace aca {

class SectionTimer {
 public:
  void install(const hal::StopwatchSource* stopwatch) {
    stopwatch_ = stopwatch;
    total_ns_ = 0;
  }
  // The time summed since the last take.
  TimeNs take() {
    const TimeNs t = total_ns_;
    total_ns_ = 0;
    return t;
  }

  class Scope {
   public:
    explicit Scope(SectionTimer& timer)
        : timer_(timer), start_ns_(timer.stopwatch_ ? timer.stopwatch_->ticks_ns() : 0) {}
    ~Scope() {
      if (timer_.stopwatch_) timer_.total_ns_ += timer_.stopwatch_->ticks_ns() - start_ns_;
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    SectionTimer& timer_;
    TimeNs start_ns_;
  };

 private:
  const hal::StopwatchSource* stopwatch_ = nullptr;
  TimeNs total_ns_ = 0;
};

// The damped-least-squares and CLIK solves that turn task-space velocities into joint rates.
SectionTimer& ik_section_timer();

}  // namespace aca
