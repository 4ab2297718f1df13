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

// Documented limits (docs/kinect_sim.md, "fakenect recordings"): at most kMaxFakenectEntries
// INDEX lines, each entry at most kMaxFakenectGapS after the one before it (fakenect sleeps out
// the gap inside freenect_process_events, which would hold up close()).
inline constexpr int kMaxFakenectEntries = 100000;
inline constexpr double kMaxFakenectGapS = 2.0;

// True when dir holds an INDEX.txt whose every line is a fakenect entry "T-TIME-..." (T = d, r
// or a, TIME in seconds, never decreasing, within the gap limit) naming a regular file, and every
// depth entry (type 'd', as fakenect decides) has a one-line PGM header followed by at least one
// full 640x480 16-bit frame. On failure, writes "INDEX:LINE: entry: reason" into error.
bool validate_fakenect_recording(const char* dir, char* error, std::size_t error_size);

// Reads one depth frame of a recording (a 'd-*.pgm': one-line P5 header, 640x480 little-endian
// 11-bit raw disparities) into raw[640 * 480]; false with the reason when it is not one.
bool read_fakenect_depth(const char* path, std::uint16_t* raw, char* error, std::size_t error_size);

// True when the libfreenect this process runs is fakenect (resolved by the dynamic loader, e.g.
// via LD_LIBRARY_PATH=<libdir>/fakenect; libdir from pkg-config libfreenect).
bool running_fakenect();

}  // namespace aca::hal
