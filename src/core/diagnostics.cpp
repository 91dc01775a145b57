#include "tentacle/core/diagnostics.hpp"

#include <charconv>
#include <cmath>

namespace tentacle {

std::string Diagnostic::to_string() const {
  if (value.empty()) return field + ": " + rule;
  return field + " = " + value + ": " + rule;
}

void Diagnostics::add(std::string field, std::string value, std::string rule) {
  items_.push_back({std::move(field), std::move(value), std::move(rule)});
}

void Diagnostics::add_warning(std::string field, std::string value, std::string rule) {
  warnings_.push_back({std::move(field), std::move(value), std::move(rule)});
}

void Diagnostics::append(const Diagnostics& other) {
  items_.insert(items_.end(), other.items_.begin(), other.items_.end());
  warnings_.insert(warnings_.end(), other.warnings_.begin(), other.warnings_.end());
}

std::string Diagnostics::to_string() const {
  std::string out;
  for (const auto& d : items_) out += d.to_string() + "\n";
  return out;
}

std::string Diagnostics::warnings_to_string() const {
  std::string out;
  for (const auto& d : warnings_) out += "warning: " + d.to_string() + "\n";
  return out;
}

InputError::InputError(Diagnostics d)
    : std::runtime_error("invalid input:\n" + d.to_string()), diagnostics_(std::move(d)) {}

std::string format_number(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

}  // namespace tentacle
