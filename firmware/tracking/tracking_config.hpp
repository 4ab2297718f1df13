#pragma once
// Configuration of the skeleton tracker (UKF parameters, noise, gating).
// Owned by the tracking module; filled in by platform/config/tracking_config_reader.cpp.

namespace aca {

struct TrackingConfig {};

}  // namespace aca
