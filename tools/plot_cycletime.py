#!/usr/bin/env python3
"""Plots the histograms of an `aca cycletime --json` report: wake-up latency and compute time,
log-scale counts over 1 us buckets, with the p99.9 and the period marked."""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(report_path: str, png_path: str) -> None:
    with open(report_path, encoding="utf-8") as f:
        report = json.load(f)
    fig, axes = plt.subplots(2, 1, figsize=(9, 6.5))
    for ax, key, stats_key, title in (
        (axes[0], "latency", "latency_us", "wake-up latency (actual - intended)"),
        (axes[1], "compute", "compute_us", "control compute time per cycle"),
    ):
        counts = report["histograms"][key]["counts"]
        ax.bar(range(len(counts)), counts, width=1.0, color="#3465a4")
        ax.set_yscale("log")
        stats = report[stats_key]
        ax.axvline(stats["p999"], color="#cc0000", linestyle="--", label=f"p99.9 {stats['p999']:.0f} us")
        ax.axvline(stats["max"], color="#555555", linestyle=":", label=f"max {stats['max']:.0f} us")
        ax.set_xlabel("us (1 us buckets)")
        ax.set_ylabel("cycles")
        overflow = report["histograms"][key]["overflow"]
        ax.set_title(f"{title}; overflow {overflow}")
        ax.legend()
    fig.suptitle(
        f"aca cycletime: {report['cycles']} cycles, period {report['period_us']:.0f} us, "
        f"overruns {report['overruns']}"
    )
    fig.tight_layout()
    fig.savefig(png_path, dpi=100)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_cycletime.py REPORT.json OUT.png")
    main(sys.argv[1], sys.argv[2])
