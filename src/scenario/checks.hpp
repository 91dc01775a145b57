#pragma once
// Small rule helpers for validate(): each adds "field = value: rule" on failure and returns whether
// the value passed. Non-finite values are skipped (false, nothing added): the finiteness sweep
// reports them once.

#include <string>
#include <string_view>
#include <vector>

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle::checks {

std::string list_text(const std::vector<double>& v);  // "[0, 0.5, 1]"
std::string list_text(const std::vector<int>& v);

bool positive(Diagnostics& d, const std::string& field, double x);      // x > 0
bool non_negative(Diagnostics& d, const std::string& field, double x);  // x >= 0
// x = k * dt for an integer k >= min_k, within a relative 1e-9.
bool is_multiple(double x, double dt, int min_k);
// Reports unless x is k * dt for an integer k >= min_k (relative tolerance 1e-9); `dt_ok` false skips the check.
bool multiple_of_dt(Diagnostics& d, const std::string& field, double x, double dt, bool dt_ok, int min_k);
// Strictly increasing (reported once, on the whole list).
bool increasing(Diagnostics& d, const std::string& field, const std::vector<double>& v);

// Magnitude bounds of every real number of a spec (other than 0): beyond them products of a few
// inputs (pi^2 / width^2, EI / h^2, a vector's squared norm) overflow or underflow.
inline constexpr double kMinMagnitude = 1e-30;
inline constexpr double kMaxMagnitude = 1e30;

// Whether s is well-formed UTF-8 (no overlong forms, surrogates or code points above U+10FFFF).
bool valid_utf8(std::string_view s);
// s for a message: printable ASCII kept, every other byte as \xHH; cut after 120 characters.
std::string escaped_text(std::string_view s);

// For every real number of the spec (all fields, via spec_fields.hpp): "must be finite", and 0 or a
// magnitude in [kMinMagnitude, kMaxMagnitude]; every string: valid UTF-8.
void finite_sweep(Diagnostics& d, const ScenarioSpec& spec);

// Drops a `phases[i].controller.X` problem when `controller.X` has the same value and rule
// (the phase only inherits it).
Diagnostics drop_inherited(const Diagnostics& d);

}  // namespace tentacle::checks
