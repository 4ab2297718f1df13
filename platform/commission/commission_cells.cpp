#include "platform/commission/commission_cells.hpp"

namespace aca::commission {

SimCommissionCell::SimCommissionCell(const Config& config)
    : drives_(config.drives, sim::cell_drive_dynamics(config.robot), config.robot.home_q_rad) {
  drives_.power_on_at(0);
  drives_.advance(0);
}

void SimCommissionCell::wait_until(TimeNs t) {
  now_ = t;
  drives_.advance(t);
}

bool SocketCanCommissionCell::open(const Config& config, std::string& error) {
  char reason[256] = {};
  if (!port_.open(config.drives.bus.interface.data(), config.drives.bus.node_ids, reason,
                  sizeof reason)) {
    error = reason;
    return false;
  }
  const SafetyInputsConfig& in = config.inputs;
  if (in.backend != InputBackend::kSocketCan) return true;
  if (!relay_port_.open_id(in.interface.data(), in.can_id, reason, sizeof reason)) {
    error = std::string("safety relay: ") + reason;
    return false;
  }
  relay_.emplace(relay_port_, in.can_id, in.enabling_bit, in.estop_bit);
  return true;
}

void SocketCanCommissionCell::wait_until(TimeNs t) {
  clock_.sleep_until(t);
  if (relay_) relay_->poll();
}

}  // namespace aca::commission
