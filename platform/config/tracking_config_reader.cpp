#include "platform/config/tracking_config_reader.hpp"

namespace aca::config {

void read_tracking_config(Section& /*section*/, TrackingConfig& /*out*/) {}

}  // namespace aca::config
