#include "checks.hpp"

#include <cmath>
#include <regex>
#include <set>
#include <tuple>

#include "tentacle/scenario/spec_fields.hpp"

namespace tentacle::checks {

namespace {
template <class T, class F>
std::string join(const std::vector<T>& v, F text) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) out += ", ";
    out += text(v[i]);
  }
  return out + "]";
}
}  // namespace

std::string list_text(const std::vector<double>& v) { return join(v, [](double x) { return format_number(x); }); }
std::string list_text(const std::vector<int>& v) { return join(v, [](int x) { return std::to_string(x); }); }

bool positive(Diagnostics& d, const std::string& field, double x) {
  if (!std::isfinite(x)) return false;
  if (x > 0) return true;
  d.add(field, format_number(x), "must be > 0");
  return false;
}

bool non_negative(Diagnostics& d, const std::string& field, double x) {
  if (!std::isfinite(x)) return false;
  if (x >= 0) return true;
  d.add(field, format_number(x), "must be >= 0");
  return false;
}

bool is_multiple(double x, double dt, int min_k) {
  const double k = x / dt;
  const double r = std::round(k);
  return std::isfinite(k) && r >= min_k && std::abs(k - r) <= 1e-9 * std::max(1.0, std::abs(k));
}

bool multiple_of_dt(Diagnostics& d, const std::string& field, double x, double dt, bool dt_ok, int min_k) {
  if (!dt_ok || !std::isfinite(x)) return false;
  if (is_multiple(x, dt, min_k)) return true;
  d.add(field, format_number(x), "must be " + std::string(min_k > 0 ? "a positive" : "an") +
                                     " integer multiple of integrator.dt = " + format_number(dt));
  return false;
}

bool increasing(Diagnostics& d, const std::string& field, const std::vector<double>& v) {
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (std::isfinite(v[i]) && std::isfinite(v[i - 1]) && !(v[i] > v[i - 1])) {
      d.add(field, list_text(v), "must be strictly increasing");
      return false;
    }
  }
  return true;
}

bool valid_utf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t len = 0;
    unsigned long cp = 0;
    if (c < 0x80) len = 1, cp = c;
    else if ((c & 0xE0) == 0xC0) len = 2, cp = c & 0x1F;
    else if ((c & 0xF0) == 0xE0) len = 3, cp = c & 0x0F;
    else if ((c & 0xF8) == 0xF0) len = 4, cp = c & 0x07;
    else return false;
    if (i + len > s.size()) return false;
    for (std::size_t k = 1; k < len; ++k) {
      const auto cc = static_cast<unsigned char>(s[i + k]);
      if ((cc & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (cc & 0x3F);
    }
    static constexpr unsigned long min_of_len[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < min_of_len[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;  // overlong, surrogate
    i += len;
  }
  return true;
}

std::string escaped_text(std::string_view s) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c < 0x7F) {
      out += ch;
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
    if (out.size() > 120) return out + "...";
  }
  return out;
}

namespace {

// Visitor of spec_fields.hpp: reports every non-finite or out-of-range double and every string that
// is not UTF-8, under its file path.
class FiniteSweep {
 public:
  FiniteSweep(Diagnostics& d, std::string prefix) : d_(d), prefix_(std::move(prefix)) {}
  void value(std::string_view key, double x) { check(path(key), x); }
  void value(std::string_view key, const Channels& x) { each(key, x); }
  void value(std::string_view key, const std::vector<double>& x) { each(key, x); }
  void value(std::string_view key, const std::string& x) {
    if (!valid_utf8(x)) d_.add(path(key), escaped_text(x), "must be valid UTF-8 text");
  }
  template <class T>
  void value(std::string_view, const T&) {}  // ints, enums, bools: nothing to check
  template <class S>
  void section(std::string_view key, const S& sub) {
    FiniteSweep child(d_, path(key));
    describe(child, sub);
  }
  template <class S>
  void list(std::string_view key, const std::vector<S>& items) {
    for (std::size_t i = 0; i < items.size(); ++i) {
      FiniteSweep child(d_, indexed(key, i));
      describe(child, items[i]);
    }
  }

 private:
  std::string path(std::string_view key) const {
    return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
  }
  std::string indexed(std::string_view key, std::size_t i) const { return path(key) + "[" + std::to_string(i) + "]"; }
  template <class C>
  void each(std::string_view key, const C& values) {
    for (std::size_t i = 0; i < values.size(); ++i) check(indexed(key, i), values[i]);
  }
  void check(const std::string& field, double x) {
    if (!std::isfinite(x))
      d_.add(field, format_number(x), "must be finite");
    else if (x != 0 && !(std::abs(x) >= kMinMagnitude && std::abs(x) <= kMaxMagnitude))
      d_.add(field, format_number(x),
             "must be 0 or of magnitude in [1e-30, 1e+30] (beyond, the model's products of such numbers "
             "overflow or underflow)");
  }
  Diagnostics& d_;
  std::string prefix_;
};

}  // namespace

void finite_sweep(Diagnostics& d, const ScenarioSpec& spec) {
  FiniteSweep sweep(d, "");
  describe(sweep, spec);
}

Diagnostics drop_inherited(const Diagnostics& d) {
  static const std::regex phase_controller(R"(^phases\[\d+\]\.(controller\..*)$)");
  std::set<std::tuple<std::string, std::string, std::string>> top;
  for (const auto& item : d.items()) top.emplace(item.field, item.value, item.rule);
  Diagnostics out;
  for (const auto& item : d.items()) {
    std::smatch m;
    if (std::regex_match(item.field, m, phase_controller) && top.count({m[1].str(), item.value, item.rule})) continue;
    out.add(item.field, item.value, item.rule);
  }
  for (const auto& w : d.warnings()) out.add_warning(w.field, w.value, w.rule);  // warnings kept as they are
  return out;
}

}  // namespace tentacle::checks
