// Every expected frame below is written by hand from CiA 301 / CiA 402, not by our encoder.
#include <gtest/gtest.h>

#include <cstring>

#include "firmware/drives/boot_plan.hpp"
#include "firmware/drives/canopen.hpp"
#include "firmware/drives/pdo.hpp"
#include "firmware/drives/sdo.hpp"
#include "tests/firmware/drives/frame_expect.hpp"

namespace aca::test {
namespace {

using namespace canopen;

TEST(SdoEncoding, ExpeditedDownloadOfOneTwoAndFourBytes) {
  // CiA 301 7.2.4.3.3: ccs=1, n=4-size, e=1, s=1 -> 0x2F (1 byte), 0x2B (2), 0x23 (4).
  EXPECT_TRUE(frame_is(sdo_request_frame(3, {false, 0x6060, 0, 1, 8}), 0x603,
                       {0x2F, 0x60, 0x60, 0x00, 0x08, 0x00, 0x00, 0x00}));
  EXPECT_TRUE(frame_is(sdo_request_frame(2, {false, 0x1017, 0, 2, 100}), 0x602,
                       {0x2B, 0x17, 0x10, 0x00, 0x64, 0x00, 0x00, 0x00}));
  EXPECT_TRUE(frame_is(sdo_request_frame(1, {false, 0x1600, 1, 4, 0x60400010}), 0x601,
                       {0x23, 0x00, 0x16, 0x01, 0x10, 0x00, 0x40, 0x60}));
}

TEST(SdoEncoding, UploadRequestAndAbort) {
  EXPECT_TRUE(frame_is(sdo_request_frame(5, {true, 0x1000, 0, 4, 0}), 0x605,
                       {0x40, 0x00, 0x10, 0x00, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_TRUE(frame_is(sdo_abort_frame(0x603, 0x6060, 0, 0x05040000), 0x603,
                       {0x80, 0x60, 0x60, 0x00, 0x00, 0x00, 0x04, 0x05}));
}

TEST(SdoDecoding, ResponsesOfEverySize) {
  SdoResponse r =
      decode_sdo_response(frame(0x585, {0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00}));
  EXPECT_EQ(r.reply, SdoReply::kUploadDone);
  EXPECT_EQ(r.index, 0x1000);
  EXPECT_EQ(r.value, 0x00020192u);
  r = decode_sdo_response(frame(0x585, {0x4F, 0x61, 0x60, 0x00, 0x08, 0xAA, 0xBB, 0xCC}));
  EXPECT_EQ(r.reply, SdoReply::kUploadDone);
  EXPECT_EQ(r.value, 8u);  // n = 3: the other bytes are not data
  r = decode_sdo_response(frame(0x585, {0x4B, 0x17, 0x10, 0x00, 0x64, 0x00, 0xEE, 0xEE}));
  EXPECT_EQ(r.value, 100u);
  r = decode_sdo_response(frame(0x585, {0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0}));
  EXPECT_EQ(r.reply, SdoReply::kDownloadDone);
  EXPECT_EQ(r.index, 0x6060);
  r = decode_sdo_response(frame(0x585, {0x80, 0x60, 0x60, 0x00, 0x30, 0x00, 0x09, 0x06}));
  EXPECT_EQ(r.reply, SdoReply::kAbort);
  EXPECT_EQ(r.value, 0x06090030u);
  EXPECT_STREQ(sdo_abort_text(r.value), "invalid value for parameter");
  EXPECT_STREQ(sdo_abort_text(0x06020000), "object does not exist in the object dictionary");
  EXPECT_STREQ(sdo_abort_text(0x12345678), "unknown abort code");
}

TEST(SdoDecoding, TruncatedOrBlockIsMalformedSegmentedIsTaken) {
  EXPECT_EQ(decode_sdo_response(frame(0x585, {0x60, 0x60, 0x60})).reply, SdoReply::kMalformed);
  EXPECT_EQ(decode_sdo_response(frame(0x585, {0xC0, 0x08, 0x10, 0x00, 0, 0, 0, 0})).reply,
            SdoReply::kMalformed);  // block upload: not used by this master
  // Segmented upload initiate (e = 0, s = 1): the size in data[4..7].
  const SdoResponse r = decode_sdo_response(frame(0x585, {0x41, 0x08, 0x10, 0x00, 0x20, 0, 0, 0}));
  EXPECT_EQ(r.reply, SdoReply::kUploadSegmented);
  EXPECT_EQ(r.value, 0x20u);
  EXPECT_EQ(r.index, 0x1008);
}

TEST(SdoClient, CompletesTimesOutAndIgnoresStrangers) {
  SdoClient c;
  c.start(3, {false, 0x6060, 0, 1, 8}, 0);
  c.on_response(frame(0x583, {0x60, 0x61, 0x60, 0x00, 0, 0, 0, 0}));  // other object
  EXPECT_EQ(c.status(), SdoClient::Status::kPending);
  EXPECT_EQ(c.mismatched(), 1u);
  c.poll(49 * kNsPerMs, 50 * kNsPerMs);
  EXPECT_EQ(c.status(), SdoClient::Status::kPending);
  c.on_response(frame(0x583, {0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0}));
  EXPECT_EQ(c.status(), SdoClient::Status::kDone);
  c.start(3, {true, 0x1000, 0, 4, 0}, 100 * kNsPerMs);
  c.poll(150 * kNsPerMs, 50 * kNsPerMs);
  EXPECT_EQ(c.status(), SdoClient::Status::kTimedOut);
}

TEST(NmtSyncHeartbeat, Frames) {
  EXPECT_TRUE(frame_is(nmt_frame(NmtCommand::kResetCommunication, 0), 0x000, {0x82, 0x00}));
  EXPECT_TRUE(frame_is(nmt_frame(NmtCommand::kStart, 3), 0x000, {0x01, 0x03}));
  EXPECT_TRUE(frame_is(sync_frame(), 0x080, {}));
  EXPECT_TRUE(frame_is(heartbeat_frame(3, NmtState::kOperational), 0x703, {0x05}));
  EXPECT_TRUE(frame_is(heartbeat_frame(6, NmtState::kBootUp), 0x706, {0x00}));
}

TEST(Emcy, DecodedWithText) {
  Emcy e;
  ASSERT_TRUE(decode_emcy(frame(0x083, {0x11, 0x86, 0x01, 0, 0, 0, 0, 0}), e));
  EXPECT_EQ(e.error_code, 0x8611);
  EXPECT_EQ(e.error_register, 0x01);
  EXPECT_STREQ(emcy_text(e.error_code), "following error");
  EXPECT_STREQ(emcy_text(0x2310), "continuous over-current");
  EXPECT_STREQ(emcy_text(0x4310), "temperature");  // class fall-back
  EXPECT_STREQ(emcy_text(0xFF42), "device specific");
  EXPECT_FALSE(decode_emcy(frame(0x083, {0x11, 0x86}), e));
  EXPECT_TRUE(frame_is(emcy_frame(4, 0x8611, 0x01), 0x084, {0x11, 0x86, 0x01, 0, 0, 0, 0, 0}));
}

TEST(CobId, Classification) {
  EXPECT_EQ(classify(frame(0x185, {})).function, Function::kTpdo1);
  EXPECT_EQ(classify(frame(0x185, {})).node, 5);
  EXPECT_EQ(classify(frame(0x080, {})).function, Function::kSync);
  EXPECT_EQ(classify(frame(0x081, {})).function, Function::kEmcy);
  EXPECT_EQ(classify(frame(0x5FF, {})).function, Function::kSdoTx);
  EXPECT_EQ(classify(frame(0x77F, {})).function, Function::kHeartbeat);
  EXPECT_EQ(classify(frame(0x100, {})).function, Function::kUnknown);  // TIME: not used
  EXPECT_EQ(classify(frame(0x700, {})).function, Function::kUnknown);  // node 0
  hal::CanFrame ext = frame(0x185, {});
  ext.extended = true;
  EXPECT_EQ(classify(ext).function, Function::kUnknown);
}

TEST(Pdo, RpdoAndTpdoLayout) {
  // RPDO1: controlword 0x000F (enable operation), target 1000 counts; then -2 counts.
  EXPECT_TRUE(
      frame_is(encode_rpdo1(1, {0x000F, 1000}), 0x201, {0x0F, 0x00, 0xE8, 0x03, 0x00, 0x00}));
  EXPECT_TRUE(frame_is(encode_rpdo1(6, {0x0002, -2}), 0x206, {0x02, 0x00, 0xFE, 0xFF, 0xFF, 0xFF}));
  Tpdo1 t;
  ASSERT_TRUE(decode_tpdo1(frame(0x181, {0x37, 0x16, 0x00, 0x00, 0x01, 0x00}), t));
  EXPECT_EQ(t.statusword, 0x1637);
  EXPECT_EQ(t.position_counts, 0x00010000);
  ASSERT_TRUE(decode_tpdo1(frame(0x181, {0x37, 0x02, 0x00, 0x00, 0x00, 0x80}), t));
  EXPECT_EQ(t.position_counts, INT32_MIN);
  EXPECT_FALSE(decode_tpdo1(frame(0x181, {0x37, 0x02, 0x00, 0x00}), t));
}

TEST(BootPlan, FramesOfNodeThree) {
  BootParameters p;
  p.heartbeat_ms = 100;
  p.following_error_counts = 1000;
  p.master_node = 0x7F;
  p.master_timeout_ms = 250;
  p.quick_stop_option = 6;
  p.vendor_id = 0x00000ACA;
  p.product_code = 0x00003016;
  const BootPlan plan = make_boot_plan(3, p);
  // Device type and identity checks first, then the RPDO mapping procedure of CiA 301 7.4.8.
  EXPECT_TRUE(
      frame_is(sdo_request_frame(3, plan[0].request), 0x603, {0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}));
  EXPECT_TRUE(
      frame_is(sdo_request_frame(3, plan[1].request), 0x603, {0x40, 0x18, 0x10, 0x01, 0, 0, 0, 0}));
  EXPECT_TRUE(plan[1].identity && plan[2].identity);
  EXPECT_EQ(plan[1].expect, 0x00000ACAu);
  EXPECT_EQ(plan[2].expect, 0x00003016u);
  EXPECT_EQ(plan[2].request.sub, 2);
  EXPECT_TRUE(plan[3].request.upload);  // the device name, for the record
  EXPECT_EQ(plan[3].request.index, 0x1008);
  const int o = 3;  // the identity checks and the name before the mapping
  EXPECT_TRUE(frame_is(sdo_request_frame(3, plan[o + 1].request), 0x603,
                       {0x23, 0x00, 0x14, 0x01, 0x03, 0x02, 0x00, 0x80}));  // RPDO1 invalid
  EXPECT_TRUE(frame_is(sdo_request_frame(3, plan[o + 2].request), 0x603,
                       {0x2F, 0x00, 0x16, 0x00, 0x00, 0, 0, 0}));  // clear mapping
  EXPECT_TRUE(frame_is(sdo_request_frame(3, plan[o + 4].request), 0x603,
                       {0x23, 0x00, 0x16, 0x02, 0x20, 0x00, 0x7A, 0x60}));  // 0x607A, 32 bit
  EXPECT_TRUE(frame_is(sdo_request_frame(3, plan[o + 6].request), 0x603,
                       {0x2F, 0x00, 0x14, 0x02, 0x01, 0, 0, 0}));  // synchronous every SYNC
  EXPECT_TRUE(frame_is(sdo_request_frame(3, plan[o + 7].request), 0x603,
                       {0x23, 0x00, 0x14, 0x01, 0x03, 0x02, 0x00, 0x00}));  // RPDO1 valid
  EXPECT_TRUE(frame_is(sdo_request_frame(3, plan[o + 11].request), 0x603,
                       {0x23, 0x00, 0x1A, 0x02, 0x20, 0x00, 0x64, 0x60}));  // 0x6064, 32 bit
  EXPECT_TRUE(frame_is(sdo_request_frame(3, plan[o + 15].request), 0x603,
                       {0x2F, 0x60, 0x60, 0x00, 0x08, 0, 0, 0}));  // CSP
  EXPECT_TRUE(frame_is(sdo_request_frame(3, plan[o + 17].request), 0x603,
                       {0x23, 0x65, 0x60, 0x00, 0xE8, 0x03, 0x00, 0x00}));
  EXPECT_TRUE(frame_is(sdo_request_frame(3, plan[o + 18].request), 0x603,
                       {0x2B, 0x5A, 0x60, 0x00, 0x06, 0x00, 0, 0}));  // quick stop: ramp, hold
  EXPECT_TRUE(frame_is(sdo_request_frame(3, plan[o + 19].request), 0x603,
                       {0x2B, 0x07, 0x60, 0x00, 0x03, 0x00, 0, 0}));  // lost master: quick stop
  EXPECT_TRUE(frame_is(sdo_request_frame(3, plan[o + 20].request), 0x603,
                       {0x23, 0x16, 0x10, 0x01, 0xFA, 0x00, 0x7F, 0x00}));  // node 127, 250 ms
  // The drive's own heartbeat last: the master's consumer starts from it.
  EXPECT_TRUE(frame_is(sdo_request_frame(3, plan[kBootSteps - 1].request), 0x603,
                       {0x2B, 0x17, 0x10, 0x00, 0x64, 0x00, 0, 0}));
  EXPECT_TRUE(plan[o + 16].request.upload);
  EXPECT_EQ(plan[o + 16].request.index, 0x6061);
}

}  // namespace
}  // namespace aca::test
