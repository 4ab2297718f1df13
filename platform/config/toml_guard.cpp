#include "platform/config/toml_guard.hpp"

#include <cstdio>

namespace aca::config {
namespace {

// Decodes the UTF-8 sequence at text[i]: its code point and length, or length 0 when it is not
// valid UTF-8 (truncated, overlong, a surrogate, beyond U+10FFFF, a stray continuation byte).
struct Decoded {
  char32_t code_point = 0;
  std::size_t length = 0;
};

Decoded decode_utf8(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  if (lead < 0x80) return {lead, 1};
  std::size_t length = 0;
  char32_t cp = 0;
  char32_t min = 0;
  if ((lead & 0xE0) == 0xC0) {
    length = 2, cp = lead & 0x1F, min = 0x80;
  } else if ((lead & 0xF0) == 0xE0) {
    length = 3, cp = lead & 0x0F, min = 0x800;
  } else if ((lead & 0xF8) == 0xF0) {
    length = 4, cp = lead & 0x07, min = 0x10000;
  } else {
    return {};
  }
  if (i + length > text.size()) return {};
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return {};
    cp = (cp << 6) | (byte(i + k) & 0x3F);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return {};
  return {cp, length};
}

// The code points toml++ 3.3.0's whitespace table maps to TOML_UNREACHABLE (its 1018-wide
// blocks 0, 11 and 63 from U+00A0, minus the three it answers first: U+00A0, U+3000, U+FEFF).
bool tomlpp_unreachable(char32_t c) {
  return (c >= 0xA1 && c <= 0x499) || (c >= 0x2C3E && c <= 0x3037 && c != 0x3000) ||
         (c >= 0xFB06 && c <= 0xFEFE);
}

bool forbidden_control(char32_t c) {
  return (c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F;
}

std::string describe(const char* what, std::uint32_t value, const char* format) {
  char text[96];
  std::snprintf(text, sizeof text, format, what, value);
  return text;
}

enum class Mode { kCode, kComment, kBasic, kMultiBasic, kLiteral, kMultiLiteral };

}  // namespace

bool check_toml_text(std::string_view text, std::int64_t& line, std::string& message) {
  line = 1;
  Mode mode = Mode::kCode;
  std::size_t i = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;  // a byte order mark is fine
  const auto starts = [&](std::size_t at, std::string_view s) {
    return text.substr(at, s.size()) == s;
  };
  while (i < text.size()) {
    const Decoded d = decode_utf8(text, i);
    if (d.length == 0) {
      message = describe("invalid UTF-8", static_cast<unsigned char>(text[i]), "%s (byte 0x%02X)");
      return false;
    }
    const char32_t c = d.code_point;
    if (forbidden_control(c)) {
      message = describe("control character", c, "%s U+%04X");
      return false;
    }
    if (tomlpp_unreachable(c)) {
      message =
          describe("character", c, "%s U+%04X is not supported (toml++ 3.3; a \\u escape is)");
      return false;
    }
    if (c >= 0x80 && mode == Mode::kCode) {
      message = describe("non-ASCII character", c, "%s U+%04X outside a string or comment");
      return false;
    }
    std::size_t next = i + d.length;
    if (c == '\n') {
      ++line;
      // A newline ends a comment; in a single-line string it is toml++'s error, and reading on
      // as code is the stricter choice.
      if (mode == Mode::kComment || mode == Mode::kBasic || mode == Mode::kLiteral)
        mode = Mode::kCode;
    } else {
      switch (mode) {
        case Mode::kCode:
          if (c == '#') {
            mode = Mode::kComment;
          } else if (c == '"') {
            mode = starts(i, "\"\"\"") ? Mode::kMultiBasic : Mode::kBasic;
            if (mode == Mode::kMultiBasic) next = i + 3;
          } else if (c == '\'') {
            mode = starts(i, "'''") ? Mode::kMultiLiteral : Mode::kLiteral;
            if (mode == Mode::kMultiLiteral) next = i + 3;
          }
          break;
        case Mode::kComment:
          break;
        case Mode::kBasic:
        case Mode::kMultiBasic:
          // An escaped quote or backslash never ends the string; other escapes are plain text.
          if (c == '\\' && next < text.size() && (text[next] == '"' || text[next] == '\\')) {
            ++next;
          } else if (c == '"' && mode == Mode::kBasic) {
            mode = Mode::kCode;
          } else if (c == '"' && starts(i, "\"\"\"")) {
            next = i + 3;
            // Up to two quotes before the closing delimiter belong to the string.
            while (next < text.size() && next < i + 5 && text[next] == '"') ++next;
            mode = Mode::kCode;
          }
          break;
        case Mode::kLiteral:
          if (c == '\'') mode = Mode::kCode;
          break;
        case Mode::kMultiLiteral:
          if (c == '\'' && starts(i, "'''")) {
            next = i + 3;
            while (next < text.size() && next < i + 5 && text[next] == '\'') ++next;
            mode = Mode::kCode;
          }
          break;
      }
    }
    i = next;
  }
  return true;
}

}  // namespace aca::config
