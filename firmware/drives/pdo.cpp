#include "firmware/drives/pdo.hpp"

#include "firmware/drives/canopen.hpp"

namespace aca::canopen {

namespace {

// Both PDOs carry a u16 word then an i32: one layout, two meanings.
hal::CanFrame encode_word_and_counts(std::uint32_t id, std::uint16_t word, std::int32_t counts) {
  hal::CanFrame f;
  f.id = id;
  f.dlc = 6;
  put_le(f, 0, 2, word);
  put_le(f, 2, 4, static_cast<std::uint32_t>(counts));
  return f;
}

bool decode_word_and_counts(const hal::CanFrame& f, std::uint16_t& word, std::int32_t& counts) {
  if (f.dlc != 6 || f.rtr) return false;
  word = static_cast<std::uint16_t>(get_le(f, 0, 2));
  counts = static_cast<std::int32_t>(get_le(f, 2, 4));
  return true;
}

}  // namespace

hal::CanFrame encode_rpdo1(std::uint8_t node, const Rpdo1& pdo) {
  return encode_word_and_counts(kRpdo1Base + node, pdo.controlword, pdo.target_counts);
}

hal::CanFrame encode_tpdo1(std::uint8_t node, const Tpdo1& pdo) {
  return encode_word_and_counts(kTpdo1Base + node, pdo.statusword, pdo.position_counts);
}

bool decode_rpdo1(const hal::CanFrame& frame, Rpdo1& out) {
  return decode_word_and_counts(frame, out.controlword, out.target_counts);
}

bool decode_tpdo1(const hal::CanFrame& frame, Tpdo1& out) {
  return decode_word_and_counts(frame, out.statusword, out.position_counts);
}

}  // namespace aca::canopen
