// CAN work of one control cycle for the six drives, through the real DriveMaster in operation
// enabled: BM_CanEncodeCycle = transmit() (6 RPDOs + SYNC: CiA 402 step, rad -> counts,
// encoding), BM_CanDecodeCycle = receive() of the 6 TPDOs the drives answer (decode, statusword,
// counts -> rad, velocity, fault checks). For comparison in the same run: the bare frame codecs
// (BM_CanCodecOnly), the master's whole cycle (BM_CanFullCycle) and the simulated drives plus
// master per cycle (BM_SimDrivesCycle). Decode runs at a constant SYNC time (transmit() is what
// advances it), so it skips the velocity division; BM_CanFullCycle includes it.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>

#include "firmware/drives/canopen.hpp"
#include "firmware/drives/drive_master.hpp"
#include "firmware/drives/pdo.hpp"
#include "platform/sim/sim_drive_set.hpp"

namespace {

using namespace aca;

constexpr TimeNs kCycle = 4 * kNsPerMs;

// Forwards to the simulated bus while booting; afterwards swallows sends and replays a canned
// set of received frames, so the benchmark measures the master alone.
class BenchPort final : public hal::CanPort {
 public:
  explicit BenchPort(hal::CanPort& sim) : sim_(sim) {}
  int send(const hal::CanFrame& f) override { return canned_ ? 1 : sim_.send(f); }
  int receive(hal::CanRxFrame& out) override {
    if (!canned_) {
      const int r = sim_.receive(out);
      if (r == 1 && (out.frame.id & 0x780) == 0x180) last_tpdo_[(out.frame.id & 0x7F) - 1] = out;
      return r;
    }
    if (next_ < kArmJoints) {
      out = last_tpdo_[static_cast<std::size_t>(next_++)];
      return 1;
    }
    // Heartbeats: six every 25 cycles (100 ms producer time at 4 ms), as on the real bus.
    if (with_heartbeats_ && next_ < 2 * kArmJoints) {
      const int node = ++next_ - kArmJoints;
      out.frame = canopen::heartbeat_frame(static_cast<std::uint8_t>(node),
                                           canopen::NmtState::kOperational);
      return 1;
    }
    return 0;
  }
  hal::CanBusStatus status() const override { return {}; }
  void go_canned() { canned_ = true; }
  void rewind(bool with_heartbeats) {
    next_ = 0;
    with_heartbeats_ = with_heartbeats;
  }

 private:
  hal::CanPort& sim_;
  bool canned_ = false;
  bool with_heartbeats_ = false;
  int next_ = kArmJoints;
  std::array<hal::CanRxFrame, kArmJoints> last_tpdo_{};
};

struct Rig {
  DriveConfig config;
  sim::SimDriveSet drives{config, sim::SimDriveDynamics{}, JointVector::Zero()};
  BenchPort port{drives.port()};
  DriveMaster master{config, port};
  TimeNs now = 0;

  Rig() {
    while (!master.feedback().all_enabled && now < 2 * kNsPerS) step();
    step();  // one more: every TPDO of an enabled drive recorded
    port.go_canned();
  }
  void step() {
    now += kCycle;
    drives.advance(now);
    master.cycle(now, master.feedback().q_actual_rad, true);
  }
};

void BM_CanEncodeCycle(benchmark::State& state) {
  Rig rig;
  JointVector q = rig.master.feedback().q_actual_rad;
  for (auto _ : state) {
    rig.now += kCycle;
    q[0] += 1e-6;
    rig.master.transmit(rig.now, q, true);
    benchmark::ClobberMemory();
  }
  if (!rig.master.feedback().all_enabled) state.SkipWithError("drives not enabled");
}
BENCHMARK(BM_CanEncodeCycle);

void BM_CanDecodeCycle(benchmark::State& state) {
  Rig rig;
  int k = 0;
  for (auto _ : state) {
    rig.port.rewind(++k % 25 == 0);
    rig.now += kCycle;
    rig.master.receive(rig.now);
    benchmark::DoNotOptimize(rig.master.feedback().q_actual_rad.data());
  }
  if (rig.master.feedback().fault.kind != DriveFaultKind::kNone)
    state.SkipWithError("fault during the benchmark");
}
BENCHMARK(BM_CanDecodeCycle);

// receive() + transmit(): the drive master's whole cost in one control cycle.
void BM_CanFullCycle(benchmark::State& state) {
  Rig rig;
  JointVector q = rig.master.feedback().q_actual_rad;
  int k = 0;
  for (auto _ : state) {
    rig.port.rewind(++k % 25 == 0);
    rig.now += kCycle;
    q[0] += 1e-6;
    rig.master.cycle(rig.now, q, true);
    benchmark::DoNotOptimize(rig.master.feedback().q_actual_rad.data());
  }
  if (rig.master.feedback().fault.kind != DriveFaultKind::kNone)
    state.SkipWithError("fault during the benchmark");
}
BENCHMARK(BM_CanFullCycle);

void BM_CanCodecOnly(benchmark::State& state) {
  std::array<hal::CanFrame, kArmJoints> frames{};
  std::int32_t counts = 0;
  for (auto _ : state) {
    for (int j = 0; j < kArmJoints; ++j) {
      frames[static_cast<std::size_t>(j)] =
          canopen::encode_rpdo1(static_cast<std::uint8_t>(j + 1), {0x000F, counts++});
    }
    canopen::Tpdo1 t;
    for (const hal::CanFrame& f : frames) {
      canopen::decode_tpdo1(f, t);
      benchmark::DoNotOptimize(t);
    }
  }
}
BENCHMARK(BM_CanCodecOnly);

void BM_SimDrivesCycle(benchmark::State& state) {
  DriveConfig config;
  sim::SimDriveSet drives(config, sim::SimDriveDynamics{}, JointVector::Zero());
  DriveMaster master(config, drives.port());
  TimeNs now = 0;
  while (!master.feedback().all_enabled && now < 2 * kNsPerS) {
    now += kCycle;
    drives.advance(now);
    master.cycle(now, master.feedback().q_actual_rad, true);
  }
  for (auto _ : state) {
    now += kCycle;
    drives.advance(now);
    master.cycle(now, master.feedback().q_actual_rad, true);
  }
  if (!master.feedback().all_enabled) state.SkipWithError("drives not enabled");
}
BENCHMARK(BM_SimDrivesCycle);

}  // namespace
