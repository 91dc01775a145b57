// Sequence numbers of the rig link (rig/sequence.hpp): RFC 1982 comparison across the wrap at 2^32, and the
// receiver's counts (lost, duplicated, reordered, late) on scripted streams.
#include "tentacle/rig/sequence.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace tentacle::rig {
namespace {

using V = SequenceTracker::Verdict;

struct Counts {
  std::uint64_t received, lost, duplicated, reordered, late;
};

void expect_counts(const SequenceTracker& t, Counts c) {
  EXPECT_EQ(t.received(), c.received);
  EXPECT_EQ(t.lost(), c.lost);
  EXPECT_EQ(t.duplicated(), c.duplicated);
  EXPECT_EQ(t.reordered(), c.reordered);
  EXPECT_EQ(t.late(), c.late);
}

std::vector<V> feed(SequenceTracker& t, const std::vector<std::uint32_t>& s) {
  std::vector<V> out;
  for (const std::uint32_t x : s) out.push_back(t.accept(x));
  return out;
}

TEST(SeqCompare, Rfc1982) {
  EXPECT_TRUE(seq_before(1, 2));
  EXPECT_FALSE(seq_before(2, 1));
  EXPECT_FALSE(seq_before(5, 5));
  EXPECT_TRUE(seq_before(0xFFFFFFFFu, 0));  // across the wrap
  EXPECT_TRUE(seq_before(0xFFFFFFF0u, 0x10));
  EXPECT_FALSE(seq_before(0x10, 0xFFFFFFF0u));
  EXPECT_TRUE(seq_before(0, 0x7FFFFFFFu));
  EXPECT_FALSE(seq_before(0, 0x80000000u));  // distance 2^31: undefined, neither
  EXPECT_FALSE(seq_before(0x80000000u, 0));
  EXPECT_EQ(seq_distance(0xFFFFFFFEu, 2), 4);
  EXPECT_EQ(seq_distance(2, 0xFFFFFFFEu), -4);
  EXPECT_EQ(seq_distance(7, 7), 0);
}

TEST(SequenceTracker, InOrderAcrossTheWrap) {
  SequenceTracker t;
  EXPECT_FALSE(t.started());
  std::vector<std::uint32_t> s;
  for (std::uint32_t k = 0; k < 200; ++k) s.push_back(0xFFFFFF9Cu + k);  // 2^32 - 100 ... 99
  for (const V v : feed(t, s)) EXPECT_EQ(v, V::kNew);
  EXPECT_TRUE(t.started());
  EXPECT_EQ(t.newest(), 99u);
  expect_counts(t, {200, 0, 0, 0, 0});
}

TEST(SequenceTracker, LostThenReorderedAcrossTheWrap) {
  SequenceTracker t;
  // 0xFFFFFFFE, then 1 (skips 0xFFFFFFFF and 0: two lost), then 0 arrives late: reordered, one lost left
  EXPECT_EQ(feed(t, {0xFFFFFFFEu, 1u}), (std::vector<V>{V::kNew, V::kNew}));
  expect_counts(t, {2, 2, 0, 0, 0});
  EXPECT_EQ(t.accept(0), V::kLate);
  expect_counts(t, {3, 1, 0, 1, 0});
  EXPECT_EQ(t.accept(0), V::kDuplicate);  // seen now
  EXPECT_EQ(t.accept(0xFFFFFFFEu), V::kDuplicate);
  EXPECT_EQ(t.accept(1), V::kDuplicate);  // the newest
  expect_counts(t, {6, 1, 3, 1, 0});
  EXPECT_EQ(t.accept(0xFFFFFFFFu), V::kLate);
  expect_counts(t, {7, 0, 3, 2, 0});
}

TEST(SequenceTracker, ScriptedStream) {
  SequenceTracker t;
  //                 new new new dup lost 4,5  reordered 5  dup 3  new  late (older than the window)
  const auto v = feed(t, {1, 2, 3, 3, 6, 5, 3, 7});
  EXPECT_EQ(v, (std::vector<V>{V::kNew, V::kNew, V::kNew, V::kDuplicate, V::kNew, V::kLate, V::kDuplicate, V::kNew}));
  expect_counts(t, {8, 1, 2, 1, 0});
  // jump far ahead: 100 numbers lost; then 4 (not seen, but now 103 behind: outside the window) is late
  EXPECT_EQ(t.accept(108), V::kNew);
  expect_counts(t, {9, 101, 2, 1, 0});
  EXPECT_EQ(t.accept(4), V::kLate);
  expect_counts(t, {10, 101, 2, 1, 1});
  // inside the window: 108 - 63 = 45 is the oldest still tracked
  EXPECT_EQ(t.accept(45), V::kLate);
  expect_counts(t, {11, 100, 2, 2, 1});
  EXPECT_EQ(t.accept(44), V::kLate);  // 64 behind: late
  expect_counts(t, {12, 100, 2, 2, 2});
  EXPECT_EQ(t.accept(45), V::kDuplicate);
}

TEST(SequenceTracker, WindowEdges) {
  SequenceTracker t;
  t.accept(1000);
  t.accept(1064);  // 63 lost, window shifted by 64: only 1064 known
  expect_counts(t, {2, 63, 0, 0, 0});
  EXPECT_EQ(t.accept(1001), V::kLate);  // 63 behind: inside, was lost
  expect_counts(t, {3, 62, 0, 1, 0});
  EXPECT_EQ(t.accept(1000), V::kLate);  // 64 behind: outside (even though it was seen)
  expect_counts(t, {4, 62, 0, 1, 1});
}

TEST(SequenceTracker, OlderThanTheFirstIsLateNotReordered) {
  SequenceTracker t;
  t.accept(10);
  EXPECT_EQ(t.accept(9), V::kLate);  // never counted lost
  expect_counts(t, {2, 0, 0, 0, 1});
  t.accept(12);  // 11 lost
  EXPECT_EQ(t.accept(8), V::kLate);
  EXPECT_EQ(t.accept(11), V::kLate);
  expect_counts(t, {5, 0, 0, 1, 2});
}

TEST(SequenceTracker, HalfwayIsNeither) {
  SequenceTracker t;
  t.accept(0);
  EXPECT_EQ(t.accept(0x80000000u), V::kLate);  // neither before nor after: not accepted as new
  EXPECT_EQ(t.newest(), 0u);
  expect_counts(t, {2, 0, 0, 0, 1});
}

TEST(SequenceTracker, Reset) {
  SequenceTracker t;
  feed(t, {1, 5, 5});
  t.reset();
  EXPECT_FALSE(t.started());
  expect_counts(t, {0, 0, 0, 0, 0});
  EXPECT_EQ(t.accept(77), V::kNew);
  expect_counts(t, {1, 0, 0, 0, 0});
}

TEST(SequenceTracker, LongRandomLikeStreamKeepsTheBooks) {
  // every number of 0..9999 (offset to cross the wrap) once, in blocks of 8 sent in reverse order:
  // nothing is lost in the end, and every number arrived once
  SequenceTracker t;
  const std::uint32_t base = 0xFFFFF000u;
  t.accept(base - 1);  // the first number: what comes before it would be late
  for (std::uint32_t b = 0; b < 10000; b += 8)
    for (std::uint32_t k = 8; k-- > 0;) t.accept(base + b + k);
  EXPECT_EQ(t.received(), 10001u);
  EXPECT_EQ(t.lost(), 0u);
  EXPECT_EQ(t.duplicated(), 0u);
  EXPECT_EQ(t.late(), 0u);
  EXPECT_EQ(t.reordered(), 10000u - 10000u / 8);
  EXPECT_EQ(t.newest(), base + 9999u);
}

}  // namespace
}  // namespace tentacle::rig
