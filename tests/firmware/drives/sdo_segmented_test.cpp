// Segmented SDO transfers (CiA 301 7.2.4.3.3-7.2.4.3.6), client side: the frames it asks to be
// sent, the data it collects, and every malformed server frame ending in an abort (toggle bit
// not alternated, more or less data than announced, a command that does not belong), never in
// a crash or a transfer that hangs.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "firmware/drives/sdo.hpp"
#include "tests/firmware/drives/frame_expect.hpp"

namespace aca::canopen {
namespace {

using test::frame;
using test::frame_is;

constexpr std::uint8_t kNode = 5;
constexpr std::uint32_t kReply = 0x585;

SdoRequest upload_name() {
  SdoRequest r;
  r.upload = true;
  r.index = 0x1008;
  return r;
}

// A server's segment: toggle, the bytes (up to 7), last.
hal::CanFrame upload_segment(bool toggle, const std::string& bytes, bool last) {
  hal::CanFrame f = frame(kReply, {0, 0, 0, 0, 0, 0, 0, 0});
  f.data[0] =
      static_cast<std::uint8_t>((toggle ? 0x10 : 0) | (7 - bytes.size()) << 1 | (last ? 1 : 0));
  std::memcpy(&f.data[1], bytes.data(), bytes.size());
  return f;
}

hal::CanFrame initiate_segmented(std::uint32_t size) {
  return frame(kReply, {0x41, 0x08, 0x10, 0x00, static_cast<std::uint8_t>(size),
                        static_cast<std::uint8_t>(size >> 8), 0, 0});
}

struct UploadFixture : ::testing::Test {
  void SetUp() override { sdo.start(kNode, upload_name(), 0); }
  // The frame the client wants sent next must be an upload segment request with this toggle.
  ::testing::AssertionResult asks_segment(bool toggle) {
    hal::CanFrame f;
    if (!sdo.next_frame(0, f)) return ::testing::AssertionFailure() << "no frame";
    return frame_is(f, 0x605,
                    {static_cast<std::uint8_t>(toggle ? 0x70 : 0x60), 0, 0, 0, 0, 0, 0, 0});
  }
  // The client aborted with this code and asks the abort frame to be sent.
  ::testing::AssertionResult aborted_with(std::uint32_t code) {
    if (sdo.status() != SdoClient::Status::kAborted)
      return ::testing::AssertionFailure() << "not aborted";
    if (sdo.value() != code) return ::testing::AssertionFailure() << std::hex << sdo.value();
    hal::CanFrame f;
    if (!sdo.next_frame(0, f)) return ::testing::AssertionFailure() << "no abort frame";
    return frame_is(f, 0x605,
                    {0x80, 0x08, 0x10, 0x00, static_cast<std::uint8_t>(code),
                     static_cast<std::uint8_t>(code >> 8), static_cast<std::uint8_t>(code >> 16),
                     static_cast<std::uint8_t>(code >> 24)});
  }
  SdoClient sdo;
};

TEST_F(UploadFixture, NameOfTwentySevenBytesInFourSegments) {
  const std::string name = "ACA simulated CiA 402 servo";
  sdo.on_response(initiate_segmented(static_cast<std::uint32_t>(name.size())));
  EXPECT_EQ(sdo.status(), SdoClient::Status::kPending);
  bool toggle = false;
  for (std::size_t at = 0; at < name.size(); at += 7) {
    ASSERT_TRUE(asks_segment(toggle)) << at;
    const std::string part = name.substr(at, 7);
    sdo.on_response(upload_segment(toggle, part, at + 7 >= name.size()));
    toggle = !toggle;
  }
  ASSERT_EQ(sdo.status(), SdoClient::Status::kDone);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(sdo.data()), sdo.length()), name);
  hal::CanFrame f;
  EXPECT_FALSE(sdo.next_frame(0, f));  // nothing more to send
}

TEST_F(UploadFixture, ExpeditedAnswerIsTakenAsWell) {
  sdo.on_response(frame(kReply, {0x4B, 0x08, 0x10, 0x00, 'A', 'C', 0, 0}));
  ASSERT_EQ(sdo.status(), SdoClient::Status::kDone);
  EXPECT_EQ(sdo.length(), 2);
  EXPECT_EQ(sdo.data()[1], 'C');
}

