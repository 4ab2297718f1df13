// aca track-eval --bvh FILE | --cad60 FILE | --utkinect FILE [--json OUT] [--set "KEY = VALUE"]...
//   mocap only: [--lateral-px PX] [--depth M] [--noise-scale S] (0: noise-free, the filter's lag)
//   [--fir-bound TAPS [--fir-fit FILE]] (the per-coordinate linear yardstick, fir_bound.hpp)
// Accuracy of the skeleton tracker on a recording (platform/recordings/track_eval.hpp).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "platform/app/commands.hpp"
#include "platform/config/tracking_config_reader.hpp"
#include "platform/recordings/fir_bound.hpp"
#include "platform/recordings/track_eval.hpp"

namespace aca::app {
namespace {

constexpr const char* kUsage =
    "usage: aca track-eval --bvh FILE | --cad60 FILE | --utkinect FILE [--json OUT] "
    "[--set \"KEY = VALUE\"]... [--lateral-px PX] [--depth M] [--noise-scale S] "
    "[--fir-bound TAPS [--fir-fit FILE]]\n";

int usage() {
  std::fputs(kUsage, stderr);
  return 2;
}

// A finite number within [0, max], or false (bad input -> usage error, exit 2).
bool parse_non_negative(const char* option, const char* text, double max, double& out) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v) || v < 0.0 || v > max) {
    std::fprintf(stderr, "track-eval: %s: '%s' is not a number within 0-%g\n", option, text, max);
    return false;
  }
  out = v;
  return true;
}

void print_mocap(const recordings::MocapEval& e) {
  std::printf(
      "frames %d evaluated (30 Hz; every phase of the clip, 4 noise draws)\n%-16s %10s %10s\n",
      e.frames, "joint", "raw mm", "filtered mm");
  for (std::size_t i = 0; i < kJointCount; ++i)
    std::printf("%-16s %10.1f %10.1f\n", kJointName[i], e.joint_rmse_raw_mm[i],
                e.joint_rmse_filtered_mm[i]);
  std::printf("%-16s %10.1f %10.1f", "all", e.rmse_raw_mm, e.rmse_filtered_mm);
  if (e.rmse_raw_mm > 0.0) {
    std::printf("  (filtered/raw %.0f %%)\n", 100.0 * e.rmse_filtered_mm / e.rmse_raw_mm);
  } else {
    std::printf("  (noise-free input: the filtered error is the lag)\n");
  }
  std::printf("100 ms ahead: prediction %.1f mm, hold %.1f mm\n", e.predict_100ms_mm,
              e.hold_100ms_mm);
  std::printf(
      "velocity between frames: rmse %.3f m/s, bias ratio %.3f; 100 ms ahead: rmse %.3f "
      "m/s, bias ratio %.3f\n",
      e.vel_rmse_mps, e.vel_bias_ratio, e.vel_rmse_100ms_mps, e.vel_bias_ratio_100ms);
  std::printf(
      "within 1/2/3 sigma: position %.1f / %.1f / %.1f %%, velocity %.1f / %.1f / %.1f %%\n",
      100 * e.sigma_coverage[0], 100 * e.sigma_coverage[1], 100 * e.sigma_coverage[2],
      100 * e.vel_sigma_coverage[0], 100 * e.vel_sigma_coverage[1], 100 * e.vel_sigma_coverage[2]);
  std::printf(
      "100 ms ahead, within 1/2/3 sigma: position %.1f / %.1f / %.1f %%, velocity %.1f / "
      "%.1f / %.1f %%\n",
      100 * e.sigma_coverage_100ms[0], 100 * e.sigma_coverage_100ms[1],
      100 * e.sigma_coverage_100ms[2], 100 * e.vel_sigma_coverage_100ms[0],
      100 * e.vel_sigma_coverage_100ms[1], 100 * e.vel_sigma_coverage_100ms[2]);
}

void print_fir_bound(const recordings::FirBound& b, const std::string& fitted_on) {
  std::printf("per-coordinate linear filter fitted on %s: %.1f mm (%.0f %% of raw %.1f mm)\n",
              fitted_on.c_str(), b.rmse_fir_mm, 100.0 * b.rmse_fir_mm / b.rmse_raw_mm,
              b.rmse_raw_mm);
}

