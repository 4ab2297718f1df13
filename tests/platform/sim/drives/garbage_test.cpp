// Garbage on the bus never crashes the master and is counted; valid traffic goes on.
#include <gtest/gtest.h>

#include <random>

#include "tests/platform/sim/drives/sim_rig.hpp"

namespace aca::test {
namespace {

hal::CanFrame raw(std::uint32_t id, std::uint8_t dlc) {
  hal::CanFrame f;
  f.id = id;
  f.dlc = dlc;
  return f;
}

TEST(SimDrivesGarbage, CountedByKindAndHarmless) {
  SimRig rig;
  ASSERT_TRUE(rig.boot());
  const JointVector hold = rig.master.feedback().q_actual_rad;
  const DriveCounters before = rig.master.feedback().counters;
  sim::SimCanBus& bus = rig.drives.bus();
  bus.node_send(raw(0x182, 4));  // TPDO of node 2 with the wrong dlc
  bus.node_send(raw(0x123, 8));  // an id nobody uses
  bus.node_send(raw(0x582, 3));  // truncated SDO response
  bus.node_send(raw(0x582, 8));  // SDO response nobody asked for
  bus.node_send(raw(0x702, 0));  // heartbeat without its state byte
  bus.node_send(raw(0x082, 2));  // EMCY cut short
  hal::CanFrame ext = raw(0x182, 6);
  ext.extended = true;
  bus.node_send(ext);            // extended id
  bus.node_send(raw(0x18A, 6));  // TPDO of node 10, not ours
  hal::CanFrame rtr = raw(0x183, 6);
  rtr.rtr = true;
  bus.node_send(rtr);  // remote request where data belongs
  rig.step(hold, true);
  const DriveCounters& after = rig.master.feedback().counters;
  EXPECT_EQ(after.rx_unknown - before.rx_unknown, 3u);
  EXPECT_EQ(after.rx_malformed - before.rx_malformed, 6u);
  EXPECT_EQ(rig.master.feedback().fault.kind, DriveFaultKind::kNone);
  for (int n = 0; n < 10; ++n) rig.step(hold, true);
  EXPECT_TRUE(rig.master.feedback().all_enabled);
}

TEST(SimDrivesGarbage, RandomFramesNeverCrash) {
  SimRig rig;
  ASSERT_TRUE(rig.boot());
  std::mt19937 rng(12345);
  std::uniform_int_distribution<std::uint32_t> id(0, 0x7FF);
  std::uniform_int_distribution<int> byte(0, 255);
  const JointVector hold = rig.master.feedback().q_actual_rad;
  std::uint64_t injected = 0;
  for (int cycle = 0; cycle < 500; ++cycle) {
    for (int k = 0; k < 40; ++k) {
      hal::CanFrame f = raw(id(rng), static_cast<std::uint8_t>(byte(rng) % 9));
      for (auto& b : f.data) b = static_cast<std::uint8_t>(byte(rng));
      rig.drives.bus().node_send(f);
      ++injected;
    }
    rig.step(hold, true);
  }
  const DriveCounters& c = rig.master.feedback().counters;
  EXPECT_GE(c.rx_frames, injected);
  EXPECT_GT(c.rx_unknown + c.rx_malformed, injected / 2);
}

}  // namespace
}  // namespace aca::test
