#pragma once
// The simulated cell as a real-time runner's devices: `aca run` and `aca cycletime` with
// simulated backends. The box runner paces it (steps it before every cycle, on the box's clock);
// it plays a scenario, or an empty cell.
#include "platform/sim/scenario.hpp"
#include "platform/sim/sim_world.hpp"
#include "platform/wiring/device_wiring.hpp"

namespace aca::sim {

class PacedCell final : public wiring::PacedCell {
 public:
  // config and scenario outlive the run; nullptr scenario: an empty cell.
  void configure(const Config& config, const Scenario* scenario);
  void boot(const hal::Clock& clock) override;
  wiring::CellDevices devices() override;
  void step_to(TimeNs now) override { world_.step_to(now); }

 private:
  const Config* config_ = nullptr;
  const Scenario* scenario_ = nullptr;
  Scenario empty_;
  SimWorld world_;
};

// The process's one paced cell (the world is big: static, like the rest of the cell), configured
// when the config names a simulated device or a scenario is given; else nullptr.
wiring::PacedCell* paced_cell_for(const Config& config, const Scenario* scenario);

}  // namespace aca::sim
