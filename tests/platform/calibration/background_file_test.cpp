// The stored background's file (platform/calibration/background_file): written and read back
// exactly; every kind of bad file refused with its reason, never a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "platform/calibration/background_file.hpp"

namespace aca::calibration {
namespace {

perception::StoredBackground g_written;
perception::StoredBackground g_read;

std::string temp_path(const char* name) {
  return ::testing::TempDir() + "/" + name;
}

std::vector<char> bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

class BackgroundFile : public ::testing::Test {
 protected:
  void SetUp() override {
    g_written.frames = 30;
    for (int c = 0; c < perception::kGridCells; ++c) {
      g_written.mean_mm[c] = 1000.0f + static_cast<float>(c % 3000);
      g_written.var_mm2[c] = 4.0f + static_cast<float>(c % 17);
      g_written.valid[c] = static_cast<std::uint16_t>(c % 31);
    }
    path_ = temp_path("background.bg");
    std::string error;
    ASSERT_TRUE(write_background_file(path_, g_written, error)) << error;
  }
  // Reading `bytes` as a file: the error, "" when it was read.
  std::string read_error(const std::vector<char>& bytes) {
    const std::string bad = temp_path("bad.bg");
    write_bytes(bad, bytes);
    std::string error;
    return read_background_file(bad, g_read, error) ? "" : error;
  }
  std::string path_;
};

TEST_F(BackgroundFile, RoundTripIsExact) {
  EXPECT_EQ(bytes_of(path_).size(), background_file_bytes());
  std::string error;
  ASSERT_TRUE(read_background_file(path_, g_read, error)) << error;
  EXPECT_EQ(g_read.frames, 30);
  EXPECT_EQ(std::memcmp(g_read.mean_mm.data(), g_written.mean_mm.data(), sizeof g_read.mean_mm), 0);
  EXPECT_EQ(std::memcmp(g_read.var_mm2.data(), g_written.var_mm2.data(), sizeof g_read.var_mm2), 0);
  EXPECT_EQ(g_read.valid, g_written.valid);
}

TEST_F(BackgroundFile, MissingFileIsRefused) {
  std::string error;
  EXPECT_FALSE(read_background_file(temp_path("none.bg"), g_read, error));
  EXPECT_NE(error.find("cannot be read"), std::string::npos) << error;
}

TEST_F(BackgroundFile, TruncatedPaddedOrEmptyFileIsRefused) {
  std::vector<char> bytes = bytes_of(path_);
  std::vector<char> cut(bytes.begin(), bytes.begin() + static_cast<long>(bytes.size() / 2));
  EXPECT_NE(read_error(cut).find("truncated"), std::string::npos) << read_error(cut);
  bytes.push_back(0);
  EXPECT_NE(read_error(bytes).find("truncated or padded"), std::string::npos);
  EXPECT_NE(read_error({}).find("not an ACA background file"), std::string::npos);
}

TEST_F(BackgroundFile, WrongMagicVersionOrCameraIsRefused) {
  std::vector<char> bytes = bytes_of(path_);
  std::vector<char> magic = bytes;
  magic[0] = 'X';
  EXPECT_NE(read_error(magic).find("not an ACA background file"), std::string::npos);
  std::vector<char> version = bytes;
  version[8] = 2;
  EXPECT_NE(read_error(version).find("version 2, this build reads version 1"), std::string::npos)
      << read_error(version);
  std::vector<char> width = bytes;
  width[12] = 0x40;  // 640 = 0x280 -> 0x240 = 576
  EXPECT_NE(read_error(width).find("taken at 576x480"), std::string::npos) << read_error(width);
  std::vector<char> fx = bytes;
  fx[24 + 7] ^= 0x01;  // fx's sign and exponent byte
  EXPECT_NE(read_error(fx).find("other camera intrinsics"), std::string::npos) << read_error(fx);
}

TEST_F(BackgroundFile, DamagedContentsFailTheChecksum) {
  std::vector<char> bytes = bytes_of(path_);
  bytes[bytes.size() / 2] ^= 0x10;
  EXPECT_NE(read_error(bytes).find("checksum"), std::string::npos) << read_error(bytes);
}

TEST_F(BackgroundFile, NanOrOutOfRangeStatisticsAreRefusedWithTheCell) {
  std::string error;
  g_written.mean_mm[4321] = std::nanf("");
  ASSERT_TRUE(write_background_file(path_, g_written, error));
  EXPECT_FALSE(read_background_file(path_, g_read, error));
  EXPECT_NE(error.find("cell 4321"), std::string::npos) << error;
  g_written.mean_mm[4321] = 1000.0f;
  g_written.var_mm2[5] = -1.0f;
  ASSERT_TRUE(write_background_file(path_, g_written, error));
  EXPECT_FALSE(read_background_file(path_, g_read, error));
  EXPECT_NE(error.find("variance"), std::string::npos) << error;
  g_written.var_mm2[5] = 4.0f;
  g_written.mean_mm[6] = 20000.0f;
  ASSERT_TRUE(write_background_file(path_, g_written, error));
  EXPECT_FALSE(read_background_file(path_, g_read, error));
  EXPECT_NE(error.find("0..10 m"), std::string::npos) << error;
}

TEST_F(BackgroundFile, UnwritablePathIsAnError) {
  std::string error;
  EXPECT_FALSE(write_background_file("/nonexistent-dir/x.bg", g_written, error));
  EXPECT_NE(error.find("cannot be written"), std::string::npos);
}

}  // namespace
}  // namespace aca::calibration
