#include "platform/memory/alloc_counter.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace aca::memory {
namespace {

std::atomic<std::uint64_t> g_counted{0};
std::atomic<std::uint64_t> g_total{0};
// initial-exec TLS: reading it never allocates (a dynamic TLS block would, via malloc).
thread_local bool t_armed __attribute__((tls_model("initial-exec"))) = false;

inline void note_allocation() {
  g_total.fetch_add(1, std::memory_order_relaxed);
  if (t_armed) g_counted.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace

void arm_allocation_counter() {
  t_armed = true;
}
void disarm_allocation_counter() {
  t_armed = false;
}
std::uint64_t counted_allocations() {
  return g_counted.load(std::memory_order_relaxed);
}
std::uint64_t total_allocations() {
  return g_total.load(std::memory_order_relaxed);
}

}  // namespace aca::memory

#if defined(ACA_SANITIZE)
// ASan owns malloc; its allocator calls these hooks on every allocation (operator new included).
// Declared here: GCC's runtime exports it, but Debian ships its header only with clang.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace aca::memory {
namespace {
void on_malloc(const volatile void*, std::size_t) {
  note_allocation();
}
void on_free(const volatile void*) {}
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}  // namespace
}  // namespace aca::memory
#else
// glibc's own allocator entry points, which our interposed symbols forward to.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

extern "C" {

void* malloc(std::size_t size) {
  aca::memory::note_allocation();
  return __libc_malloc(size);
}

void* calloc(std::size_t n, std::size_t size) {
  aca::memory::note_allocation();
  return __libc_calloc(n, size);
}

void* realloc(void* p, std::size_t size) {
  aca::memory::note_allocation();
  return __libc_realloc(p, size);
}

void free(void* p) {
  __libc_free(p);
}

void* memalign(std::size_t alignment, std::size_t size) {
  aca::memory::note_allocation();
  return __libc_memalign(alignment, size);
}

void* aligned_alloc(std::size_t alignment, std::size_t size) {
  aca::memory::note_allocation();
  return __libc_memalign(alignment, size);
}

int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return 22;  // EINVAL
  aca::memory::note_allocation();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}

}  // extern "C"

// operator new/delete: forwarded to the interposed malloc/free, so each allocation counts once.
void* operator new(std::size_t size) {
  void* p = malloc(size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return malloc(size == 0 ? 1 : size);
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  void* p = nullptr;
  const auto a = static_cast<std::size_t>(alignment);
  if (posix_memalign(&p, a < sizeof(void*) ? sizeof(void*) : a, size == 0 ? 1 : size) != 0) {
    throw std::bad_alloc();
  }
  return p;
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return operator new(size, alignment);
}
void operator delete(void* p) noexcept {
  free(p);
}
void operator delete[](void* p) noexcept {
  free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  free(p);
}
#endif
