// Config, scenario and recording text: the loaders must refuse with a message or load, never
// crash; what they load is finite.
#include <cmath>
#include <string>

#include "platform/config/config_loader.hpp"
#include "platform/recordings/bvh.hpp"
#include "platform/recordings/skeleton_sequence.hpp"
#include "platform/sim/scenario.hpp"
#include "tests/fuzz/fuzz_entries.hpp"

namespace aca::fuzz {
namespace {

void require_finite(const std::vector<SkeletonMeasurement>& frames) {
  for (const SkeletonMeasurement& m : frames) {
    for (const Eigen::Vector3d& p : m.joint_kinect_m) require(p.allFinite(), "finite joints");
    require(m.time_ns >= 0, "non-negative frame times");
  }
}

// A loader's error must be its one line, starting with the file's name.
void require_message(const std::string& error, const std::string& file) {
  require(error.rfind(file, 0) == 0, "error starts with FILE");
  require(error.find('\n') == std::string::npos, "error is one line");
}

}  // namespace

int config_text(const std::uint8_t* data, std::size_t size) {
  const config::LoadResult r = config::load_config_text(as_text(data, size), "fuzz.toml");
  if (!r.config) require_message(r.error, "fuzz.toml:");
  return 0;
}

int scenario_text(const std::uint8_t* data, std::size_t size) {
  // Relative recording and config paths resolve in a folder that does not exist.
  const std::string path = "/nonexistent-aca-fuzz/scenario.toml";
  const sim::ScenarioLoad r = sim::load_scenario_text(as_text(data, size), path);
  if (!r.ok) {
    require_message(r.error, path + ":");
    return 0;
  }
  require(r.scenario.scripted_humans.size() + r.scenario.recorded_humans.size() <=
              static_cast<std::size_t>(sim::kMaxPeople),
          "people within the limit");
  require(r.scenario.faults.size() <= static_cast<std::size_t>(sim::kMaxScenarioFaults),
          "faults within the limit");
  require(std::isfinite(r.scenario.duration_s) && r.scenario.duration_s > 0, "finite duration");
  return 0;
}

int bvh(const std::uint8_t* data, std::size_t size) {
  const recordings::BvhResult r = recordings::parse_bvh(as_text(data, size), "fuzz.bvh");
  if (!r.error.empty()) {
    require_message(r.error, "fuzz.bvh:");
    return 0;
  }
  require(std::isfinite(r.motion.frame_time_s) && r.motion.frame_time_s > 0, "frame time");
  for (const auto& frame : r.motion.frames) {
    for (const Eigen::Vector3d& p : frame) require(p.allFinite(), "finite BVH joints");
  }
  for (const auto& frame : recordings::place_in_kinect_view(r.motion)) {
    for (const Eigen::Vector3d& p : frame) require(p.allFinite(), "finite placed joints");
  }
  return 0;
}

int cad60(const std::uint8_t* data, std::size_t size) {
  const recordings::LoadResult r = recordings::parse_cad60(as_text(data, size), "fuzz.txt");
  if (!r.error.empty()) require_message(r.error, "fuzz.txt");
  require_finite(r.sequence.frames);
  return 0;
}

int utkinect(const std::uint8_t* data, std::size_t size) {
  const recordings::LoadResult r = recordings::parse_utkinect(as_text(data, size), "fuzz.txt");
  if (!r.error.empty()) require_message(r.error, "fuzz.txt");
  require_finite(r.sequence.frames);
  return 0;
}

}  // namespace aca::fuzz
