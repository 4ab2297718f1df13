#pragma once
// The drive master driving six simulated drives over the simulated bus at 4 ms, as the control
// loop will.
#include <gtest/gtest.h>

#include "firmware/drives/drive_master.hpp"
#include "platform/sim/sim_drive_set.hpp"

namespace aca::test {

inline constexpr TimeNs kCycle = 4 * kNsPerMs;

inline DriveConfig rig_config() {
  DriveConfig c;
  c.joints[1].direction = -1;
  c.joints[2].gear_ratio = 80.0;
  c.joints[3].offset_rad = 0.3;
  return c;
}

struct SimRig {
  explicit SimRig(const DriveConfig& c = rig_config()) : config(c) {}
  DriveConfig config;
  sim::SimDriveSet drives{config, sim::SimDriveDynamics{}, q0()};
  DriveMaster master{config, drives.port()};
  TimeNs now = 0;
  int cycles = 0;

  static JointVector q0() {
    JointVector q;
    q << 0.1, -0.2, 0.3, -0.4, 0.5, -0.6;
    return q;
  }
  // One control cycle: the cell advances to now, then the master runs.
  void step(const JointVector& q_target, bool enable) {
    now += kCycle;
    ++cycles;
    drives.advance(now);
    master.cycle(now, q_target, enable);
  }
  // Holds the actual position, enabled, until every drive is enabled or max_s elapses.
  bool boot(double max_s = 2.0) {
    while (to_seconds(now) < max_s) {
      step(master.feedback().q_actual_rad, true);
      if (master.feedback().all_enabled) return true;
    }
    return false;
  }
};

}  // namespace aca::test
