#pragma once
// can-utils' `candump -l` log format, one frame a line:
//   (1699999999.123456) can0 123#DEADBEEF
// seconds.microseconds, interface, id (3 hex digits standard, 8 extended), '#', the data bytes
// in upper-case hex; a remote request is `123#R`. log2asc, canplayer and friends read it.
#include <cstddef>
#include <cstdio>

#include "core/time.hpp"
#include "platform/canlog/can_log_ring.hpp"

namespace aca::canlog {

// Writes one line (with '\n') into out; returns its length (0 if out is too small).
// epoch_ns is added to entry.time: the wall-clock time of the port clock's zero.
std::size_t format_candump_line(const CanLogEntry& entry, TimeNs epoch_ns, const char* interface,
                                char* out, std::size_t size);

// Drains the ring into file (off the loop); returns the lines written.
std::size_t drain_candump(CanLogRing& ring, std::FILE* file, TimeNs epoch_ns,
                          const char* interface);

}  // namespace aca::canlog
