/* Real-time state of the ACA controller.
 *
 * Used together with the toolchain's default script (-Wl,-T,rt_state.ld): INSERT places this
 * one output section in front of .bss, so its input pattern wins over .bss's own .bss.* pattern.
 * Every object marked ACA_RT_STATE (firmware/common/rt_state.hpp) lands here: filter
 * workspaces, frame buffers, histograms, the telemetry ring. The section is NOBITS (the compiler
 * refuses non-zero initialisers in a .bss.* section), so it costs RAM, not file size.
 *
 * __aca_rt_state_budget is defined on the link line (CMake: ACA_RT_STATE_BUDGET_BYTES); the
 * ASSERT fails the link when the real-time state outgrows it.
 */
SECTIONS
{
  .aca_rt_state (NOLOAD) : ALIGN(64)
  {
    PROVIDE_HIDDEN(__aca_rt_state_start = .);
    KEEP(*(.bss.aca_rt_state .bss.aca_rt_state.*))
    PROVIDE_HIDDEN(__aca_rt_state_end = .);
  }
}
INSERT BEFORE .bss;

ASSERT(__aca_rt_state_end - __aca_rt_state_start <= __aca_rt_state_budget,
       "aca: real-time state (.aca_rt_state) exceeds its RAM budget; see linker/rt_state.ld")