TEST_F(UploadFixture, ToggleBitNotAlternatedAborts) {
  sdo.on_response(initiate_segmented(14));
  ASSERT_TRUE(asks_segment(false));
  sdo.on_response(upload_segment(true, "ABCDEFG", false));  // should be toggle 0
  EXPECT_TRUE(aborted_with(0x05030000));
}

TEST_F(UploadFixture, RepeatedSegmentAborts) {
  sdo.on_response(initiate_segmented(14));
  ASSERT_TRUE(asks_segment(false));
  sdo.on_response(upload_segment(false, "ABCDEFG", false));
  ASSERT_TRUE(asks_segment(true));
  sdo.on_response(upload_segment(false, "ABCDEFG", false));  // the same again
  EXPECT_TRUE(aborted_with(0x05030000));
}

TEST_F(UploadFixture, MoreDataThanAnnouncedAborts) {
  sdo.on_response(initiate_segmented(5));
  ASSERT_TRUE(asks_segment(false));
  sdo.on_response(upload_segment(false, "ABCDEFG", true));
  EXPECT_TRUE(aborted_with(0x06070012));
}

TEST_F(UploadFixture, LessDataThanAnnouncedAborts) {
  sdo.on_response(initiate_segmented(10));
  ASSERT_TRUE(asks_segment(false));
  sdo.on_response(upload_segment(false, "ABC", true));
  EXPECT_TRUE(aborted_with(0x06070013));
}

TEST_F(UploadFixture, AnnouncedSizeBeyondTheBufferAborts) {
  sdo.on_response(initiate_segmented(kSdoMaxData + 1));
  EXPECT_TRUE(aborted_with(0x05040005));
}

// Garbage in place of a segment: a download acknowledgement, an initiate response, a block
// command; each aborts the transfer (client/server command specifier not valid).
TEST_F(UploadFixture, WrongCommandInPlaceOfASegmentAborts) {
  for (const std::uint8_t cmd : {0x20, 0x41, 0xC0, 0xE0, 0x60}) {
    sdo.start(kNode, upload_name(), 0);
    sdo.on_response(initiate_segmented(14));
    ASSERT_TRUE(asks_segment(false));
    sdo.on_response(frame(kReply, {cmd, 0, 0, 0, 0, 0, 0, 0}));
    EXPECT_TRUE(aborted_with(0x05040001)) << std::hex << int(cmd);
  }
}

// A frame of the wrong length, or a segment before any initiate answer, is not this transfer's:
// counted and ignored, and the transfer still completes or times out.
TEST_F(UploadFixture, ShortFramesAndEarlySegmentsAreIgnoredThenTheTimeoutEnds) {
  sdo.on_response(frame(kReply, {0x41, 0x08, 0x10}));
  sdo.on_response(upload_segment(false, "ABCDEFG", true));
  EXPECT_EQ(sdo.status(), SdoClient::Status::kPending);
  EXPECT_EQ(sdo.mismatched(), 2u);
  sdo.poll(50 * kNsPerMs, 50 * kNsPerMs);
  EXPECT_EQ(sdo.status(), SdoClient::Status::kTimedOut);
}

TEST_F(UploadFixture, ServerAbortMidTransferEndsIt) {
  sdo.on_response(initiate_segmented(14));
  ASSERT_TRUE(asks_segment(false));
  sdo.on_response(frame(kReply, {0x80, 0x08, 0x10, 0x00, 0x00, 0x00, 0x04, 0x05}));
  EXPECT_EQ(sdo.status(), SdoClient::Status::kAborted);
  EXPECT_EQ(sdo.value(), 0x05040000u);
  hal::CanFrame f;
  EXPECT_FALSE(sdo.next_frame(0, f));  // the server ended it: nothing to answer
}

// Each segment taken restarts the timeout: a long transfer is not cut at the first deadline.
TEST_F(UploadFixture, EachSegmentRestartsTheTimeout) {
  sdo.on_response(initiate_segmented(14));
  hal::CanFrame f;
  ASSERT_TRUE(sdo.next_frame(40 * kNsPerMs, f));
  sdo.poll(80 * kNsPerMs, 50 * kNsPerMs);
  EXPECT_EQ(sdo.status(), SdoClient::Status::kPending);
  sdo.poll(91 * kNsPerMs, 50 * kNsPerMs);
  EXPECT_EQ(sdo.status(), SdoClient::Status::kTimedOut);
}

