// Seeded fault injection of `tentacle rig serve` (rig/faults.hpp): the --faults text form, the datagram layer
// (LinkFaults) and the frame-content layer (SensorFaults).
#include "tentacle/rig/faults.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace tentacle::rig {

// ---- the text form ---------------------------------------------------------------------------------------

namespace {

constexpr const char* kKeys = "drop, burst, delay, jitter, dup, reorder, corrupt, outage, stuck, spike, saturate, seed";

bool parse_double(std::string_view t, double& x) {
  if (t.empty()) return false;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
  return ec == std::errc() && end == t.data() + t.size() && std::isfinite(x);
}

/// A time in s, with an optional suffix s, ms or us.
bool parse_time(std::string_view t, double& x) {
  double scale = 1.0;
  if (t.ends_with("ms")) scale = 1e3, t.remove_suffix(2);
  else if (t.ends_with("us")) scale = 1e6, t.remove_suffix(2);
  else if (t.ends_with("s")) t.remove_suffix(1);
  if (!parse_double(t, x)) return false;
  x /= scale;
  return true;
}

class Parser {
 public:
  Parser(Diagnostics& d, std::string field, std::string_view value) : d_(d), field_(std::move(field)), value_(value) {}

  bool probability(std::string_view t, double& p) {
    if (!parse_double(t, p)) return fail("must be a number");
    if (p < 0.0 || p > 1.0) return fail("must be a probability in [0, 1]");
    return true;
  }
  bool time(std::string_view t, double& x) {
    if (!parse_time(t, x)) return fail("must be a time in s (suffix ms or us allowed)");
    if (x < 0.0) return fail("must be >= 0");
    return true;
  }
  bool number(std::string_view t, double& x) {
    if (!parse_double(t, x)) return fail("must be a number");
    return true;
  }
  bool count(std::string_view t, int& n) {
    long long v = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc() || end != t.data() + t.size() || v < 1 ||
        v > std::numeric_limits<int>::max())
      return fail("must be an integer >= 1");
    n = static_cast<int>(v);
    return true;
  }
  bool seed(std::string_view t, std::uint64_t& s) {
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), s);
    if (t.empty() || ec != std::errc() || end != t.data() + t.size()) return fail("must be an unsigned integer");
    return true;
  }
  /// Splits `A:B`; false (reported) when there is no ':'.
  bool pair(std::string_view form, std::string_view& a, std::string_view& b) {
    const auto colon = value_.find(':');
    if (colon == std::string_view::npos) return fail("must be " + std::string(form));
    a = value_.substr(0, colon);
    b = value_.substr(colon + 1);
    return true;
  }
  bool fail(const std::string& rule) {
    d_.add(field_, std::string(value_), rule);
    return false;
  }

 private:
  Diagnostics& d_;
  std::string field_;
  std::string_view value_;
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

/// A uniform double in [0, 1) from 53 bits of the generator (portable: no distribution object).
double uniform(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

}  // namespace

bool FaultSpec::any() const noexcept {
  return drop > 0.0 || burst > 0.0 || delay > 0.0 || jitter > 0.0 || duplicate > 0.0 || reorder > 0.0 ||
         corrupt > 0.0 || outage_at >= 0.0 || stuck_at >= 0.0 || spike_at >= 0.0 || saturate_at >= 0.0;
}

