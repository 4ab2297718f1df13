#!/usr/bin/env python3
"""make soak's verdict on the depth soak's run report (aca sim --report): exit 1 on any violation.

0 heap allocations in the loop, no record with a NaN, the telemetry ring never dropped, every
cycle run, and no stop but the scenario's own end (stop_reason "stop_commanded"). Prints the figures for
docs/reliability.md.
"""
import json
import sys


def main(path, cycles):
    r = json.load(open(path))
    checks = [
        ("cycles", r["cycles"] >= cycles, r["cycles"]),
        ("heap_allocations_in_loop", r["heap_allocations_in_loop"] == 0,
         r["heap_allocations_in_loop"]),
        ("non_finite_records", r["non_finite_records"] == 0, r["non_finite_records"]),
        ("telemetry_dropped", r["telemetry_dropped"] == 0, r["telemetry_dropped"]),
        ("stop_reason", r["stop_reason"] == "stop_commanded", r["stop_reason"]),
    ]
    for key in ("stack_high_water_bytes", "stack_size_bytes", "measurements", "sim_time_s",
                "wall_time_s", "realtime_factor", "avoidance_number", "contacts",
                "robot_caused_violations", "true_min_separation_m", "person_frames",
                "person_frames_detected", "overruns"):
        if key in r:
            print(f"  {key}: {r[key]}")
    failed = False
    for name, ok, value in checks:
        print(f"  {name}: {value} {'ok' if ok else 'VIOLATION'}")
        failed = failed or not ok
    return 1 if failed else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: soak_check.py REPORT.json CYCLES")
    sys.exit(main(sys.argv[1], int(sys.argv[2])))