// A segmented download: initiate with the size, then 7-byte segments with alternating toggles,
// the last with n and c; each acknowledged with the toggle it carried.
TEST(SdoSegmentedDownload, TenBytesInTwoSegments) {
  const std::uint8_t bytes[10] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  SdoRequest r;
  r.index = 0x2000;
  r.sub = 1;
  r.data = bytes;
  r.length = 10;
  EXPECT_TRUE(frame_is(sdo_request_frame(kNode, r), 0x605, {0x21, 0x00, 0x20, 0x01, 10, 0, 0, 0}));
  SdoClient sdo;
  sdo.start(kNode, r, 0);
  hal::CanFrame f;
  EXPECT_FALSE(sdo.next_frame(0, f));
  sdo.on_response(frame(kReply, {0x60, 0x00, 0x20, 0x01, 0, 0, 0, 0}));
  ASSERT_TRUE(sdo.next_frame(0, f));
  EXPECT_TRUE(frame_is(f, 0x605, {0x00, 1, 2, 3, 4, 5, 6, 7}));
  sdo.on_response(frame(kReply, {0x20, 0, 0, 0, 0, 0, 0, 0}));
  ASSERT_TRUE(sdo.next_frame(0, f));
  EXPECT_TRUE(frame_is(f, 0x605, {0x10 | 4 << 1 | 1, 8, 9, 10, 0, 0, 0, 0}));
  EXPECT_EQ(sdo.status(), SdoClient::Status::kPending);
  sdo.on_response(frame(kReply, {0x30, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(sdo.status(), SdoClient::Status::kDone);
}

TEST(SdoSegmentedDownload, WrongToggleInTheAcknowledgementAborts) {
  const std::uint8_t bytes[9] = {};
  SdoRequest r;
  r.index = 0x2000;
  r.data = bytes;
  r.length = 9;
  SdoClient sdo;
  sdo.start(kNode, r, 0);
  sdo.on_response(frame(kReply, {0x60, 0x00, 0x20, 0x00, 0, 0, 0, 0}));
  hal::CanFrame f;
  ASSERT_TRUE(sdo.next_frame(0, f));
  sdo.on_response(frame(kReply, {0x30, 0, 0, 0, 0, 0, 0, 0}));  // toggle 1 for segment 0
  EXPECT_EQ(sdo.status(), SdoClient::Status::kAborted);
  EXPECT_EQ(sdo.value(), 0x05030000u);
  ASSERT_TRUE(sdo.next_frame(0, f));
  EXPECT_EQ(f.data[0], 0x80);
}

TEST(SdoSegmentedDownload, LongerThanTheBufferIsRefusedBeforeAnythingGoesOut) {
  static const std::uint8_t bytes[kSdoMaxData + 1] = {};
  SdoRequest r;
  r.index = 0x2000;
  r.data = bytes;
  r.length = kSdoMaxData + 1;
  SdoClient sdo;
  sdo.start(kNode, r, 0);
  EXPECT_EQ(sdo.status(), SdoClient::Status::kAborted);
}

// Every one of the 256 command bytes with random payloads, in every phase of an upload: the
// client ends in a defined status, never reads or writes past its buffer (ASan build).
TEST(SdoSegmentedGarbage, AnyServerFrameInAnyPhaseEndsDefined) {
  std::uint32_t seed = 12345;
  const auto next = [&seed] {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<std::uint8_t>(seed >> 24);
  };
  for (int phase = 0; phase < 3; ++phase) {
    for (int cmd = 0; cmd < 256; ++cmd) {
      SdoClient sdo;
      sdo.start(kNode, upload_name(), 0);
      if (phase >= 1) sdo.on_response(initiate_segmented(30));
      if (phase >= 2) sdo.on_response(upload_segment(false, "ABCDEFG", false));
      hal::CanFrame f = frame(kReply, {static_cast<std::uint8_t>(cmd), next(), next(), next(),
                                       next(), next(), next(), next()});
      sdo.on_response(f);
      EXPECT_LE(sdo.length(), kSdoMaxData);
      EXPECT_NE(sdo.status(), SdoClient::Status::kIdle);
    }
  }
}

}  // namespace
}  // namespace aca::canopen
