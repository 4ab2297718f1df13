#include "platform/sim/paced_cell.hpp"

namespace aca::sim {

void PacedCell::configure(const Config& config, const Scenario* scenario) {
  config_ = &config;
  scenario_ = scenario != nullptr ? scenario : &empty_;
}

void PacedCell::boot(const hal::Clock& clock) {
  world_.boot(*config_, *scenario_, clock.now(), ControlLoop::path_start(*config_));
  world_.follow_clock(clock);
}

wiring::CellDevices PacedCell::devices() {
  return {&world_.can_port(), world_.depth_camera(), &world_.skeleton_sensor(),
          &world_.enabling_input(), &world_.estop_input()};
}

wiring::PacedCell* paced_cell_for(const Config& config, const Scenario* scenario) {
  if (scenario == nullptr && !wiring::names_simulated_device(config)) return nullptr;
  static PacedCell cell;
  cell.configure(config, scenario);
  return &cell;
}

}  // namespace aca::sim
