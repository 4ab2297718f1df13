#pragma once
// Reading a whole input file (config, scenario, recording) before it is parsed: one place that
// refuses what is not a regular file (a directory opens and reads as empty on Linux, which would
// give defaults silently) and what exceeds the format's documented size limit, so a runaway input
// is refused up front instead of being parsed for minutes. Boot/tool code: it allocates.
#include <cstddef>
#include <string>

namespace aca::config {

// Upper bound of a config or scenario file (docs/scenarios.md, "Limits").
inline constexpr std::size_t kMaxTomlBytes = 1u << 20;

// Reads path into text; false with a message ("cannot open the file", "is a directory", "is
// larger than the N-byte limit") in error otherwise.
bool read_text_file(const std::string& path, std::size_t max_bytes, std::string& text,
                    std::string& error);

}  // namespace aca::config
