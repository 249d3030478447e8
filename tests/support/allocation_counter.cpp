#include "allocation_counter.hpp"

#include <malloc.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <new>

// A sanitizer that intercepts malloc itself: a second definition of malloc conflicts with it.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define FESCTL_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define FESCTL_COUNT_MALLOC 0
#endif
#endif
#ifndef FESCTL_COUNT_MALLOC
#define FESCTL_COUNT_MALLOC 1
#endif

namespace {

// One slot per thread that ever allocated, claimed on its first allocation and never given
// back (a finished thread's count stays readable). Threads beyond the table share the last.
struct ThreadSlot {
  std::atomic<pid_t> tid{0};
  std::atomic<std::size_t> count{0};
};
constexpr std::size_t kSlots = 4096;
constinit ThreadSlot g_slots[kSlots + 1];
constinit std::atomic<std::size_t> g_next_slot{0};
constinit std::atomic<std::size_t> g_all{0};
// initial-exec: reading it never allocates (no lazy TLS block), so malloc may use it.
constinit thread_local __attribute__((tls_model("initial-exec"))) ThreadSlot* t_slot = nullptr;

ThreadSlot& own_slot() noexcept {
  if (t_slot == nullptr) {
    const std::size_t i = g_next_slot.fetch_add(1, std::memory_order_relaxed);
    ThreadSlot& s = g_slots[i < kSlots ? i : kSlots];
    if (i < kSlots) s.tid.store(::gettid(), std::memory_order_relaxed);
    t_slot = &s;
  }
  return *t_slot;
}

void count_one() noexcept {
  g_all.fetch_add(1, std::memory_order_relaxed);
  own_slot().count.fetch_add(1, std::memory_order_relaxed);
}

[[maybe_unused]] bool valid_alignment(std::size_t alignment) noexcept {  // unused under ASan/TSan
  return alignment != 0 && (alignment & (alignment - 1)) == 0;
}

}  // namespace

#if FESCTL_COUNT_MALLOC
// glibc's replaceable allocator (glibc manual, "Replacing malloc"): the definitions below take
// the place of libc's for the whole process, including calls from libstdc++, Eigen and libc
// itself, and forward to the real implementation.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void __libc_free(void* p);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void* __libc_valloc(std::size_t size);
void* __libc_pvalloc(std::size_t size);

void* malloc(std::size_t size) noexcept {
  count_one();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  count_one();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  count_one();
  return __libc_realloc(p, size);
}
void* reallocarray(void* p, std::size_t n, std::size_t size) noexcept {
  std::size_t bytes = 0;
  if (__builtin_mul_overflow(n, size, &bytes)) {
    errno = ENOMEM;
    return nullptr;
  }
  return realloc(p, bytes);
}
void free(void* p) noexcept { __libc_free(p); }
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  count_one();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  count_one();
  if (!valid_alignment(alignment)) {
    errno = EINVAL;
    return nullptr;
  }
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  count_one();
  if (!valid_alignment(alignment) || alignment % sizeof(void*) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void* valloc(std::size_t size) noexcept {
  count_one();
  return __libc_valloc(size);
}
void* pvalloc(std::size_t size) noexcept {
  count_one();
  return __libc_pvalloc(size);
}
}  // extern "C"
#endif

// Every operator new overload. With malloc counted, they count through malloc/aligned_alloc
// (once); in a sanitizer build they count themselves.
namespace {
void* plain_new(std::size_t size) noexcept {
  if (!FESCTL_COUNT_MALLOC) count_one();
  return std::malloc(size == 0 ? 1 : size);
}
void* aligned_new(std::size_t size, std::align_val_t al) noexcept {
  if (!FESCTL_COUNT_MALLOC) count_one();
  const auto a = static_cast<std::size_t>(al);
  // aligned_alloc wants a size that is a multiple of the alignment.
  const std::size_t rounded = ((size == 0 ? 1 : size) + a - 1) / a * a;
  return std::aligned_alloc(a, rounded);
}
void* or_throw(void* p) {
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t size) { return or_throw(plain_new(size)); }
void* operator new[](std::size_t size) { return or_throw(plain_new(size)); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return plain_new(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return plain_new(size); }
void* operator new(std::size_t size, std::align_val_t al) { return or_throw(aligned_new(size, al)); }
void* operator new[](std::size_t size, std::align_val_t al) { return or_throw(aligned_new(size, al)); }
void* operator new(std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  return aligned_new(size, al);
}
void* operator new[](std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  return aligned_new(size, al);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

namespace fesctl::testing {

AllocationCounter::AllocationCounter()
    : start_all_(g_all.load(std::memory_order_relaxed)),
      start_this_(own_slot().count.load(std::memory_order_relaxed)) {}
AllocationCounter::~AllocationCounter() = default;
std::size_t AllocationCounter::count() const {
  return g_all.load(std::memory_order_relaxed) - start_all_;
}
std::size_t AllocationCounter::count_this_thread() const {
  return own_slot().count.load(std::memory_order_relaxed) - start_this_;
}
bool AllocationCounter::counts_malloc() noexcept { return FESCTL_COUNT_MALLOC != 0; }
std::size_t AllocationCounter::allocations_of_thread(pid_t tid) noexcept {
  std::size_t n = 0;
  const std::size_t used = g_next_slot.load(std::memory_order_relaxed);
  for (std::size_t i = 0; i < used && i < kSlots; ++i)
    if (g_slots[i].tid.load(std::memory_order_relaxed) == tid)
      n += g_slots[i].count.load(std::memory_order_relaxed);
  return n;
}
pid_t AllocationCounter::current_thread_id() noexcept { return ::gettid(); }

}  // namespace fesctl::testing
