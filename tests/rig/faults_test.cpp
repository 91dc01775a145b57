// Seeded fault injection (rig/faults.hpp): the --faults text form, the datagram layer's statistics and
// determinism, and the frame-content layer (stuck, spike).
#include "tentacle/rig/faults.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace tentacle::rig {
namespace {

using Bytes = std::vector<std::uint8_t>;

std::vector<std::string> lines(const Diagnostics& d) {
  std::vector<std::string> out;
  for (const auto& i : d.items()) out.push_back(i.to_string());
  return out;
}

constexpr const char* kKeys = "(keys: drop, burst, delay, jitter, dup, reorder, corrupt, outage, stuck, spike, saturate, seed)";

// ---- the text form --------------------------------------------------------------------------------------

TEST(ParseFaults, EveryKey) {
  FaultSpec f;
  Diagnostics d;
  ASSERT_TRUE(parse_faults("drop=0.1, burst=0.01:5,delay=2ms,jitter=500us,dup=0.02,reorder=0.03,corrupt=0.001,"
                           "outage=1.5:0.25,stuck=2:1s,spike=3:-0.5,saturate=4,seed=42",
                           f, d))
      << d.to_string();
  EXPECT_EQ(f.drop, 0.1);
  EXPECT_EQ(f.burst, 0.01);
  EXPECT_EQ(f.burst_length, 5);
  EXPECT_EQ(f.delay, 0.002);
  EXPECT_EQ(f.jitter, 0.0005);
  EXPECT_EQ(f.duplicate, 0.02);
  EXPECT_EQ(f.reorder, 0.03);
  EXPECT_EQ(f.corrupt, 0.001);
  EXPECT_EQ(f.outage_at, 1.5);
  EXPECT_EQ(f.outage_for, 0.25);
  EXPECT_EQ(f.stuck_at, 2.0);
  EXPECT_EQ(f.stuck_for, 1.0);
  EXPECT_EQ(f.spike_at, 3.0);
  EXPECT_EQ(f.spike, -0.5);
  EXPECT_EQ(f.saturate_at, 4.0);
  EXPECT_EQ(f.seed, 42u);
  EXPECT_TRUE(f.any());
  EXPECT_EQ(to_string(f),
            "drop=0.1,burst=0.01:5,delay=0.002,jitter=5e-04,dup=0.02,reorder=0.03,corrupt=0.001,outage=1.5:0.25,"
            "stuck=2:1,spike=3:-0.5,saturate=4,seed=42");
}

TEST(ParseFaults, RoundTrip) {
  for (const char* text : {"", "drop=0.25", "delay=1us", "jitter=0.3ms,seed=18446744073709551615", "outage=0:0",
                           "spike=0.1:1e-3", "burst=1:1", "stuck=0.001:0.002,saturate=0"}) {
    FaultSpec f, g;
    Diagnostics d;
    ASSERT_TRUE(parse_faults(text, f, d)) << text << "\n" << d.to_string();
    const std::string s = to_string(f);
    ASSERT_TRUE(parse_faults(s, g, d)) << s << "\n" << d.to_string();
    EXPECT_EQ(to_string(g), s);
    EXPECT_EQ(g.drop, f.drop);
    EXPECT_EQ(g.delay, f.delay);
    EXPECT_EQ(g.jitter, f.jitter);
    EXPECT_EQ(g.burst, f.burst);
    EXPECT_EQ(g.burst_length, f.burst_length);
    EXPECT_EQ(g.outage_at, f.outage_at);
    EXPECT_EQ(g.outage_for, f.outage_for);
    EXPECT_EQ(g.stuck_at, f.stuck_at);
    EXPECT_EQ(g.stuck_for, f.stuck_for);
    EXPECT_EQ(g.spike_at, f.spike_at);
    EXPECT_EQ(g.spike, f.spike);
    EXPECT_EQ(g.saturate_at, f.saturate_at);
    EXPECT_EQ(g.seed, f.seed);
  }
}

TEST(ParseFaults, EmptyIsNoFault) {
  FaultSpec f;
  Diagnostics d;
  EXPECT_TRUE(parse_faults("", f, d));
  EXPECT_FALSE(f.any());
  EXPECT_EQ(to_string(f), "");
  f.seed = 9;
  EXPECT_FALSE(f.any());  // a seed alone configures no fault
}

TEST(ParseFaults, EveryProblemAtOnce) {
  FaultSpec f;
  f.drop = 0.5;  // left as it was
  Diagnostics d;
  EXPECT_FALSE(parse_faults("drop=1.5,burst=0.1,delay=-1,jitter=abc,foo=1,outage=1,seed=-3,dup,spike=1:x,"
                            "drop=0.2,burst=0.1:0,stuck=-1:2,reorder=,corrupt=nan",
                            f, d));
  EXPECT_EQ(f.drop, 0.5);
  const std::vector<std::string> want = {
      "--faults.drop = 1.5: must be a probability in [0, 1]",
      "--faults.burst = 0.1: must be P:N (probability:packets)",
      "--faults.delay = -1: must be >= 0",
      "--faults.jitter = abc: must be a time in s (suffix ms or us allowed)",
      std::string("--faults.foo = 1: unknown key ") + kKeys,
      "--faults.outage = 1: must be T:D (start:duration)",
      "--faults.seed = -3: must be an unsigned integer",
      std::string("--faults = dup: must be key=value ") + kKeys,
      "--faults.spike = 1:x: must be a number",
      "--faults.drop = 0.2: given twice",
      "--faults.burst = 0.1:0: given twice",
      "--faults.stuck = -1:2: must be >= 0",
      "--faults.reorder: must be a number",
      "--faults.corrupt = nan: must be a number",
  };
  EXPECT_EQ(lines(d), want);
}

TEST(ParseFaults, BurstCountAndTimes) {
  FaultSpec f;
  Diagnostics d;
  EXPECT_FALSE(parse_faults("burst=2:0,outage=1ms:xs", f, d));
  EXPECT_EQ(lines(d), (std::vector<std::string>{
                          "--faults.burst = 2:0: must be a probability in [0, 1]",
                          "--faults.burst = 2:0: must be an integer >= 1",
                          "--faults.outage = 1ms:xs: must be a time in s (suffix ms or us allowed)",
                      }));
}

// ---- LinkFaults ----------------------------------------------------------------------------------------

/// A packet whose first 4 bytes are its id.
Bytes packet(std::uint32_t id, std::size_t n = 32) {
  Bytes b(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<std::uint8_t>(i * 31 + id);
  for (int k = 0; k < 4; ++k) b[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(id >> (8 * k));
  return b;
}
std::uint32_t id_of(std::span<const std::uint8_t> b) {
  return static_cast<std::uint32_t>(b[0] | (b[1] << 8) | (b[2] << 16) | (b[3] << 24));
}

struct Out {
  std::uint32_t id;
  std::int64_t at;
  Bytes bytes;
};

/// Submits n packets, one per ms of fault time, releasing at each ms (and for `tail_ms` more).
std::vector<Out> run(LinkFaults& lf, std::uint32_t n, std::int64_t tail_ms = 0) {
  std::vector<Out> out;
  const std::int64_t ms = 1'000'000;
  for (std::int64_t k = 0; k < static_cast<std::int64_t>(n) + tail_ms; ++k) {
    const std::int64_t now = k * ms;
    if (k < static_cast<std::int64_t>(n)) lf.submit(packet(static_cast<std::uint32_t>(k)), now);
    lf.release(now, [&](std::span<const std::uint8_t> b) { out.push_back({id_of(b), now, Bytes(b.begin(), b.end())}); });
  }
  return out;
}

TEST(LinkFaults, NoFaultsPassesEverythingAtOnce) {
  LinkFaults lf({}, 64);
  const auto out = run(lf, 100);
  ASSERT_EQ(out.size(), 100u);
  for (std::uint32_t k = 0; k < 100; ++k) {
    EXPECT_EQ(out[k].id, k);
    EXPECT_EQ(out[k].at, static_cast<std::int64_t>(k) * 1'000'000);
    EXPECT_EQ(out[k].bytes, packet(k));
  }
}

TEST(LinkFaults, DropRateWithinBinomialBound) {
  for (const double p : {0.01, 0.1, 0.5}) {
    FaultSpec s;
    s.drop = p;
    s.seed = 12345;
    LinkFaults lf(s, 64);
    const std::uint32_t n = 20000;
    const auto out = run(lf, n);
    const double sigma = std::sqrt(n * p * (1 - p));
    EXPECT_NEAR(static_cast<double>(lf.counters().dropped), n * p, 5 * sigma) << p;
    EXPECT_EQ(out.size() + lf.counters().dropped, n);
  }
}

TEST(LinkFaults, SameSeedSameDecisions) {
  FaultSpec s;
  s.drop = 0.1;
  s.duplicate = 0.1;
  s.reorder = 0.1;
  s.corrupt = 0.1;
  s.jitter = 0.005;
  s.burst = 0.01;
  s.burst_length = 4;
  s.seed = 99;
  LinkFaults a(s, 64), b(s, 64);
  const auto oa = run(a, 3000, 20), ob = run(b, 3000, 20);
  ASSERT_EQ(oa.size(), ob.size());
  for (std::size_t i = 0; i < oa.size(); ++i) {
    EXPECT_EQ(oa[i].id, ob[i].id);
    EXPECT_EQ(oa[i].at, ob[i].at);
    EXPECT_EQ(oa[i].bytes, ob[i].bytes);
  }
  // another seed: other decisions
  s.seed = 100;
  LinkFaults c(s, 64);
  const auto oc = run(c, 3000, 20);
  bool differ = oc.size() != oa.size();
  for (std::size_t i = 0; !differ && i < oa.size(); ++i) differ = oa[i].id != oc[i].id || oa[i].at != oc[i].at;
  EXPECT_TRUE(differ);
}

TEST(LinkFaults, DelayAndJitter) {
  FaultSpec s;
  s.delay = 0.010;
  s.jitter = 0.020;
  s.seed = 3;
  LinkFaults a(s, 64);
  const auto out = run(a, 500, 40);
  ASSERT_EQ(out.size(), 500u);
  EXPECT_EQ(a.counters().delayed, 500u);
  std::vector<std::int64_t> delay(500, -1);
  for (const Out& o : out) delay[o.id] = o.at - static_cast<std::int64_t>(o.id) * 1'000'000;
  bool some_swapped = false;
  for (std::uint32_t k = 0; k < 500; ++k) {
    EXPECT_GE(delay[k], 10'000'000) << k;  // never early
    EXPECT_LE(delay[k], 30'000'000) << k;  // released by delay + jitter
  }
  for (std::size_t i = 1; i < out.size(); ++i) some_swapped = some_swapped || out[i].id < out[i - 1].id;
  EXPECT_TRUE(some_swapped);  // jitter larger than the spacing reorders
  // all released at once, long after: the same packets in order of release time (the order the stepped run saw)
  LinkFaults b(s, 64, 512);  // all 500 held at once
  for (std::uint32_t k = 0; k < 500; ++k) b.submit(packet(k), static_cast<std::int64_t>(k) * 1'000'000);
  std::vector<std::uint32_t> ids;
  b.release(10'000'000'000, [&](std::span<const std::uint8_t> p) { ids.push_back(id_of(p)); });
  ASSERT_EQ(ids.size(), 500u);
  for (std::size_t i = 1; i < ids.size(); ++i)
    EXPECT_LE(static_cast<std::int64_t>(ids[i - 1]) * 1'000'000 + delay[ids[i - 1]],
              static_cast<std::int64_t>(ids[i]) * 1'000'000 + delay[ids[i]])
        << i;
}

TEST(LinkFaults, FixedDelayKeepsOrder) {
  FaultSpec s;
  s.delay = 0.0035;
  LinkFaults lf(s, 64);
  const auto out = run(lf, 50, 10);
  ASSERT_EQ(out.size(), 50u);
  for (std::uint32_t k = 0; k < 50; ++k) {
    EXPECT_EQ(out[k].id, k);
    EXPECT_EQ(out[k].at, static_cast<std::int64_t>(k) * 1'000'000 + 4'000'000);  // due at +3.5 ms, seen at +4
  }
}

TEST(LinkFaults, ReorderSwapsAdjacent) {
  FaultSpec s;
  s.reorder = 1.0;
  LinkFaults all(s, 64);
  std::vector<std::uint32_t> ids;
  for (const Out& o : run(all, 6)) ids.push_back(o.id);
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{1, 0, 3, 2, 5, 4}));
  EXPECT_EQ(all.counters().reordered, 3u);

  s.reorder = 0.2;
  s.seed = 8;
  LinkFaults some(s, 64);
  const auto out = run(some, 2000);
  // a packet held at the very end still waits for a next one
  const bool last_held = out.size() == 1999u;
  ASSERT_TRUE(out.size() == 2000u || last_held) << out.size();
  std::uint64_t swaps = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const auto d = static_cast<std::int64_t>(out[i].id) - static_cast<std::int64_t>(i);
    EXPECT_LE(std::abs(d), 1) << i;
    if (d == 1) ++swaps;
  }
  EXPECT_EQ(swaps + (last_held ? 1 : 0), some.counters().reordered);
  // held with probability 0.2 when none is held: a fraction 0.2 / 1.2 of the packets
  EXPECT_NEAR(static_cast<double>(some.counters().reordered), 2000 * 0.2 / 1.2, 5 * std::sqrt(2000 * 0.2));
}

TEST(LinkFaults, CorruptFlipsExactlyOneByte) {
  FaultSpec s;
  s.corrupt = 1.0;
  s.seed = 5;
  LinkFaults lf(s, 64);
  const auto out = run(lf, 1000);
  ASSERT_EQ(out.size(), 1000u);
  EXPECT_EQ(lf.counters().corrupted, 1000u);
  std::vector<int> hits(32, 0);
  for (const Out& o : out) {
    // the id may be the corrupted byte: find the packet by position instead
    const Bytes want = packet(static_cast<std::uint32_t>(o.at / 1'000'000));
    ASSERT_EQ(o.bytes.size(), want.size());
    int differ = 0;
    for (std::size_t i = 0; i < want.size(); ++i) {
      if (o.bytes[i] != want[i]) {
        ++differ;
        EXPECT_EQ(o.bytes[i], want[i] ^ 0xFF);
        ++hits[i];
      }
    }
    EXPECT_EQ(differ, 1);
  }
  for (int h : hits) EXPECT_GT(h, 0);  // every offset is hit (1000 draws over 32 bytes)
}

TEST(LinkFaults, DuplicateAndBurst) {
  FaultSpec s;
  s.duplicate = 1.0;
  LinkFaults dup(s, 64);
  const auto out = run(dup, 10);
  ASSERT_EQ(out.size(), 20u);
  for (std::uint32_t k = 0; k < 20; ++k) EXPECT_EQ(out[k].id, k / 2);
  EXPECT_EQ(dup.counters().duplicated, 10u);

  FaultSpec b;
  b.burst = 0.02;
  b.burst_length = 7;
  b.seed = 11;
  LinkFaults burst(b, 64);
  const std::uint32_t n = 5000;
  const auto got = run(burst, n);
  std::vector<bool> delivered(n, false);
  for (const Out& o : got) delivered[o.id] = true;
  // dropped packets come in runs of whole bursts (a burst may start right after another)
  std::uint32_t run_len = 0, runs = 0;
  for (std::uint32_t k = 0; k <= n; ++k) {
    if (k < n && !delivered[k]) {
      ++run_len;
      continue;
    }
    if (run_len > 0 && k < n) {
      EXPECT_EQ(run_len % 7, 0u) << "run ending at " << k;
      ++runs;
    }
    run_len = 0;
  }
  EXPECT_GT(runs, 0u);
  EXPECT_EQ(burst.counters().burst_dropped, n - got.size());
}

TEST(LinkFaults, OutageWindow) {
  FaultSpec s;
  s.outage_at = 0.1;
  s.outage_for = 0.05;
  LinkFaults lf(s, 64);
  EXPECT_FALSE(lf.down(99'999'999));
  EXPECT_TRUE(lf.down(100'000'000));
  EXPECT_TRUE(lf.down(149'999'999));
  EXPECT_FALSE(lf.down(150'000'000));
  const auto out = run(lf, 300);
  EXPECT_EQ(out.size(), 250u);
  EXPECT_EQ(lf.counters().outage_dropped, 50u);
  for (const Out& o : out) EXPECT_TRUE(o.id < 100 || o.id >= 150) << o.id;
  lf.count_rx_dropped();
  EXPECT_EQ(lf.counters().outage_rx_dropped, 1u);
  LinkFaults none({}, 64);
  EXPECT_FALSE(none.down(0));
}

TEST(LinkFaults, FullQueueDrops) {
  FaultSpec s;
  s.delay = 1.0;
  LinkFaults lf(s, 64, 4);
  for (std::uint32_t k = 0; k < 10; ++k) lf.submit(packet(k), k);
  EXPECT_EQ(lf.counters().dropped, 6u);
  std::vector<std::uint32_t> ids;
  lf.release(2'000'000'000, [&](std::span<const std::uint8_t> p) { ids.push_back(id_of(p)); });
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{0, 1, 2, 3}));
  // a packet larger than a slot is dropped
  lf.submit(packet(0, 65), 0);
  EXPECT_EQ(lf.counters().dropped, 7u);
}

