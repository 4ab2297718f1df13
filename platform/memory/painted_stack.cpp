#include "platform/memory/painted_stack.hpp"

#include <pthread.h>
#include <sys/mman.h>

#include <cstdint>
#include <cstring>

namespace aca::memory {
namespace {

constexpr unsigned char kPaint = 0xA5;
// The part of the stack glibc uses for the thread descriptor and TLS sits at the top of the
// region; the scan runs from the bottom (the end the stack grows towards).

struct Trampoline {
  void (*fn)(void*);
  void* arg;
};

void* trampoline(void* p) {
  auto* t = static_cast<Trampoline*>(p);
  t->fn(t->arg);
  return nullptr;
}

}  // namespace

PaintedStack::PaintedStack(std::size_t bytes) : bytes_(bytes) {
  void* p =
      mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_STACK, -1, 0);
  if (p == MAP_FAILED) {
    bytes_ = 0;
    return;
  }
  base_ = p;
  std::memset(base_, kPaint, bytes_);  // prefaults every page as it paints
}

PaintedStack::~PaintedStack() {
  if (base_ != nullptr) munmap(base_, bytes_);
}

bool PaintedStack::run(void (*fn)(void*), void* arg, std::string& error) {
  if (base_ == nullptr) {
    error = "cannot map the control-thread stack";
    return false;
  }
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  if (int rc = pthread_attr_setstack(&attr, base_, bytes_); rc != 0) {
    pthread_attr_destroy(&attr);
    error = std::string("pthread_attr_setstack: ") + std::strerror(rc);
    return false;
  }
  Trampoline t{fn, arg};
  pthread_t thread;
  const int rc = pthread_create(&thread, &attr, trampoline, &t);
  pthread_attr_destroy(&attr);
  if (rc != 0) {
    error = std::string("pthread_create: ") + std::strerror(rc);
    return false;
  }
  pthread_join(thread, nullptr);
  return true;
}

StackReport PaintedStack::report() const {
  StackReport r;
  r.size_bytes = bytes_;
  if (base_ == nullptr) return r;
  const auto* bytes = static_cast<const unsigned char*>(base_);
  std::size_t untouched = 0;
  while (untouched < bytes_ && bytes[untouched] == kPaint) ++untouched;
  r.high_water_bytes = bytes_ - untouched;
  return r;
}

}  // namespace aca::memory
