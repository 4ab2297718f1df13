#pragma once
// Checks TOML text before it reaches toml++. Debian's toml++ 3.3.0 has undefined behaviour
// (TOML_UNREACHABLE in is_non_ascii_horizontal_whitespace, fixed upstream later) when it asks
// whether a code point of U+00A1..U+0499, U+2C3E..U+3037 or U+FB06..U+FEFE is whitespace: the
// minimal triggers are the two bytes C3 A9 ("é") or the three bytes EF B2 BF on their own. It
// asks wherever whitespace may stand, and its scanner reads on past where TOML's grammar would
// stop (`x = 0"é` reaches it: found by fuzzing), so the guard refuses those code points
// everywhere, strings and comments included (inside a string, write one as a \u escape); other
// non-ASCII is refused outside strings and comments, where TOML 1.0 never allows it. It also
// refuses what TOML forbids everywhere: invalid UTF-8 and control characters other than tab, CR
// and LF.
#include <cstdint>
#include <string>
#include <string_view>

namespace aca::config {

// True when text may be given to toml++; otherwise the 1-based line and what is wrong.
bool check_toml_text(std::string_view text, std::int64_t& line, std::string& message);

}  // namespace aca::config
