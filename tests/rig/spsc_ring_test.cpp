// SpscRing: capacity, full and empty behaviour, the dropped count, order through wrap-around, and one producer
// and one consumer thread at once.
#include "tentacle/rig/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace tentacle::rig {
namespace {

struct Record {
  std::uint64_t seq;
  double payload[3];  // a function of seq: a torn or stale record would not match
};

Record make_record(std::uint64_t seq) {
  const auto x = static_cast<double>(seq);
  return {seq, {x, 2 * x + 1, -x}};
}

bool consistent(const Record& r) {
  const auto x = static_cast<double>(r.seq);
  return r.payload[0] == x && r.payload[1] == 2 * x + 1 && r.payload[2] == -x;
}

TEST(SpscRing, CapacityIsRoundedUpToAPowerOfTwo) {
  EXPECT_EQ(SpscRing<int>(0).capacity(), 1u);
  EXPECT_EQ(SpscRing<int>(1).capacity(), 1u);
  EXPECT_EQ(SpscRing<int>(2).capacity(), 2u);
  EXPECT_EQ(SpscRing<int>(5).capacity(), 8u);
  EXPECT_EQ(SpscRing<int>(1024).capacity(), 1024u);
  EXPECT_EQ(SpscRing<int>(1025).capacity(), 2048u);
}

TEST(SpscRing, EmptyPopFailsAndLeavesTheOutputAlone) {
  SpscRing<int> r(4);
  int out = 42;
  EXPECT_FALSE(r.pop(out));
  EXPECT_EQ(out, 42);
  EXPECT_EQ(r.dropped(), 0u);
}

TEST(SpscRing, FullPushFailsAndIsCounted) {
  SpscRing<int> r(4);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(r.push(i)) << i;
  EXPECT_FALSE(r.push(100));
  EXPECT_FALSE(r.push(101));
  EXPECT_EQ(r.dropped(), 2u);
  // the dropped records are not in the ring: it still holds 0..3, in order
  int out = -1;
  ASSERT_TRUE(r.pop(out));
  EXPECT_EQ(out, 0);
  EXPECT_TRUE(r.push(4));  // one slot free again
  EXPECT_FALSE(r.push(102));
  EXPECT_EQ(r.dropped(), 3u);
  for (int want = 1; want <= 4; ++want) {
    ASSERT_TRUE(r.pop(out)) << want;
    EXPECT_EQ(out, want);
  }
  EXPECT_FALSE(r.pop(out));
  EXPECT_EQ(r.dropped(), 3u);
}

TEST(SpscRing, CapacityOneHoldsOneRecord) {
  SpscRing<int> r(1);
  int out = 0;
  EXPECT_TRUE(r.push(7));
  EXPECT_FALSE(r.push(8));
  ASSERT_TRUE(r.pop(out));
  EXPECT_EQ(out, 7);
  EXPECT_FALSE(r.pop(out));
  EXPECT_TRUE(r.push(9));
  ASSERT_TRUE(r.pop(out));
  EXPECT_EQ(out, 9);
  EXPECT_EQ(r.dropped(), 1u);
}

TEST(SpscRing, OrderIsKeptThroughManyWrapArounds) {
  SpscRing<Record> r(8);
  std::uint64_t next_push = 0, next_pop = 0;
  // bursts of 1..11 pushes (some overflow the 8 slots) then 1..7 pops: a single-threaded model of the ring
  std::uint64_t model_dropped = 0, held = 0;
  std::vector<std::uint64_t> in_ring;
  for (int round = 0; round < 2000; ++round) {
    for (int i = 0; i < 1 + round % 11; ++i) {
      const bool fits = held < r.capacity();
      EXPECT_EQ(r.push(make_record(next_push)), fits);
      if (fits) {
        in_ring.push_back(next_push);
        ++held;
      } else {
        ++model_dropped;
      }
      ++next_push;
    }
    for (int i = 0; i < 1 + round % 7; ++i) {
      Record out{};
      const bool any = held > 0;
      ASSERT_EQ(r.pop(out), any);
      if (!any) break;
      EXPECT_EQ(out.seq, in_ring[next_pop]);
      EXPECT_TRUE(consistent(out));
      ++next_pop;
      --held;
    }
  }
  EXPECT_EQ(r.dropped(), model_dropped);
  EXPECT_GT(model_dropped, 0u);
}

// One producer pushes 1e6 sequenced records without ever waiting; one consumer pops them. The consumer sees a
// strictly increasing subsequence of the pushes, each record whole, and as many as were pushed minus dropped.
void run_two_threads(std::size_t capacity, bool slow_consumer) {
  constexpr std::uint64_t kPushed = 1'000'000;
  SpscRing<Record> ring(capacity);
  std::atomic<bool> done{false};
  std::uint64_t producer_failed = 0;

  std::uint64_t received = 0, last_seq = 0, bad_order = 0, torn = 0;
  bool any = false;
  std::thread consumer([&] {
    Record r{};
    const auto take = [&] {
      if (any && r.seq <= last_seq) ++bad_order;
      if (r.seq >= kPushed || !consistent(r)) ++torn;
      last_seq = r.seq;
      any = true;
      ++received;
    };
    for (;;) {
      if (ring.pop(r)) {
        take();
        if (slow_consumer && received % 64 == 0) std::this_thread::yield();
      } else if (done.load(std::memory_order_acquire)) {
        if (!ring.pop(r)) break;  // drained: nothing is pushed after `done`
        take();
      }
    }
  });
  for (std::uint64_t seq = 0; seq < kPushed; ++seq)
    if (!ring.push(make_record(seq))) ++producer_failed;
  done.store(true, std::memory_order_release);
  consumer.join();

  EXPECT_EQ(bad_order, 0u);
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(ring.dropped(), producer_failed);
  EXPECT_EQ(received, kPushed - ring.dropped());
  EXPECT_GT(received, 0u);
  Record left{};
  EXPECT_FALSE(ring.pop(left));
}

TEST(SpscRing, TwoThreadsSeeAnIncreasingSubsequenceOfThePushes) {
  run_two_threads(1024, false);
}

TEST(SpscRing, TwoThreadsWithADroppingSmallRing) {
  run_two_threads(16, true);
}

}  // namespace
}  // namespace tentacle::rig
