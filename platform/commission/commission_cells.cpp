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
  if (port_.open(config.drives.bus.interface.data(), config.drives.bus.node_ids, reason,
                 sizeof reason))
    return true;
  error = reason;
  return false;
}

}  // namespace aca::commission
