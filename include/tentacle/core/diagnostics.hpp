#pragma once
/// \file diagnostics.hpp
/// Input problems, collected all at once, in two tiers: errors (the input is invalid) and warnings (the
/// input is valid but likely not what was meant, e.g. a sampled loop that will not be stable).
///
/// Every problem names the field (a dotted path as in the scenario file, `plant.theta.EI`), the value
/// found (as text) and the rule it breaks, and prints as `plant.theta.EI = -0.1: must be > 0`.
/// Validation never throws; code that needs a valid input throws `InputError` carrying the list.
/// `ok()` means no errors: warnings never make an input invalid (the CLI prints them as `warning: ...` on
/// stderr and goes on, exit code 0).

#include <stdexcept>
#include <string>
#include <vector>

namespace tentacle {

struct Diagnostic {
  std::string field;  ///< dotted path, e.g. "phases[1].duration"
  std::string value;  ///< the offending value as text ("" when the field is missing)
  std::string rule;   ///< what it must satisfy, e.g. "must be > 0"
  /// "field = value: rule" (or "field: rule" when value is empty).
  [[nodiscard]] std::string to_string() const;
};

/// An ordered list of errors and one of warnings; no errors means valid.
class Diagnostics {
 public:
  void add(std::string field, std::string value, std::string rule);
  /// A warning: same shape as an error, does not make the input invalid.
  void add_warning(std::string field, std::string value, std::string rule);
  /// Appends both tiers of `other`.
  void append(const Diagnostics& other);
  [[nodiscard]] bool ok() const { return items_.empty(); }
  /// The errors.
  [[nodiscard]] const std::vector<Diagnostic>& items() const { return items_; }
  [[nodiscard]] const std::vector<Diagnostic>& warnings() const { return warnings_; }
  /// One error per line, in the order found (warnings not included).
  [[nodiscard]] std::string to_string() const;
  /// One warning per line, each as "warning: field = value: rule".
  [[nodiscard]] std::string warnings_to_string() const;

 private:
  std::vector<Diagnostic> items_;
  std::vector<Diagnostic> warnings_;
};

/// Thrown by functions that need valid input (compile(), load_scenario()) when it is not.
class InputError : public std::runtime_error {
 public:
  explicit InputError(Diagnostics d);
  [[nodiscard]] const Diagnostics& diagnostics() const { return diagnostics_; }

 private:
  Diagnostics diagnostics_;
};

/// Formats a double the way diagnostics and resolved files show it: shortest round-trip form.
std::string format_number(double x);

}  // namespace tentacle
