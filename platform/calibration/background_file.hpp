#pragma once
// The stored empty-cell background (docs/perception.md, "The stored background"): a small
// versioned binary file of the perception grid's per-cell statistics and the camera geometry it
// was taken with. Written by `aca calibrate --background` and the commissioning step, read at
// boot (camera.background_file). Host code: heap and exceptions-free file I/O.
//
// Layout (little-endian):
//   8 bytes  magic "ACABGND\0"
//   u32      version (kBackgroundFileVersion)
//   u32 x 3  image width, image height (pixels), grid step
//   f64 x 4  the intrinsics fx, fy, cx, cy (pixels) of the image
//   u32      learning frames
//   f32 x N  mean (mm) per cell, N = (width / step) * (height / step), row-major
//   f32 x N  variance (mm^2) per cell
//   u16 x N  frames with a reading per cell
//   u32      FNV-1a of every byte before it
#include <cstddef>
#include <string>

#include "firmware/perception/stored_background.hpp"

namespace aca::calibration {

inline constexpr unsigned kBackgroundFileVersion = 1;
std::size_t background_file_bytes();

// false with the reason in error (the file cannot be written).
bool write_background_file(const std::string& path, const perception::StoredBackground& b,
                           std::string& error);
// false with "PATH: what is wrong" in error: unreadable, wrong size, magic or version, another
// resolution or intrinsics than this build's Kinect, a checksum mismatch (a damaged file), a NaN
// or out-of-range statistic (check_stored_background).
bool read_background_file(const std::string& path, perception::StoredBackground& b,
                          std::string& error);

}  // namespace aca::calibration
