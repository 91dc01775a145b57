#pragma once
// A counting harness for "no allocation in step", shared by every test executable that needs it.
//
// Usage: in exactly ONE translation unit of a test executable,
//     #define TENTACLE_ALLOC_COUNTER_DEFINE
//     #include "support/alloc_counter.hpp"
// replaces the global operator new/delete of that executable with counting ones; every other file only
// includes the header and reads tentacle::test::allocations(). Replacement functions may not be inline, hence
// the one-TU rule (a second definition is a link error, not a silent miscount).
#include <atomic>
#include <cstddef>

namespace tentacle::test {

/// Global operator new calls of this executable since it started (all threads).
long allocations();

/// Counts the allocations of a scope: AllocationScope s; ...; s.count().
class AllocationScope {
 public:
  AllocationScope() : start_(allocations()) {}
  [[nodiscard]] long count() const { return allocations() - start_; }

 private:
  long start_;
};

}  // namespace tentacle::test

#ifdef TENTACLE_ALLOC_COUNTER_DEFINE
#include <cstdlib>
#include <new>

namespace tentacle::test {
namespace detail {
inline std::atomic<long> g_allocations{0};
}
long allocations() { return detail::g_allocations.load(); }
}  // namespace tentacle::test

void* operator new(std::size_t n) {
  ++tentacle::test::detail::g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  ++tentacle::test::detail::g_allocations;
  const std::size_t al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
#endif
