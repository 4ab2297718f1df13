// aca commission --config FILE: the commissioning steps (platform/commission,
// docs/commissioning.md) against the config's drives: the simulated cell's (drives.bus.backend =
// "sim", on virtual time) or the box's SocketCAN bus (in real time). Each step's result goes into
// the record the config names ([commissioning] record), which aca run needs before full speed.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "platform/app/args.hpp"
#include "platform/app/commands.hpp"
#include "platform/box/exit_status.hpp"
#include "platform/commission/commission_cells.hpp"
#include "platform/config/config_loader.hpp"
#include "platform/operator/ctl_client.hpp"
#if ACA_WITH_FREENECT
#include "platform/app/camera_steps.hpp"
#endif

namespace aca::app {
namespace {

constexpr const char* kUsage =
    "usage: aca commission --config FILE [--step NAME] [--views FILE] [--background DIR]\n"
    "                      [--sim-inverted J] [--sim-zero-shift J:DEG]\n"
    "  runs the steps drives, jog, limits, path, kinect_pose, background in order (or only\n"
    "  --step NAME) and writes each one's result into the config's [commissioning] record\n"
    "  --views FILE     kinect_pose: depth frames of the arm at known joints (aca calibrate)\n"
    "  --background DIR background: a fakenect recording of the empty cell\n"
    "  --sim-inverted J, --sim-zero-shift J:DEG  simulated drives only: joint J's drive (1..6)\n"
    "                   turns against its target (polarity 0x607E) or has its zero DEG off\n"
    "                   (home offset 0x607C), as a wrongly set-up drive would\n"
    "exit status: 0 every step run passed, 1 a step failed (or the record could not be\n"
    "written), 2 bad command line or config\n";

// "J" or "J:DEG" with J in 1..6.
bool parse_joint(const std::string& text, bool with_value, int& joint, double& value) {
  char* end = nullptr;
  const long j = std::strtol(text.c_str(), &end, 10);
  if (j < 1 || j > kArmJoints) return false;
  joint = static_cast<int>(j) - 1;
  if (!with_value) return *end == '\0';
  if (*end != ':') return false;
  value = std::strtod(end + 1, &end);
  return *end == '\0' && std::abs(value) <= 360.0;
}

// The sim-only knobs; false (and why) when one is malformed or the drives are real.
bool apply_sim_knobs(const Args& args, const Config& config, commission::SimCommissionCell* sim,
                     std::string& why) {
  if (!args.has("sim-inverted") && !args.has("sim-zero-shift")) return true;
  if (sim == nullptr) {
    why = "--sim-inverted and --sim-zero-shift act on simulated drives only";
    return false;
  }
  int joint = 0;
  double deg = 0.0;
  if (args.has("sim-inverted")) {
    if (!parse_joint(args.get("sim-inverted"), false, joint, deg)) {
      why = "--sim-inverted: expected a joint 1..6";
      return false;
    }
    sim->drive(joint).set_polarity_inverted(true);
  }
  if (args.has("sim-zero-shift")) {
    if (!parse_joint(args.get("sim-zero-shift"), true, joint, deg)) {
      why = "--sim-zero-shift: expected J:DEG, a joint 1..6 and degrees";
      return false;
    }
    const JointUnits units(config.drives.joints[static_cast<std::size_t>(joint)]);
    sim->drive(joint).set_home_offset_counts(static_cast<std::int32_t>(
        std::lround(deg * M_PI / 180.0 * std::abs(units.counts_per_rad()))));
  }
  return true;
}

commission::CommissionOptions camera_options(const Args& args, const Config& config) {
  commission::CommissionOptions options;
#if ACA_WITH_FREENECT
  if (args.has("views")) {
    const std::string views = args.get("views");
    options.calibrate = [views, &config](Eigen::Isometry3d& pose, std::string& error) {
      return kinect_pose_from_views(views, config, pose, error);
    };
  }
  if (args.has("background")) {
    const std::string dir = args.get("background");
    // Stored where the config names it (camera.background_file), the file boot loads.
    options.learn_background = [dir, &config](commission::BackgroundSummary& s, std::string& e) {
      return background_from_recording(dir, config, s, e, config.camera.background_file.data());
    };
  }
#else
  (void)args;
  (void)config;
#endif
  return options;
}

// The record so far: kept when it is of this config, else started afresh (a changed config
// invalidates every step measured with the old one).
commission::Record starting_record(const std::string& path, const std::string& hash) {
  commission::Record record;
  std::string error;
  if (std::FILE* f = std::fopen(path.c_str(), "r")) {
    std::fclose(f);
    if (!commission::read_record(path, record, error)) {
      std::fprintf(stderr, "aca commission: %s (starting a new record)\n", error.c_str());
      record = {};
    } else if (record.config_hash != hash) {
      std::fprintf(stderr, "aca commission: %s was measured with another config: new record\n",
                   path.c_str());
      record = {};
    }
  }
  return record;
}

}  // namespace

const char* const kCommissionUsage = kUsage;

int cmd_commission(int argc, char** argv) {
  Args args(argc, argv,
            {"config", "step", "views", "background", "sim-inverted", "sim-zero-shift"});
  if (!args.ok() || !args.has("config")) {
    std::fprintf(stderr, "aca commission: %s\n%s",
                 args.ok() ? "--config is required" : args.error().c_str(), kUsage);
    return box::kExitBadInput;
  }
  const std::string config_path = args.get("config");
  const config::LoadResult loaded = config::load_config(config_path);
  if (!loaded.config) {
    std::fprintf(stderr, "%s\n", loaded.error.c_str());
    return box::kExitBadInput;
  }
  const Config& config = *loaded.config;
  const std::string record_path(config.commissioning.record.data());
  if (record_path.empty()) {
    std::fprintf(stderr, "%s: commissioning.record: no record file configured\n",
                 config_path.c_str());
    return box::kExitBadInput;
  }
  const std::string step = args.get("step");
  bool known = step.empty();
  for (const std::string_view name : commission::kStepNames) known = known || step == name;
  if (!known) {
    std::fprintf(stderr, "aca commission: --step: unknown step '%s'\n%s", step.c_str(), kUsage);
    return box::kExitBadInput;
  }
  std::string error;
  const std::string hash = commission::config_file_hash(config_path, error);
  if (hash.empty()) {
    std::fprintf(stderr, "aca commission: %s\n", error.c_str());
    return box::kExitRunTimeError;
  }

  // Two CANopen masters on one bus would fight over the drives: not while aca run answers.
  const std::string socket(config.operator_ui.socket_path.data());
  if (!socket.empty() && op::ctl_request(socket, "status", 500).ok) {
    std::fprintf(stderr, "aca commission: aca run is running (it answers on %s): stop it first\n",
                 socket.c_str());
    return box::kExitRunTimeError;
  }
  std::unique_ptr<commission::SimCommissionCell> sim;
  std::unique_ptr<commission::SocketCanCommissionCell> real;
  commission::CommissionCell* cell = nullptr;
  if (config.drives.bus.backend == CanBackend::kSim) {
    sim = std::make_unique<commission::SimCommissionCell>(config);
    cell = sim.get();
  } else {
    real = std::make_unique<commission::SocketCanCommissionCell>();
    if (!real->open(config, error)) {
      std::fprintf(stderr, "aca commission: %s\n", error.c_str());
      return box::kExitRunTimeError;
    }
    cell = real.get();
  }
  if (!apply_sim_knobs(args, config, sim.get(), error)) {
    std::fprintf(stderr, "aca commission: %s\n%s", error.c_str(), kUsage);
    return box::kExitBadInput;
  }

  commission::Record record = starting_record(record_path, hash);
  record.aca_version = aca_version();
  record.config_file = config_path;
  record.config_hash = hash;
  bool all_passed = true;
  {
    commission::Commissioner commissioner(config, *cell, camera_options(args, config));
    for (const std::string_view name : commission::kStepNames) {
      if (!step.empty() && step != name) continue;
      commission::StepResult r = commissioner.run(name);
      std::printf("%-12s %s  %s\n", r.name.c_str(), r.passed ? "PASS" : "FAIL", r.message.c_str());
      all_passed = all_passed && r.passed;
      record.put(std::move(r));
    }
  }
  record.written_utc = commission::utc_now();
  if (!commission::write_record(record_path, record, error)) {
    std::fprintf(stderr, "aca commission: %s\n", error.c_str());
    return box::kExitRunTimeError;
  }
  const commission::RecordCheck check = commission::check_record(config, config_path);
  if (check.valid) {
    std::printf("record %s: complete: aca run may run at full speed\n", record_path.c_str());
  } else {
    std::printf("record incomplete: %s\n", check.reason.c_str());
  }
  return all_passed ? box::kExitClean : box::kExitRunTimeError;
}

}  // namespace aca::app