// ---- SensorFaults ----------------------------------------------------------------------------------------

const RigLayout kLayout{2, 2, 3, 1, 4, true};

SensorFrame frame_at(double t) {
  SensorFrame f = make_sensor_frame(kLayout);
  for (std::size_t i = 0; i < f.angles.size(); ++i) f.angles[i] = 1.5 + t + 0.001 * static_cast<double>(i);
  for (std::size_t i = 0; i < f.y.size(); ++i) f.y[i] = t + 0.01 * static_cast<double>(i);
  for (std::size_t i = 0; i < f.y_rate.size(); ++i) f.y_rate[i] = -t;
  f.kappa_m = {2 * t, 3 * t};
  f.kappa_m_rate = {4 * t, 5 * t};
  for (std::size_t i = 0; i < f.film_counts.size(); ++i) f.film_counts[i] = static_cast<std::int32_t>(1000 * t) + 1;
  f.motor_position = {7 * t, 8 * t};
  f.pressure[0] = 9 * t;
  return f;
}

TEST(SensorFaults, StuckFreezesTheReadings) {
  FaultSpec s;
  s.stuck_at = 1.0;
  s.stuck_for = 0.5;
  SensorFaults sf(s, kLayout);
  const SensorFrame at1 = frame_at(1.0);
  for (int k = 0; k <= 20; ++k) {
    const double t = k / 10.0;
    SensorFrame f = frame_at(t);
    sf.apply(t, f);
    const SensorFrame own = frame_at(t);
    const bool stuck = t >= 1.0 && t < 1.5;
    const SensorFrame& want = stuck ? at1 : own;
    EXPECT_EQ(f.y, want.y) << t;
    EXPECT_EQ(f.y_rate, want.y_rate) << t;
    EXPECT_EQ(f.kappa_m, want.kappa_m) << t;
    EXPECT_EQ(f.kappa_m_rate, want.kappa_m_rate) << t;
    EXPECT_EQ(f.film_counts, want.film_counts) << t;
    // the motor, the pressure and the joint angles keep reading (the runtime's film-vs-angle check)
    EXPECT_EQ(f.angles, own.angles) << t;
    EXPECT_EQ(f.motor_position, own.motor_position) << t;
    EXPECT_EQ(f.pressure, own.pressure) << t;
  }
  EXPECT_EQ(sf.counters().stuck_frames, 5u);
  EXPECT_EQ(sf.counters().spikes, 0u);
}

