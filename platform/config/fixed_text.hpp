#pragma once
// A string key into a fixed, zero-terminated array (the firmware's config holds no heap).
#include <array>
#include <cstring>
#include <string>
#include <string_view>

#include "platform/config/toml_section.hpp"

namespace aca::config {

template <std::size_t N>
void read_fixed_text(Section& s, std::string_view key, std::array<char, N>& out) {
  std::string value(out.data());
  s.text(key, value);
  if (value.size() >= N) {
    s.error_at(key, "must be at most " + std::to_string(N - 1) + " characters");
    return;
  }
  out.fill('\0');
  std::memcpy(out.data(), value.data(), value.size());
}

}  // namespace aca::config
