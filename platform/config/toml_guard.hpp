#pragma once
// Checks TOML text before it reaches toml++. Debian's toml++ 3.3.0 has undefined behaviour
// (TOML_UNREACHABLE in is_non_ascii_horizontal_whitespace, fixed upstream later) when it meets a
// non-ASCII character where whitespace may stand: U+00A1..U+0499 or U+FB06..U+FEFE outside a
// string or comment, e.g. the two bytes C3 A9 ("é") or EF B2 BF on their own. TOML 1.0 allows
// non-ASCII only inside strings and comments, so refusing it elsewhere loses no valid file.
// The guard also refuses what TOML forbids everywhere: invalid UTF-8 and control characters
// other than tab, newline and carriage return.
#include <cstdint>
#include <string>
#include <string_view>

namespace aca::config {

// True when text may be given to toml++; otherwise the 1-based line and what is wrong.
bool check_toml_text(std::string_view text, std::int64_t& line, std::string& message);

}  // namespace aca::config