TEST(SensorFaults, StuckAtTheFirstFrameAfterItsStart) {
  FaultSpec s;
  s.stuck_at = 0.25;
  s.stuck_for = 1.0;
  SensorFaults sf(s, kLayout);
  for (int k = 0; k <= 10; ++k) {
    const double t = k / 10.0;
    SensorFrame f = frame_at(t);
    sf.apply(t, f);
    EXPECT_EQ(f.y, frame_at(t < 0.3 ? t : 0.3).y) << t;  // 0.3: the first frame at or after 0.25
  }
}

TEST(SensorFaults, SpikeOnce) {
  FaultSpec s;
  s.spike_at = 0.35;
  s.spike = 2.5;
  SensorFaults sf(s, kLayout);
  for (int k = 0; k <= 10; ++k) {
    const double t = k / 10.0;
    SensorFrame f = frame_at(t);
    sf.apply(t, f);
    const SensorFrame own = frame_at(t);
    const double a = k == 4 ? 2.5 : 0.0;
    for (std::size_t i = 0; i < f.y.size(); ++i) EXPECT_EQ(f.y[i], own.y[i] + a) << t;
    EXPECT_EQ(f.y_rate, own.y_rate);
    EXPECT_EQ(f.kappa_m[0], own.kappa_m[0] + a);
    EXPECT_EQ(f.kappa_m[1], own.kappa_m[1] + a);
    EXPECT_EQ(f.kappa_m_rate, own.kappa_m_rate);
    for (std::size_t i = 0; i < f.film_counts.size(); ++i)
      EXPECT_EQ(f.film_counts[i], own.film_counts[i] + (k == 4 ? 250 : 0)) << t;  // default 100 counts per rad/m
    EXPECT_EQ(f.angles, own.angles);
    EXPECT_EQ(f.motor_position, own.motor_position);
  }
  EXPECT_EQ(sf.counters().spikes, 1u);
  EXPECT_FALSE(sf.motor_saturated(100.0));
}

