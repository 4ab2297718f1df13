#!/bin/sh
# Prints the size of the real-time state section of a linked binary against its budget.
# Usage: rt_section_report.sh BINARY BUDGET_BYTES
bin=$1
budget=$2
size -A "$bin" | awk -v budget="$budget" -v bin="$(basename "$bin")" '
  $1 == ".aca_rt_state" { rt = $2 }
  $1 == ".bss" { bss = $2 }
  $1 == ".data" { data = $2 }
  END {
    printf "%s: .aca_rt_state %d bytes (%.1f%% of %d budget), .bss %d, .data %d\n",
           bin, rt, 100.0 * rt / budget, budget, bss, data
  }'
