#include "platform/sim/sim_can_bus.hpp"

namespace aca::sim {

SimCanBus::SimCanBus() : port_(*this) {}

void SimCanBus::attach(SimCanNode& node) {
  if (node_count_ < kMaxNodes) nodes_[static_cast<std::size_t>(node_count_++)] = &node;
}

void SimCanBus::advance(TimeNs now) {
  now_ = now;
  for (int i = 0; i < node_count_; ++i) nodes_[static_cast<std::size_t>(i)]->advance(now);
}

bool SimCanBus::lost(const hal::CanFrame& frame) {
  if (drop_count_ <= 0 || (drop_id_ != kAnyId && frame.id != drop_id_)) return false;
  --drop_count_;
  ++dropped_;
  return true;
}

void SimCanBus::node_send(const hal::CanFrame& frame) {
  if (status_.state == hal::BusState::kBusOff || lost(frame)) return;
  if (rx_count_ == kRxCapacity) {
    ++status_.rx_overrun_count;
    return;
  }
  const int tail = (rx_head_ + rx_count_) % kRxCapacity;
  rx_[static_cast<std::size_t>(tail)] = {frame, now_};
  ++rx_count_;
}

void SimCanBus::set_bus_off(bool bus_off) {
  const bool was = status_.state == hal::BusState::kBusOff;
  if (bus_off && !was) ++status_.error_frame_count;
  if (!bus_off && was) ++status_.restart_count;
  status_.state = bus_off ? hal::BusState::kBusOff : hal::BusState::kErrorActive;
  if (bus_off) rx_count_ = 0;  // frames in flight are gone
}

void SimCanBus::drop_frames(int count, std::uint32_t id) {
  drop_count_ = count;
  drop_id_ = id;
}

int SimCanBus::ControllerPort::send(const hal::CanFrame& frame) {
  SimCanBus& b = bus_;
  if (b.status_.state == hal::BusState::kBusOff) return -1;
  if (b.refuse_sends_ > 0) {
    --b.refuse_sends_;
    ++b.status_.tx_queue_full_count;
    return 0;
  }
  if (b.clock_ != nullptr && b.clock_->now() > b.now_) b.advance(b.clock_->now());
  if (b.lost(frame)) return 1;  // lost on the wire: the sender cannot tell
  ++b.delivered_;
  for (int i = 0; i < b.node_count_; ++i)
    b.nodes_[static_cast<std::size_t>(i)]->on_frame(frame, b.now_);
  return 1;
}

int SimCanBus::ControllerPort::receive(hal::CanRxFrame& out) {
  SimCanBus& b = bus_;
  if (b.status_.state == hal::BusState::kBusOff) return -1;
  if (b.rx_count_ == 0) return 0;
  out = b.rx_[static_cast<std::size_t>(b.rx_head_)];
  b.rx_head_ = (b.rx_head_ + 1) % kRxCapacity;
  --b.rx_count_;
  ++b.delivered_;
  return 1;
}

}  // namespace aca::sim