bool parse_faults(std::string_view text, FaultSpec& out, Diagnostics& diags) {
  FaultSpec f;
  bool ok = true;
  std::string seen = ",";
  std::size_t start = 0;
  text = trim(text);
  while (!text.empty() && start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string_view item = trim(text.substr(start, comma - start));
    start = comma + 1;
    const auto eq = item.find('=');
    if (eq == std::string_view::npos || eq == 0) {
      diags.add("--faults", std::string(item), "must be key=value (keys: " + std::string(kKeys) + ")");
      ok = false;
      continue;
    }
    const std::string key(trim(item.substr(0, eq)));
    const std::string_view value = trim(item.substr(eq + 1));
    Parser p(diags, "--faults." + key, value);
    if (seen.find("," + key + ",") != std::string::npos) {
      ok = p.fail("given twice") && ok;
      continue;
    }
    seen += key + ",";
    std::string_view a, b;
    bool good = true;
    if (key == "drop") good = p.probability(value, f.drop);
    else if (key == "dup") good = p.probability(value, f.duplicate);
    else if (key == "reorder") good = p.probability(value, f.reorder);
    else if (key == "corrupt") good = p.probability(value, f.corrupt);
    else if (key == "delay") good = p.time(value, f.delay);
    else if (key == "jitter") good = p.time(value, f.jitter);
    else if (key == "saturate") good = p.time(value, f.saturate_at);
    else if (key == "seed") good = p.seed(value, f.seed);
    else if (key == "burst") {
      good = p.pair("P:N (probability:packets)", a, b);
      if (good) {
        const bool pa = p.probability(a, f.burst);
        const bool pb = p.count(b, f.burst_length);
        good = pa && pb;
      }
    } else if (key == "outage" || key == "stuck") {
      double& at = key == "outage" ? f.outage_at : f.stuck_at;
      double& dur = key == "outage" ? f.outage_for : f.stuck_for;
      good = p.pair("T:D (start:duration)", a, b);
      if (good) {
        const bool pa = p.time(a, at);
        const bool pb = p.time(b, dur);
        good = pa && pb;
      }
    } else if (key == "spike") {
      good = p.pair("T:A (time:amplitude)", a, b);
      if (good) {
        const bool pa = p.time(a, f.spike_at);
        const bool pb = p.number(b, f.spike);
        good = pa && pb;
      }
    } else {
      good = p.fail("unknown key (keys: " + std::string(kKeys) + ")");
    }
    ok = good && ok;
  }
  if (ok) out = f;
  return ok;
}

std::string to_string(const FaultSpec& f) {
  std::string s;
  auto add = [&s](const std::string& item) {
    if (!s.empty()) s += ',';
    s += item;
  };
  const auto n = [](double x) { return format_number(x); };
  if (f.drop > 0.0) add("drop=" + n(f.drop));
  if (f.burst > 0.0 || f.burst_length != 0) add("burst=" + n(f.burst) + ":" + std::to_string(f.burst_length));
  if (f.delay > 0.0) add("delay=" + n(f.delay));
  if (f.jitter > 0.0) add("jitter=" + n(f.jitter));
  if (f.duplicate > 0.0) add("dup=" + n(f.duplicate));
  if (f.reorder > 0.0) add("reorder=" + n(f.reorder));
  if (f.corrupt > 0.0) add("corrupt=" + n(f.corrupt));
  if (f.outage_at >= 0.0) add("outage=" + n(f.outage_at) + ":" + n(f.outage_for));
  if (f.stuck_at >= 0.0) add("stuck=" + n(f.stuck_at) + ":" + n(f.stuck_for));
  if (f.spike_at >= 0.0) add("spike=" + n(f.spike_at) + ":" + n(f.spike));
  if (f.saturate_at >= 0.0) add("saturate=" + n(f.saturate_at));
  if (f.seed != 1) add("seed=" + std::to_string(f.seed));
  return s;
}

// ---- LinkFaults ------------------------------------------------------------------------------------------

LinkFaults::LinkFaults(const FaultSpec& spec, std::size_t max_size, std::size_t slots)
    : spec_(spec), rng_(spec.seed), slots_(slots) {
  for (Slot& s : slots_) s.bytes.assign(max_size, 0);
}

bool LinkFaults::down(std::int64_t now_ns) const noexcept {
  if (spec_.outage_at < 0.0) return false;
  const std::int64_t from = to_ns(spec_.outage_at);
  return now_ns >= from && now_ns < from + to_ns(spec_.outage_for);
}

bool LinkFaults::enqueue(std::span<const std::uint8_t> packet, std::int64_t release_ns, bool corrupt) noexcept {
  // the corrupt offset is drawn whether or not a slot is found: the stream of decisions does not depend on
  // the queue's state
  const std::size_t offset =
      corrupt && !packet.empty() ? static_cast<std::size_t>(uniform(rng_) * static_cast<double>(packet.size())) : 0;
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    Slot& s = slots_[k];
    if (s.used) continue;
    if (packet.size() > s.bytes.size()) return false;
    std::copy(packet.begin(), packet.end(), s.bytes.begin());
    s.size = packet.size();
    if (corrupt && !packet.empty()) s.bytes[std::min(offset, packet.size() - 1)] ^= 0xFFu;
    s.release_ns = release_ns;
    s.order = order_++;
    s.used = true;
    return true;
  }
  return false;
}

