// A fakenect recording: the input is the INDEX text, a NUL byte, then the bytes of every file it
// names (one PGM, written under each plain name; a name ending ".dir" becomes a directory). The
// validator must refuse what fakenect cannot replay safely, and whatever it accepts must read as
// full frames, and goes through the backend's on_depth as fakenect hands it over: the file's
// bytes just past the header line, at whatever alignment that leaves (an odd one, for real files).
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "hal/freenect/fakenect_recording.hpp"
#include "hal/freenect/freenect_camera.hpp"
#include "hal/posix/monotonic_clock.hpp"
#include "tests/fuzz/fuzz_entries.hpp"

namespace aca::fuzz {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxFiles = 16;

// A name that stays inside the recording's folder.
bool plain_name(const std::string& name) {
  return !name.empty() && name.size() <= 64 && name.find('/') == std::string::npos && name != "." &&
         name != ".." && name.find('\0') == std::string::npos;
}

std::array<std::uint16_t, 640 * 480> g_raw;

}  // namespace

int fakenect(const std::uint8_t* data, std::size_t size) {
  static const fs::path dir =
      fs::temp_directory_path() / ("aca_fuzz_fakenect_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string_view input = as_text(data, size);
  const std::size_t nul = input.find('\0');
  const std::string_view index = input.substr(0, nul);
  const std::string_view file = nul == std::string_view::npos ? "" : input.substr(nul + 1);
  std::ofstream(dir / "INDEX.txt", std::ios::binary).write(index.data(), index.size());
  std::size_t pos = 0;
  for (int n = 0; n < kMaxFiles && pos < index.size(); ++n) {
    const std::size_t end = std::min(index.find('\n', pos), index.size());
    const std::string name(index.substr(pos, end - pos));
    pos = end + 1;
    if (!plain_name(name) || fs::exists(dir / name)) continue;
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".dir") == 0) {
      fs::create_directory(dir / name);
    } else {
      std::ofstream(dir / name, std::ios::binary).write(file.data(), file.size());
    }
  }
  char error[512];
  if (hal::validate_fakenect_recording(dir.c_str(), error, sizeof error)) {
    std::ifstream lines(dir / "INDEX.txt");
    std::string name;
    while (std::getline(lines, name)) {
      if (name.empty() || name[0] != 'd') continue;
      require(hal::read_fakenect_depth((dir / name).c_str(), g_raw.data(), error, sizeof error),
              "every accepted depth entry reads as a full frame");
      std::ifstream in(dir / name, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
      static hal::MonotonicClock clock;
      static hal::FreenectCamera camera(clock);
      camera.on_depth(bytes.data() + bytes.find('\n') + 1);
    }
  } else {
    require(error[0] != '\0', "a refusal says why");
  }
  return 0;
}

}  // namespace aca::fuzz
