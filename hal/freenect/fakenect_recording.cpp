#include "hal/freenect/fakenect_recording.hpp"

#include <dlfcn.h>
#include <libfreenect.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

namespace aca::hal {
namespace {

// Header line of a fakenect PGM ("P5 640 480 65535\n"): its length including the newline, or 0
// when the first 64 bytes hold no newline or the header is not a 640x480 P5 image.
std::size_t pgm_header_bytes(std::ifstream& in) {
  char header[64] = {};
  in.read(header, sizeof(header) - 1);
  const char* newline = std::strchr(header, '\n');
  if (newline == nullptr) return 0;
  int width = 0, height = 0, maxval = 0;
  if (std::sscanf(header, "P5 %d %d %d", &width, &height, &maxval) != 3) return 0;
  if (width != 640 || height != 480) return 0;
  return static_cast<std::size_t>(newline - header) + 1;
}

// Why an opened depth file is not a fakenect frame ("" when it is); leaves the stream at the
// first pixel.
std::string depth_file_problem(std::ifstream& file) {
  file.seekg(0, std::ios::end);
  const std::size_t size = static_cast<std::size_t>(file.tellg());
  file.seekg(0);
  const std::size_t header = pgm_header_bytes(file);
  if (header == 0) return "not a 640x480 P5 PGM";
  if (size < header + kDepthFrameBytes) {
    return "truncated (" + std::to_string(size - header) + " of " +
           std::to_string(kDepthFrameBytes) + " bytes)";
  }
  file.clear();
  file.seekg(static_cast<std::streamoff>(header));
  return "";
}

bool fail(char* error, std::size_t error_size, const std::string& message) {
  std::snprintf(error, error_size, "%s", message.c_str());
  return false;
}

}  // namespace

bool validate_fakenect_recording(const char* dir, char* error, std::size_t error_size) {
  const std::string index_path = std::string(dir) + "/INDEX.txt";
  std::ifstream index(index_path);
  if (!index) {
    return fail(error, error_size, index_path + ":0: (file): cannot open the recording's index");
  }
  std::string line;
  int frames = 0;
  double previous_time = -1.0;
  for (int line_no = 1; std::getline(index, line); ++line_no) {
    const std::string where = index_path + ":" + std::to_string(line_no) + ": ";
    if (line_no > kMaxFakenectEntries) {
      return fail(error, error_size,
                  where + "more than " + std::to_string(kMaxFakenectEntries) + " entries");
    }
    // fakenect takes the first letter as the entry's type and the number after "X-" as its
    // recording time, and sleeps out the difference to the previous entry.
    char* end = nullptr;
    const double time = line.size() > 2 && line[1] == '-' ? std::strtod(line.c_str() + 2, &end) : 0;
    if (end == nullptr || end == line.c_str() + 2 || *end != '-' || !(time >= 0.0) ||
        !std::isfinite(time)) {
      return fail(error, error_size, where + "'" + line + "': not a fakenect entry (X-TIME-...)");
    }
    if (line[0] != 'd' && line[0] != 'r' && line[0] != 'a')
      return fail(error, error_size, where + line + ": entry type is not d, r or a");
    if (previous_time >= 0.0 && time < previous_time)
      return fail(error, error_size, where + line + ": recording time goes backwards");
    if (previous_time >= 0.0 && time - previous_time > kMaxFakenectGapS) {
      return fail(error, error_size,
                  where + line + ": more than " + std::to_string(kMaxFakenectGapS) +
                      " s after the previous entry (fakenect would sleep it out)");
    }
    previous_time = time;
    const std::string path = std::string(dir) + "/" + line;
    // A directory opens with fopen; fakenect then takes its size as the frame's and allocates it.
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0)
      return fail(error, error_size, where + line + ": cannot open");
    if (!S_ISREG(info.st_mode))
      return fail(error, error_size, where + line + ": not a regular file");
    std::ifstream file(path, std::ios::binary);
    if (!file) return fail(error, error_size, where + line + ": cannot open");
    if (line[0] != 'd') continue;  // rgb and accelerometer entries: not handed to us
    const std::string problem = depth_file_problem(file);
    if (!problem.empty()) return fail(error, error_size, where + line + ": " + problem);
    ++frames;
  }
  if (frames == 0) return fail(error, error_size, index_path + ":0: (index): no depth frames");
  return true;
}

bool read_fakenect_depth(const char* path, std::uint16_t* raw, char* error,
                         std::size_t error_size) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return fail(error, error_size, std::string(path) + ": cannot open");
  const std::string problem = depth_file_problem(file);
  if (!problem.empty()) return fail(error, error_size, std::string(path) + ": " + problem);
  unsigned char bytes[2 * 640];
  for (int row = 0; row < 480; ++row) {
    file.read(reinterpret_cast<char*>(bytes), sizeof(bytes));
    for (int col = 0; col < 640; ++col) {
      raw[row * 640 + col] = static_cast<std::uint16_t>(bytes[2 * col] | bytes[2 * col + 1] << 8);
    }
  }
  return true;
}

bool running_fakenect() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&freenect_init), &info) == 0 || info.dli_fname == nullptr) {
    return false;
  }
  return std::strstr(info.dli_fname, "fakenect") != nullptr;
}

}  // namespace aca::hal
