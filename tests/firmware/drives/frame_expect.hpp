#pragma once
// Compares an encoded frame with one written by hand from the standard.
#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>

#include "hal/can_port.hpp"

namespace aca::test {

inline ::testing::AssertionResult frame_is(const hal::CanFrame& f, std::uint32_t id,
                                           std::initializer_list<std::uint8_t> bytes) {
  if (f.id != id) return ::testing::AssertionFailure() << "id " << std::hex << f.id;
  if (f.dlc != bytes.size()) return ::testing::AssertionFailure() << "dlc " << int(f.dlc);
  int i = 0;
  for (std::uint8_t b : bytes) {
    if (f.data[static_cast<std::size_t>(i)] != b)
      return ::testing::AssertionFailure()
             << "byte " << i << " is " << std::hex << int(f.data[static_cast<std::size_t>(i)]);
    ++i;
  }
  if (f.extended || f.rtr) return ::testing::AssertionFailure() << "extended/rtr set";
  return ::testing::AssertionSuccess();
}

inline hal::CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  hal::CanFrame f;
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  int i = 0;
  for (std::uint8_t b : bytes) f.data[static_cast<std::size_t>(i++)] = b;
  return f;
}

}  // namespace aca::test
