#include "platform/box/depth_relay.hpp"

#include "core/rt_state.hpp"
#include "core/triple_buffer.hpp"

namespace aca::box {
namespace {

ACA_RT_STATE TripleBuffer<hal::DepthFrame> g_frames;  // three 600 KB frames

}  // namespace

void DepthRelay::reset() {
  g_frames.reset();
  status_.store(hal::CameraStatus::kNoDevice, std::memory_order_relaxed);
  has_frame_ = false;
  last_sequence_ = 0;
}

void DepthRelay::forward(hal::DepthCamera& source) {
  const hal::DepthFrame* frame = source.latest();
  if (frame != nullptr && (!has_frame_ || frame->sequence != last_sequence_)) {
    has_frame_ = true;
    last_sequence_ = frame->sequence;
    g_frames.back() = *frame;
    g_frames.publish();
  }
  status_.store(source.status(), std::memory_order_release);
}

const hal::DepthFrame* DepthRelay::latest() {
  return g_frames.acquire();
}

}  // namespace aca::box
