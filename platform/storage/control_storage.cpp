#include "platform/storage/control_storage.hpp"

#include "core/rt_state.hpp"

namespace aca::platform {
namespace {

ACA_RT_STATE ControlStorage g_storage;

}  // namespace

ControlStorage& control_storage() {
  return g_storage;
}

}  // namespace aca::platform
