// aca track-eval --bvh FILE | --cad60 FILE | --utkinect FILE [--json OUT] [--set "KEY = VALUE"]...
// Accuracy of the skeleton tracker on a recording (platform/recordings/track_eval.hpp).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "platform/app/commands.hpp"
#include "platform/config/tracking_config_reader.hpp"
#include "platform/recordings/track_eval.hpp"

namespace aca::app {
namespace {

int usage() {
  std::fprintf(stderr,
               "usage: aca track-eval --bvh FILE | --cad60 FILE | --utkinect FILE [--json OUT] "
               "[--set \"KEY = VALUE\"]...\n");
  return 2;
}

void print_mocap(const recordings::MocapEval& e) {
  std::printf(
      "frames %d evaluated (30 Hz; every phase of the clip, 4 noise draws)\n%-16s %10s %10s\n",
      e.frames, "joint", "raw mm", "filtered mm");
  for (std::size_t i = 0; i < kJointCount; ++i)
    std::printf("%-16s %10.1f %10.1f\n", kJointName[i], e.joint_rmse_raw_mm[i],
                e.joint_rmse_filtered_mm[i]);
  std::printf("%-16s %10.1f %10.1f  (filtered/raw %.0f %%)\n", "all", e.rmse_raw_mm,
              e.rmse_filtered_mm, 100.0 * e.rmse_filtered_mm / e.rmse_raw_mm);
  std::printf("100 ms ahead: prediction %.1f mm, hold %.1f mm\n", e.predict_100ms_mm,
              e.hold_100ms_mm);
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

int cmd_track_eval(int argc, char** argv) {
  std::string kind, file, json_out, overrides;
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
      noise.lateral_px = std::atof(argv[++a]);
    } else if (arg == "--depth") {
      noise.mid_depth_m = std::atof(argv[++a]);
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
    toml::parse_result parsed = toml::parse(overrides);
    if (!parsed) {
      std::fprintf(stderr, "--set: %s\n", std::string(parsed.error().description()).c_str());
      return 2;
    }
    config::Section section(errors, parsed.table(), "tracking");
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
