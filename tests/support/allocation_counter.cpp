#include "support/allocation_counter.hpp"

#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define STICTION_HOOK_MALLOC 0
#else
#define STICTION_HOOK_MALLOC 1
#endif

namespace {
thread_local bool g_counting = false;
thread_local std::int64_t g_count = 0;

inline void note() noexcept {
  if (g_counting) ++g_count;
}

void* checked(void* p) {
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

#if STICTION_HOOK_MALLOC
// glibc's real allocator, reachable under its internal names.
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* __libc_memalign(std::size_t, std::size_t);
extern "C" void __libc_free(void*);

extern "C" void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t s) {
  note();
  return __libc_calloc(n, s);
}
extern "C" void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) {
  __libc_free(p);
}
#define STICTION_RAW_ALLOC(n) __libc_malloc(n)
#define STICTION_RAW_ALIGNED(a, n) __libc_memalign(a, n)
#define STICTION_RAW_FREE(p) __libc_free(p)
#else
#define STICTION_RAW_ALLOC(n) std::malloc(n)
#define STICTION_RAW_ALIGNED(a, n) std::aligned_alloc(a, ((n) + (a)-1) / (a) * (a))
#define STICTION_RAW_FREE(p) std::free(p)
#endif

void* operator new(std::size_t n) {
  note();
  return checked(STICTION_RAW_ALLOC(n ? n : 1));
}
void* operator new[](std::size_t n) {
  note();
  return checked(STICTION_RAW_ALLOC(n ? n : 1));
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note();
  return STICTION_RAW_ALLOC(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  note();
  return STICTION_RAW_ALLOC(n ? n : 1);
}
void* operator new(std::size_t n, std::align_val_t a) {
  note();
  return checked(STICTION_RAW_ALIGNED(static_cast<std::size_t>(a), n ? n : 1));
}
void* operator new[](std::size_t n, std::align_val_t a) {
  note();
  return checked(STICTION_RAW_ALIGNED(static_cast<std::size_t>(a), n ? n : 1));
}
void operator delete(void* p) noexcept {
  STICTION_RAW_FREE(p);
}
void operator delete[](void* p) noexcept {
  STICTION_RAW_FREE(p);
}
void operator delete(void* p, std::size_t) noexcept {
  STICTION_RAW_FREE(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  STICTION_RAW_FREE(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  STICTION_RAW_FREE(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  STICTION_RAW_FREE(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  STICTION_RAW_FREE(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  STICTION_RAW_FREE(p);
}

namespace stiction::test {

AllocationScope::AllocationScope() noexcept {
  g_count = 0;
  g_counting = true;
}
AllocationScope::~AllocationScope() {
  g_counting = false;
}
std::int64_t AllocationScope::count() const noexcept {
  return g_count;
}
bool counts_malloc() noexcept {
  return STICTION_HOOK_MALLOC != 0;
}

}  // namespace stiction::test
