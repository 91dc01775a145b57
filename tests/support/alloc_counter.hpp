#pragma once
// Counts heap allocations made by this thread inside a window: the "no allocation in step" checks of every
// plant share it (tests/conformance, tests/chain/chain_alloc_test.cpp).
//
//   tentacle::testing::AllocWindow w;   // opens the window on this thread
//   step(model, data);
//   EXPECT_EQ(w.count(), 0);            // operator new calls since the window opened
//
// The counting replaces the global operator new / delete (every form, aligned included). A replacement
// function must be defined exactly once per executable and must not be inline, so exactly ONE source file of
// a test executable defines TENTACLE_ALLOC_COUNTER_IMPLEMENTATION before including this header; every other
// file includes it plainly. Allocations are counted only on the thread that opened a window and only while
// it is open (thread-local flag and counter: gtest's own bookkeeping on other threads is not counted, and
// an assertion message built outside the window is not either). Windows do not nest.
// Also kept: a process-wide count of every operator new (all threads, since start), for tests that difference
// it around a call: tentacle::test::allocations() and tentacle::test::AllocationScope; TENTACLE_ALLOC_COUNTER_DEFINE
// is accepted as another name of TENTACLE_ALLOC_COUNTER_IMPLEMENTATION.
#include <atomic>
#include <cstddef>

namespace tentacle::testing {

namespace alloc_detail {
// constant-initialised thread-locals (no TLS constructor runs inside operator new)
inline thread_local bool t_counting = false;
inline thread_local long t_count = 0;
inline std::atomic<long> g_count{0};  // every operator new of the process
}  // namespace alloc_detail

/// Opens a counting window on this thread; closes it on destruction (or at stop()).
class AllocWindow {
 public:
  AllocWindow() {
    alloc_detail::t_count = 0;
    alloc_detail::t_counting = true;
  }
  ~AllocWindow() { alloc_detail::t_counting = false; }
  AllocWindow(const AllocWindow&) = delete;
  AllocWindow& operator=(const AllocWindow&) = delete;
  /// Pauses counting (e.g. around test code between the calls under test); resume() continues it.
  void pause() { alloc_detail::t_counting = false; }
  void resume() { alloc_detail::t_counting = true; }
  /// operator new calls on this thread while the window was open.
  [[nodiscard]] long count() const { return alloc_detail::t_count; }
};

}  // namespace tentacle::testing

namespace tentacle::test {
/// Global operator new calls of this executable since it started (all threads).
inline long allocations() { return tentacle::testing::alloc_detail::g_count.load(); }
/// Counts the allocations (all threads) of a scope: AllocationScope s; ...; s.count().
class AllocationScope {
 public:
  AllocationScope() : start_(allocations()) {}
  [[nodiscard]] long count() const { return allocations() - start_; }

 private:
  long start_;
};
}  // namespace tentacle::test

#if defined(TENTACLE_ALLOC_COUNTER_DEFINE) && !defined(TENTACLE_ALLOC_COUNTER_IMPLEMENTATION)
#define TENTACLE_ALLOC_COUNTER_IMPLEMENTATION
#endif
#ifdef TENTACLE_ALLOC_COUNTER_IMPLEMENTATION
#include <cstdlib>
#include <new>

namespace tentacle::testing::alloc_detail {
inline void* counted_malloc(std::size_t n) {
  ++g_count;
  if (t_counting) ++t_count;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
inline void* counted_aligned(std::size_t n, std::align_val_t a) {
  ++g_count;
  if (t_counting) ++t_count;
  const std::size_t al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
}  // namespace tentacle::testing::alloc_detail

void* operator new(std::size_t n) { return tentacle::testing::alloc_detail::counted_malloc(n); }
void* operator new[](std::size_t n) { return tentacle::testing::alloc_detail::counted_malloc(n); }
void* operator new(std::size_t n, std::align_val_t a) { return tentacle::testing::alloc_detail::counted_aligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return tentacle::testing::alloc_detail::counted_aligned(n, a); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return tentacle::testing::alloc_detail::counted_malloc(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#endif
