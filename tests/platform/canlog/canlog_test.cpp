#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/drives/drive_master.hpp"
#include "platform/canlog/can_log_ring.hpp"
#include "platform/canlog/candump_writer.hpp"
#include "platform/canlog/logging_can_port.hpp"
#include "platform/memory/alloc_counter.hpp"
#include "platform/sim/sim_drive_set.hpp"
#include "platform/sim/virtual_clock.hpp"
#include "tests/support/paths.hpp"

namespace aca::test {
namespace {

using canlog::CanLogEntry;

std::string line_of(const CanLogEntry& e, TimeNs epoch = 0) {
  char buf[96];
  const std::size_t n = canlog::format_candump_line(e, epoch, "can0", buf, sizeof buf);
  return std::string(buf, n);
}

CanLogEntry entry(TimeNs t, std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  CanLogEntry e;
  e.time = t;
  e.frame.id = id;
  e.frame.dlc = static_cast<std::uint8_t>(bytes.size());
  int i = 0;
  for (std::uint8_t b : bytes) e.frame.data[static_cast<std::size_t>(i++)] = b;
  return e;
}

TEST(CandumpFormat, LinesAsCandumpWritesThem) {
  EXPECT_EQ(line_of(entry(1699999999123456789, 0x123, {0xDE, 0xAD, 0xBE, 0xEF})),
            "(1699999999.123456) can0 123#DEADBEEF\n");
  EXPECT_EQ(line_of(entry(4 * kNsPerMs, 0x080, {})), "(0000000000.004000) can0 080#\n");
  EXPECT_EQ(line_of(entry(0, 0x603, {0x2F, 0x60, 0x60, 0, 8, 0, 0, 0}), 1700000000 * kNsPerS),
            "(1700000000.000000) can0 603#2F60600008000000\n");
  CanLogEntry ext = entry(1000, 0x1ABCDEF0, {0x01});
  ext.frame.extended = true;
  EXPECT_EQ(line_of(ext), "(0000000000.000001) can0 1ABCDEF0#01\n");
  CanLogEntry rtr = entry(0, 0x701, {});
  rtr.frame.rtr = true;
  EXPECT_EQ(line_of(rtr), "(0000000000.000000) can0 701#R\n");
  char tiny[10];
  EXPECT_EQ(canlog::format_candump_line(ext, 0, "can0", tiny, sizeof tiny), 0u);
}

TEST(CanLogRing, DropsWhenFullAndPushesWithoutAllocating) {
  static canlog::CanLogRing ring;
  const std::uint64_t before = memory::counted_allocations();
  memory::arm_allocation_counter();
  for (std::uint32_t i = 0; i < canlog::CanLogRing::kCapacity + 5; ++i)
    ring.push(entry(i, 0x80, {}));
  memory::disarm_allocation_counter();
  EXPECT_EQ(memory::counted_allocations() - before, 0u);
  EXPECT_EQ(ring.dropped(), 5u);
  CanLogEntry e;
  std::uint32_t n = 0;
  while (ring.pop(e)) EXPECT_EQ(e.time, static_cast<TimeNs>(n++));
  EXPECT_EQ(n, canlog::CanLogRing::kCapacity);
}

TEST(CanLogRing, DrainWritesOneLinePerFrame) {
  static canlog::CanLogRing ring;
  for (int i = 0; i < 100; ++i) ring.push(entry(i * kNsPerMs, 0x181, {0x37, 0x02, 0, 0, 0, 0}));
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(canlog::drain_candump(ring, f, 0, "can0"), 100u);
  std::rewind(f);
  char first[64] = {};
  ASSERT_NE(std::fgets(first, sizeof first, f), nullptr);
  EXPECT_STREQ(first, "(0000000000.000000) can0 181#370200000000\n");
  std::fclose(f);
  CanLogEntry e;
  EXPECT_FALSE(ring.pop(e));
}

struct AscLine {
  double t_s;
  std::string id;
  int dlc;
  std::string bytes;
};

std::vector<AscLine> read_asc(const std::string& path) {
  std::ifstream in(path);
  std::vector<AscLine> out;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    AscLine a;
    int channel;
    std::string dir, kind;
    if (!(s >> a.t_s >> channel >> a.id >> dir >> kind >> a.dlc)) continue;  // header lines
    std::string b;
    while (s >> b) a.bytes += (a.bytes.empty() ? "" : " ") + b;
    out.push_back(a);
  }
  return out;
}

TEST(CanLogLog2asc, BootTrafficConvertsFrameForFrame) {
  // A real boot of the six simulated drives, every frame logged through the tapping port.
  static canlog::CanLogRing ring;
  sim::VirtualClock clock;
  DriveConfig config;
  sim::SimDriveSet drives(config, sim::SimDriveDynamics{}, JointVector::Zero());
  canlog::LoggingCanPort port(drives.port(), clock, ring);
  DriveMaster master(config, port);
  std::vector<CanLogEntry> expected;
  const std::string log = binary_dir() + "/canlog_test.log";
  std::FILE* file = std::fopen(log.c_str(), "w");
  ASSERT_NE(file, nullptr);
  for (int k = 1; k <= 60; ++k) {
    clock.sleep_until(k * 4 * kNsPerMs);
    drives.advance(clock.now());
    master.cycle(clock.now(), master.feedback().q_actual_rad, true);
    // Drained off the loop (here: after the cycle); keep a copy to check the conversion.
    CanLogEntry e;
    while (ring.pop(e)) {
      expected.push_back(e);
      const std::string l = line_of(e, 1700000000 * kNsPerS);
      std::fputs(l.c_str(), file);
    }
  }
  std::fclose(file);
  ASSERT_TRUE(master.feedback().all_enabled);
  ASSERT_GT(expected.size(), 200u);

  const std::string asc = binary_dir() + "/canlog_test.asc";
  const std::string cmd = "/usr/bin/log2asc -I " + log + " -O " + asc + " can0";
  if (std::system("test -x /usr/bin/log2asc") != 0) GTEST_SKIP() << "can-utils' log2asc missing";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::vector<AscLine> lines = read_asc(asc);
  ASSERT_EQ(lines.size(), expected.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const hal::CanFrame& f = expected[i].frame;
    char id[16];
    std::snprintf(id, sizeof id, "%X", f.id);
    std::string bytes;
    for (int b = 0; b < f.dlc; ++b) {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%02X", f.data[static_cast<std::size_t>(b)]);
      bytes += (b ? " " : "") + std::string(hex);
    }
    ASSERT_EQ(lines[i].id, id) << i;
    ASSERT_EQ(lines[i].dlc, f.dlc) << i;
    ASSERT_EQ(lines[i].bytes, bytes) << i;
    // log2asc times are relative to the first frame.
    ASSERT_NEAR(lines[i].t_s, to_seconds(expected[i].time - expected[0].time), 1.5e-6) << i;
  }
  // The SDO that selects CSP on node 3, as written by hand from CiA 301.
  bool found = false;
  for (const AscLine& a : lines)
    found = found || (a.id == "603" && a.bytes == "2F 60 60 00 08 00 00 00");
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace aca::test
