#pragma once
// Marks a static object as real-time state. linker/rt_state.ld gathers every such object into
// the .aca_rt_state output section, exports __aca_rt_state_start/__aca_rt_state_end and fails the
// link when the section outgrows its RAM budget. Use it for every big object the loop touches
// (filter workspaces, frame buffers, telemetry rings): it keeps them off the stack and makes
// their total size a number the build checks.
#include <cstddef>

#define ACA_RT_STATE __attribute__((section(".bss.aca_rt_state")))

namespace aca {

// Bytes of real-time state in the linked image (0 when the binary was linked without the script).
std::size_t rt_state_bytes();

// Writes every page of the real-time state once (each byte keeps its value), so the loop never
// takes the first-touch page fault of a NOBITS page. Boot only, before other threads use it.
void prefault_rt_state();

}  // namespace aca