void print_skeleton(const recordings::SkeletonEval& e) {
  std::printf("frames %d\n%-14s %10s %10s\n", e.frames, "frames ahead", "hold mm", "filter mm");
  for (std::size_t h = 0; h < recordings::kHorizons.size(); ++h)
    std::printf("%-14d %10.1f %10.1f\n", recordings::kHorizons[h], e.hold_err_mm[h],
                e.filter_err_mm[h]);
  std::printf("bone length sd: raw %.1f mm, filtered %.1f mm\n", e.bone_sd_raw_mm,
              e.bone_sd_filtered_mm);
}

}  // namespace

const char* const kTrackEvalUsage = kUsage;

int cmd_track_eval(int argc, char** argv) {
  std::string kind, file, json_out, overrides, fir_fit_file;
  double fir_taps = 0;
  recordings::MocapNoise noise;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (a + 1 >= argc) return usage();
    if (arg == "--bvh" || arg == "--cad60" || arg == "--utkinect") {
      kind = arg.substr(2);
      file = argv[++a];
    } else if (arg == "--set") {
      overrides += std::string(argv[++a]) + "\n";  // [tracking] keys, TOML syntax
    } else if (arg == "--lateral-px") {
      if (!parse_non_negative("--lateral-px", argv[++a], 100.0, noise.lateral_px)) return 2;
    } else if (arg == "--depth") {
      if (!parse_non_negative("--depth", argv[++a], 20.0, noise.mid_depth_m)) return 2;
    } else if (arg == "--noise-scale") {
      if (!parse_non_negative("--noise-scale", argv[++a], 100.0, noise.scale)) return 2;
    } else if (arg == "--fir-bound") {
      if (!parse_non_negative("--fir-bound", argv[++a], recordings::kMaxFirTaps, fir_taps))
        return 2;
      if (fir_taps != std::floor(fir_taps) || fir_taps < 1 || fir_taps > recordings::kMaxFirTaps) {
        std::fprintf(stderr, "track-eval: --fir-bound takes a whole number of taps, 1..%d\n",
                     recordings::kMaxFirTaps);
        return 2;
      }
    } else if (arg == "--fir-fit") {
      fir_fit_file = argv[++a];
    } else if (arg == "--json") {
      json_out = argv[++a];
    } else {
      return usage();
    }
  }
  if (kind.empty()) return usage();
  TrackingConfig config;
  if (!overrides.empty()) {
    config::ErrorSink errors("--set");
    const toml::table parsed = config::parse_text(overrides, "--set", errors);
    config::Section section(errors, parsed, "tracking");
    config::read_tracking_config(section, config);
    section.finish();
    if (!errors.ok()) {
      std::fprintf(stderr, "%s\n", errors.message().c_str());
      return 2;
    }
  }
  std::string json;
  if (kind == "bvh") {
    const recordings::BvhResult r = recordings::load_bvh(file);
    if (!r.error.empty()) {
      std::fprintf(stderr, "%s\n", r.error.c_str());
      return 2;
    }
    const recordings::MocapEval e = recordings::evaluate_mocap(r.motion, config, noise);
    print_mocap(e);
    json = recordings::to_json(e);
    if (fir_taps >= 1) {
      const recordings::BvhResult fit =
          fir_fit_file.empty() ? r : recordings::load_bvh(fir_fit_file);
      if (!fit.error.empty()) {
        std::fprintf(stderr, "%s\n", fit.error.c_str());
        return 2;
      }
      print_fir_bound(
          recordings::fir_bound(fit.motion, r.motion, static_cast<int>(fir_taps), noise),
          fir_fit_file.empty() ? file : fir_fit_file);
    }
  } else {
    const recordings::LoadResult r =
        kind == "cad60" ? recordings::load_cad60(file) : recordings::load_utkinect(file);
    if (!r.error.empty()) {
      std::fprintf(stderr, "%s\n", r.error.c_str());
      return 2;
    }
    const recordings::SkeletonEval e = recordings::evaluate_skeleton(r.sequence, config);
    print_skeleton(e);
    json = recordings::to_json(e);
  }
  if (!json_out.empty()) {
    std::ofstream out(json_out);
    out << json << "\n";
    if (!out) {
      std::fprintf(stderr, "%s: cannot write\n", json_out.c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace aca::app
