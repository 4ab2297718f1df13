#pragma once
// The fuzzers' entry functions, one per input the firmware or the platform parses or decodes.
// Each is built twice: into a libFuzzer target with clang (libfuzzer_main.cpp, `make fuzz`), and
// into the ordinary test suite with g++ (tests/fuzz/replay), which feeds every stored crash
// input (tests/fuzz/regressions/<name>/) to the same function. An entry returns 0; a broken
// property (a NaN, a drive enabled from garbage) aborts through require(), like a crash.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

namespace aca::fuzz {

using Entry = int (*)(const std::uint8_t* data, std::size_t size);

int config_text(const std::uint8_t* data, std::size_t size);
int scenario_text(const std::uint8_t* data, std::size_t size);
int bvh(const std::uint8_t* data, std::size_t size);
int cad60(const std::uint8_t* data, std::size_t size);
int utkinect(const std::uint8_t* data, std::size_t size);
int fakenect(const std::uint8_t* data, std::size_t size);
int can_master(const std::uint8_t* data, std::size_t size);
int perception(const std::uint8_t* data, std::size_t size);
int ukf(const std::uint8_t* data, std::size_t size);

struct NamedEntry {
  const char* name;
  Entry entry;
};
inline constexpr NamedEntry kEntries[] = {{"config_text", &config_text},
                                          {"scenario_text", &scenario_text},
                                          {"bvh", &bvh},
                                          {"cad60", &cad60},
                                          {"utkinect", &utkinect},
                                          {"fakenect", &fakenect},
                                          {"can_master", &can_master},
                                          {"perception", &perception},
                                          {"ukf", &ukf}};

// Aborts with the property's name when it does not hold (the fuzzer keeps the input).
void require(bool holds, const char* property);

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Reads fixed-size values off the input; past its end every value reads as zero.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  template <typename T>
  T take() {
    T value{};
    const std::size_t n = sizeof(T) <= size_ - pos_ ? sizeof(T) : size_ - pos_;
    std::memcpy(&value, data_ + pos_, n);
    pos_ += n;
    return value;
  }
  bool empty() const { return pos_ >= size_; }
  std::size_t left() const { return size_ - pos_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace aca::fuzz