void LinkFaults::submit(std::span<const std::uint8_t> packet, std::int64_t now_ns) noexcept {
  // every packet draws the same number of decisions, so a packet's fate depends on its index in the stream
  const double u_burst = uniform(rng_), u_drop = uniform(rng_), u_jitter = uniform(rng_), u_dup = uniform(rng_),
               u_reorder = uniform(rng_), u_corrupt = uniform(rng_);
  if (down(now_ns)) {
    ++counters_.outage_dropped;
    return;
  }
  if (burst_left_ > 0) {
    --burst_left_;
    ++counters_.burst_dropped;
    return;
  }
  if (spec_.burst > 0.0 && spec_.burst_length > 0 && u_burst < spec_.burst) {
    burst_left_ = spec_.burst_length - 1;
    ++counters_.burst_dropped;
    return;
  }
  if (u_drop < spec_.drop) {
    ++counters_.dropped;
    return;
  }
  std::int64_t release = now_ns;
  if (spec_.delay > 0.0 || spec_.jitter > 0.0) {
    release += to_ns(spec_.delay + u_jitter * spec_.jitter);
    ++counters_.delayed;
  }
  const bool corrupt = u_corrupt < spec_.corrupt;
  const bool hold = held_ < 0 && u_reorder < spec_.reorder;  // one packet held back at a time
  const bool twice = !hold && u_dup < spec_.duplicate;
  if (!enqueue(packet, hold ? std::numeric_limits<std::int64_t>::max() : release, corrupt)) {
    ++counters_.dropped;
    return;
  }
  if (corrupt) ++counters_.corrupted;
  if (hold) {
    // the slot just taken (the newest order) waits for the next packet that goes out
    for (std::size_t k = 0; k < slots_.size(); ++k)
      if (slots_[k].used && slots_[k].order == order_ - 1) held_ = static_cast<int>(k);
    ++counters_.reordered;
    return;
  }
  if (twice) {
    if (enqueue(packet, release, false)) ++counters_.duplicated;
    else ++counters_.dropped;
  }
  if (held_ >= 0) {
    // the held packet goes right after this one
    Slot& h = slots_[static_cast<std::size_t>(held_)];
    h.release_ns = release;
    h.order = order_++;
    held_ = -1;
  }
}

int LinkFaults::next_due(std::int64_t now_ns) noexcept {
  int best = -1;
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const Slot& s = slots_[k];
    if (!s.used || s.release_ns > now_ns) continue;
    if (best < 0) {
      best = static_cast<int>(k);
      continue;
    }
    const Slot& b = slots_[static_cast<std::size_t>(best)];
    if (s.release_ns < b.release_ns || (s.release_ns == b.release_ns && s.order < b.order)) best = static_cast<int>(k);
  }
  return best;
}

// ---- SensorFaults ----------------------------------------------------------------------------------------

SensorFaults::SensorFaults(const FaultSpec& spec, const RigLayout& layout, double film_counts_per_unit)
    : spec_(spec), film_counts_per_unit_(film_counts_per_unit), frozen_(make_sensor_frame(layout)) {}

namespace {
template <class V>
void copy_into(const V& from, V& to) {
  std::copy_n(from.begin(), std::min(from.size(), to.size()), to.begin());
}
}  // namespace

void SensorFaults::apply(double t, SensorFrame& f) noexcept {
  if (spec_.stuck_at >= 0.0 && t >= spec_.stuck_at && t < spec_.stuck_at + spec_.stuck_for) {
    if (!have_frozen_) {
      copy_into(f.y, frozen_.y);
      copy_into(f.y_rate, frozen_.y_rate);
      frozen_.kappa_m = f.kappa_m;
      frozen_.kappa_m_rate = f.kappa_m_rate;
      copy_into(f.film_counts, frozen_.film_counts);
      have_frozen_ = true;
    } else {
      copy_into(frozen_.y, f.y);
      copy_into(frozen_.y_rate, f.y_rate);
      f.kappa_m = frozen_.kappa_m;
      f.kappa_m_rate = frozen_.kappa_m_rate;
      copy_into(frozen_.film_counts, f.film_counts);
    }
    ++counters_.stuck_frames;
  }
  if (spec_.spike_at >= 0.0 && !spiked_ && t >= spec_.spike_at) {
    for (double& y : f.y) y += spec_.spike;
    for (double& k : f.kappa_m) k += spec_.spike;
    const double dc = std::round(spec_.spike * film_counts_per_unit_);
    for (std::int32_t& c : f.film_counts) {
      const double v = std::clamp(static_cast<double>(c) + dc, static_cast<double>(std::numeric_limits<std::int32_t>::min()),
                                  static_cast<double>(std::numeric_limits<std::int32_t>::max()));
      c = static_cast<std::int32_t>(v);
    }
    spiked_ = true;
    ++counters_.spikes;
  }
}

}  // namespace tentacle::rig
