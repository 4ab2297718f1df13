#pragma once
// Checks a fakenect recording before libfreenect's fakenect replay touches it. Debian's fakenect
// (0.5.3) handles bad input by calling exit(1) (no INDEX.txt, a listed file that does not open,
// a PGM without a header line) or by reading past its buffer (a truncated frame), inside
// freenect_process_events on the pump thread. The backend therefore validates the whole
// recording up front and reports kNoDevice instead of letting the process die.
#include <cstddef>
#include <cstdint>

namespace aca::hal {

inline constexpr std::size_t kDepthFrameBytes = 640 * 480 * 2;  // 11-bit raw, little-endian u16

// True when dir holds an INDEX.txt whose every line names a readable file, and every depth
// ('d-') file has a one-line PGM header followed by at least one full 640x480 16-bit frame.
// On failure, writes the reason into error.
bool validate_fakenect_recording(const char* dir, char* error, std::size_t error_size);

// Reads one depth frame of a recording (a 'd-*.pgm': one-line P5 header, 640x480 little-endian
// 11-bit raw disparities) into raw[640 * 480]; false with the reason when it is not one.
bool read_fakenect_depth(const char* path, std::uint16_t* raw, char* error, std::size_t error_size);

// True when the libfreenect this process runs is fakenect (resolved by the dynamic loader, e.g.
// via LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/fakenect).
bool running_fakenect();

}  // namespace aca::hal
