// The CANopen master's receive path after boot: six simulated drives boot the master once (the
// booted master is copied for every input), then the input's frames replace the bus. Whatever
// arrives, the master must not crash, its feedback stays finite, a position outside the joint's
// plausible range never goes without a latched fault, and while the master has not commanded
// enable no frame can make it report the drives enabled.
#include <algorithm>
#include <optional>

#include "firmware/drives/drive_master.hpp"
#include "platform/config/drive_config_reader.hpp"
#include "platform/sim/sim_drive_set.hpp"
#include "tests/fuzz/fuzz_entries.hpp"

namespace aca::fuzz {
namespace {

constexpr TimeNs kCycle = 4 * kNsPerMs;
constexpr int kMaxCycles = 64;

// Serves the simulated bus while booting, then the fuzz input.
class FuzzPort : public hal::CanPort {
 public:
  explicit FuzzPort(hal::CanPort& boot) : boot_(boot) {}
  // Every input starts on an error-active bus with nothing pending.
  void feed(Bytes* input) {
    input_ = input;
    frames_left_ = 0;
    refuse_ = false;
    status_ = {};
  }
  // One cycle's worth: how many frames, and the bus's state, from the cycle's first byte.
  void next_cycle() {
    const auto head = input_->take<std::uint8_t>();
    frames_left_ = head & 0x0F;
    if (head & 0x10) status_.state = hal::BusState::kBusOff;
    if (head & 0x20) ++status_.tx_queue_full_count;
    refuse_ = (head & 0x40) != 0;
  }
  int send(const hal::CanFrame& frame) override {
    if (input_ == nullptr) return boot_.send(frame);
    return refuse_ ? 0 : 1;
  }
  int receive(hal::CanRxFrame& out) override {
    if (input_ == nullptr) return boot_.receive(out);
    if (frames_left_ == 0 || input_->empty()) return 0;
    --frames_left_;
    const auto id = input_->take<std::uint16_t>();
    const auto shape = input_->take<std::uint8_t>();
    out = {};
    if (id & 0x8000) {
      // Aimed at the drives' own ids, so that most frames reach a decoder.
      constexpr std::uint16_t kBase[] = {0x180, 0x080, 0x700, 0x580, 0x280, 0x000};
      out.frame.id = static_cast<std::uint32_t>(kBase[(id >> 8) % 6] + 1 + (id & 0xFF) % 6);
    } else {
      out.frame.id = id & 0x7FF;
    }
    out.frame.dlc = static_cast<std::uint8_t>(std::min(shape & 0x0F, 8));
    out.frame.rtr = (shape & 0x10) != 0;
    out.frame.extended = (shape & 0x20) != 0;
    for (std::uint8_t& b : out.frame.data) b = input_->take<std::uint8_t>();
    return 1;
  }
  hal::CanBusStatus status() const override { return input_ == nullptr ? boot_.status() : status_; }

 private:
  hal::CanPort& boot_;
  Bytes* input_ = nullptr;
  int frames_left_ = 0;
  bool refuse_ = false;
  hal::CanBusStatus status_{};
};

DriveConfig fuzz_config() {
  DriveConfig c;
  config::set_feedback_plausibility(JointLimits{}, c);
  return c;
}

struct BootedMaster {
  DriveConfig config = fuzz_config();
  sim::SimDriveSet drives{config, sim::SimDriveDynamics{}, JointVector::Constant(0.1)};
  FuzzPort port{drives.port()};
  std::optional<DriveMaster> master;
  TimeNs now = 0;

  // Boots; with enable, until every drive is enabled, else until all are configured and kept
  // in switch on disabled (no voltage without enable).
  explicit BootedMaster(bool enable) {
    master.emplace(config, port);
    for (int cycle = 0; cycle < 1000; ++cycle) {
      now += kCycle;
      drives.advance(now);
      master->cycle(now, master->feedback().q_actual_rad, enable);
      const DriveFeedback& f = master->feedback();
      bool ready = enable ? f.all_enabled : f.booted;
      for (const JointFeedback& j : f.joints)
        ready = ready && (enable || j.state == cia402::State::kSwitchOnDisabled);
      if (ready && cycle > 10) return;
    }
    require(false, "the simulated drives boot the master");
  }
};

}  // namespace

int can_master(const std::uint8_t* data, std::size_t size) {
  Bytes input(data, size);
  const bool enable = (input.take<std::uint8_t>() & 1) != 0;
  static BootedMaster booted_disabled(false);
  static BootedMaster booted_enabled(true);
  BootedMaster& booted = enable ? booted_enabled : booted_disabled;
  // The booted master, copied: every input starts from the same state. The copy talks to the
  // prototype's port, which now serves the input.
  DriveMaster master(*booted.master);
  booted.port.feed(&input);
  TimeNs now = booted.now;
  for (int cycle = 0; cycle < kMaxCycles && !input.empty(); ++cycle) {
    now += kCycle;
    booted.port.next_cycle();
    master.receive(now);
    const DriveFeedback& f = master.feedback();
    require(f.q_actual_rad.allFinite() && f.velocity_rad_s.allFinite(), "finite feedback");
    if (!enable) require(!f.all_enabled, "never enabled without the enable command");
    for (int j = 0; j < kArmJoints; ++j) {
      const JointFeedback& jf = f.joints[static_cast<std::size_t>(j)];
      const JointDriveConfig& limits = booted.config.joints[static_cast<std::size_t>(j)];
      const bool inside =
          jf.q_rad >= limits.feedback_q_min_rad && jf.q_rad <= limits.feedback_q_max_rad;
      require(inside || jf.fault.kind != DriveFaultKind::kNone,
              "a position outside the joint's range latches a fault");
    }
    master.transmit(now, f.q_actual_rad, enable);
  }
  booted.port.feed(nullptr);
  return 0;
}

}  // namespace aca::fuzz
