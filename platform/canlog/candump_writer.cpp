#include "platform/canlog/candump_writer.hpp"

#include <cinttypes>

namespace aca::canlog {

std::size_t format_candump_line(const CanLogEntry& entry, TimeNs epoch_ns, const char* interface,
                                char* out, std::size_t size) {
  const TimeNs t = entry.time + epoch_ns;
  const hal::CanFrame& f = entry.frame;
  int n = std::snprintf(out, size, "(%010" PRId64 ".%06" PRId64 ") %s %0*" PRIX32 "#", t / kNsPerS,
                        (t % kNsPerS) / kNsPerUs, interface, f.extended ? 8 : 3, f.id);
  if (n < 0 || static_cast<std::size_t>(n) >= size) return 0;
  auto used = static_cast<std::size_t>(n);
  if (f.rtr) {
    n = std::snprintf(out + used, size - used, "R\n");
  } else {
    for (int i = 0; i < f.dlc && i < 8; ++i) {
      n = std::snprintf(out + used, size - used, "%02X", f.data[static_cast<std::size_t>(i)]);
      if (n < 0 || used + static_cast<std::size_t>(n) >= size) return 0;
      used += static_cast<std::size_t>(n);
    }
    n = std::snprintf(out + used, size - used, "\n");
  }
  if (n < 0 || used + static_cast<std::size_t>(n) >= size) return 0;
  return used + static_cast<std::size_t>(n);
}

std::size_t drain_candump(CanLogRing& ring, std::FILE* file, TimeNs epoch_ns,
                          const char* interface) {
  std::size_t lines = 0;
  CanLogEntry e;
  char line[96];
  while (ring.pop(e)) {
    const std::size_t n = format_candump_line(e, epoch_ns, interface, line, sizeof line);
    if (n > 0 && std::fwrite(line, 1, n, file) == n) ++lines;
  }
  return lines;
}

}  // namespace aca::canlog
