#pragma once
// A simulated CAN bus: deterministic, single-threaded. A frame the controller sends through
// port() is delivered at once to every attached node (on_frame, at the bus time); what the nodes
// send becomes receivable on port(), stamped with the bus time. advance(now) moves the bus time
// and lets every node run up to it. Faults a scenario can inject: bus-off, lost frames, a full
// tx queue.
#include <array>
#include <cstdint>

#include "core/time.hpp"
#include "hal/can_port.hpp"
#include "hal/clock.hpp"

namespace aca::sim {

class SimCanNode {
 public:
  virtual ~SimCanNode() = default;
  // A frame the controller put on the bus at time now.
  virtual void on_frame(const hal::CanFrame& frame, TimeNs now) = 0;
  // Runs the node's own behaviour (motion, heartbeat) up to now.
  virtual void advance(TimeNs now) = 0;
};

class SimCanBus {
 public:
  static constexpr int kMaxNodes = 8;
  static constexpr int kRxCapacity = 512;
  static constexpr std::uint32_t kAnyId = 0xFFFFFFFFu;

  SimCanBus();
  SimCanBus(const SimCanBus&) = delete;
  SimCanBus& operator=(const SimCanBus&) = delete;

  void attach(SimCanNode& node);
  void advance(TimeNs now);
  TimeNs now() const { return now_; }
  // In real time (a paced cell): a frame the controller sends reaches the nodes at this clock's
  // time, as on a wire, and the nodes run up to it first. A drive samples its position on the
  // SYNC; between the cell's step and the send lie the render and the cycle's compute, which a
  // loaded host stretches by milliseconds. nullptr (the lockstep sim): at the bus time.
  void follow_clock(const hal::Clock* clock) { clock_ = clock; }
  bool follows_clock() const { return clock_ != nullptr; }
  // A node puts a frame on the bus: receivable on port() from now on.
  void node_send(const hal::CanFrame& frame);
  hal::CanPort& port() { return port_; }

  // --- fault injection ---
  // Bus-off: the controller's sends fail (-1), nothing is received; clearing it counts a restart.
  void set_bus_off(bool bus_off);
  // The next `count` frames with this id (kAnyId: any), in either direction, are lost.
  void drop_frames(int count, std::uint32_t id = kAnyId);
  // The next `count` controller sends are refused as if the tx queue were full (returns 0).
  void refuse_sends(int count) { refuse_sends_ = count; }

  std::uint64_t frames_dropped() const { return dropped_; }
  std::uint64_t frames_delivered() const { return delivered_; }

 private:
  class ControllerPort : public hal::CanPort {
   public:
    explicit ControllerPort(SimCanBus& bus) : bus_(bus) {}
    int send(const hal::CanFrame& frame) override;
    int receive(hal::CanRxFrame& out) override;
    hal::CanBusStatus status() const override { return bus_.status_; }

   private:
    SimCanBus& bus_;
  };

  bool lost(const hal::CanFrame& frame);

  ControllerPort port_;
  std::array<SimCanNode*, kMaxNodes> nodes_{};
  int node_count_ = 0;
  std::array<hal::CanRxFrame, kRxCapacity> rx_{};
  int rx_head_ = 0;  // next to read
  int rx_count_ = 0;
  TimeNs now_ = 0;
  const hal::Clock* clock_ = nullptr;
  hal::CanBusStatus status_{};
  int drop_count_ = 0;
  std::uint32_t drop_id_ = kAnyId;
  int refuse_sends_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t delivered_ = 0;
};

}  // namespace aca::sim
