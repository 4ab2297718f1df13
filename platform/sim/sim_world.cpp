#include "platform/sim/sim_world.hpp"

namespace aca::sim {

void SimWorld::boot(const Config& config, const Scenario& scenario, TimeNs epoch) {
  config_ = &config;
  scenario_ = &scenario;
  epoch_ = epoch;
  skeleton_.reset(scenario.seed, epoch);
  can_ = NullCanPort{};
}

void SimWorld::step_to(TimeNs t) {
  apply_faults(t - epoch_);
  skeleton_.step_to(t, nullptr);
}

// Faults are active on [start, start + duration) of scenario time, duration 0 meaning until the
// end.
void SimWorld::apply_faults(TimeNs t) {
  bool dropout = false;
  int nan_joint = -1;
  for (const FaultSpec& f : scenario_->faults) {
    const TimeNs start = from_seconds(f.start_s);
    const bool active = t >= start && (f.duration_s == 0.0 || t < start + from_seconds(f.duration_s));
    if (!active) continue;
    if (f.kind == FaultKind::kSensorDropout) dropout = true;
    if (f.kind == FaultKind::kNanJoint) nan_joint = f.target;
  }
  skeleton_.set_dropout(dropout);
  skeleton_.set_nan_joint(nan_joint);
}

}  // namespace aca::sim