TEST(SensorFaults, SpikeThroughTheFilmSensitivity) {
  // A rad/m of film curvature at 2500 counts per rad/m: round(0.0123 * 2500) = round(30.75) = 31 counts; the
  // angle-network readings and the tip curvature are offset by A itself, whatever the films' sensitivity
  FaultSpec s;
  s.spike_at = 0.0;
  s.spike = 0.0123;
  SensorFaults sf(s, kLayout, 2500.0);
  SensorFrame f = frame_at(0.5);
  sf.apply(0.5, f);
  const SensorFrame own = frame_at(0.5);
  for (std::size_t i = 0; i < f.film_counts.size(); ++i) EXPECT_EQ(f.film_counts[i], own.film_counts[i] + 31) << i;
  for (std::size_t i = 0; i < f.y.size(); ++i) EXPECT_EQ(f.y[i], own.y[i] + 0.0123) << i;
  EXPECT_EQ(f.kappa_m[0], own.kappa_m[0] + 0.0123);
  EXPECT_EQ(f.kappa_m[1], own.kappa_m[1] + 0.0123);
  // a negative sensitivity (a bridge wired the other way) offsets the other way: round(-30.75) = -31
  SensorFaults neg(s, kLayout, -2500.0);
  SensorFrame g = frame_at(0.5);
  neg.apply(0.5, g);
  for (std::size_t i = 0; i < g.film_counts.size(); ++i) EXPECT_EQ(g.film_counts[i], own.film_counts[i] - 31) << i;
  // the offset saturates at the i32 range instead of wrapping
  SensorFaults huge(s, kLayout, 1e12);
  SensorFrame h = frame_at(0.5);
  huge.apply(0.5, h);
  for (const std::int32_t c : h.film_counts) EXPECT_EQ(c, std::numeric_limits<std::int32_t>::max());
}

TEST(SensorFaults, NegativeSpikeRoundsTheCountsAndSaturates) {
  FaultSpec s;
  s.spike_at = 0.0;
  s.spike = -0.015;  // counts: round(-1.5) = -2
  s.saturate_at = 2.0;
  SensorFaults sf(s, kLayout);
  SensorFrame f = frame_at(0.0);
  sf.apply(0.0, f);
  EXPECT_EQ(f.film_counts[0], 1 - 2);
  EXPECT_FALSE(sf.motor_saturated(1.999));
  EXPECT_TRUE(sf.motor_saturated(2.0));
}

}  // namespace
}  // namespace tentacle::rig
