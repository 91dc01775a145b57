#pragma once
/// \file scenario_yaml.hpp
/// Scenario files: YAML text <-> ScenarioSpec (tentacle_io; the only place that knows YAML).
///
/// **Keys.** A scenario file is a map whose keys are the field names of scenario_spec.hpp, exactly
/// as declared (snake case, case-sensitive: `plant.theta.EI`, `plant.q.I_rho`, `integrator.dt`,
/// `sensors.angle_network.sampling.noise_std`, `controller.kappa_tip`, `output.sample_every`).
/// The field list is spec_fields.hpp. Every key is optional: reading starts from the struct
/// defaults and overwrites only what the file gives.
///
/// **Values.**
/// - numbers: YAML decimal numbers (`1.0e-3`, `-5.38`, `96`), plain (a quoted `"1.5"` is a string and
///   is rejected); integers where the field is an int; `seed` and `limits.*` unsigned integers.
///   `.nan`, `.inf` and `-.inf` are rejected ("must be finite").
/// - strings: valid UTF-8 (validate() checks it). Enum names may be quoted (`gravity: "off"`).
/// - enums: lower snake case strings, see enum_names.hpp (`plant.base: clamped`).
/// - `Channels` ([0] theta, [1] q): a 2-list `[theta, q]`, or one number for both channels.
/// - lists of numbers: YAML sequences (`segments: [0.5, 1.0]`).
/// - `phases`: a list of maps {name, duration, locked, torque, controller}. A phase's `controller`
///   map is merged key by key (nested maps such as `target` too) over the scenario-level
///   `controller` map, and PhaseSpec::controller holds the merged result. Without a `phases` key
///   the run has one phase named "main" (duration 4 s, the scenario-level controller).
///
/// **Overrides** (`--set` on the command line): strings `path=value`, applied to the YAML tree
/// before it is read, in the order given. `path` is dotted keys with 0-based list indices
/// (`plant.theta.EI`, `phases[1].duration`); `value` is parsed as YAML (`0.2`, `[25, 15]`,
/// `{kind: step, at: 1}`). A valid key absent from the file is created; `phases[i]` must exist
/// (without a `phases` key the implicit phase "main" is phases[0]).
///
/// **Parsing cannot hang.** The documents are counted on yaml-cpp's event parser, stopping at a token
/// no rule consumes (yaml-cpp 0.7 would loop on it in LoadAll), then the first document is built by
/// a single-document load. A phase's controller is merged over the scenario's on the schema keys
/// only, sharing nodes (never expanding aliases): linear in the input.
///
/// **Diagnostics.** Every problem is reported, none stops the reading:
/// - `plant.theta.EII: unknown key (did you mean 'EI'?)` (nearest known key by edit distance);
/// - `plant.nodes = abc: must be an integer` and the like for every type;
/// - `plant.base = fixed: must be one of clamped, neumann`;
/// - `plant.theta.EI = .nan: must be finite`;
/// - `yaml: syntax error at line 3, column 7: ...` (1-based line and column);
/// - override problems are named `--set <path>` (`--set plant.theta.EII: unknown key (...)`).
/// A field whose value is rejected keeps its default. The result is not validated: call
/// validate() (scenario/validate.hpp) on it for the semantic rules.

#include <string>
#include <vector>

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle {

/// Reads YAML text (with `overrides` applied first) into a spec; problems go to `diags`.
ScenarioSpec parse_scenario(const std::string& yaml_text, const std::vector<std::string>& overrides,
                            Diagnostics& diags);

/// Reads the file at `path` and parses it as parse_scenario() does. An unreadable file gives
/// `<path>: cannot read the scenario file` and the default spec.
ScenarioSpec load_scenario_file(const std::string& path, const std::vector<std::string>& overrides,
                                Diagnostics& diags);

/// The fully resolved scenario as YAML: every field with its value (defaults included), every phase
/// with its full merged controller, numbers in shortest round-trip form (format_number), so that
/// parse_scenario(to_yaml(s)) == s exactly for any spec with finite numbers. Block style for maps,
/// flow style for lists; strings double-quoted. Other YAML readers read it back the same (PyYAML,
/// YAML 1.1, is tested): reals always carry a '.' and a signed exponent (`4.0e-04`, `96.0`), and enum
/// names that YAML 1.1 takes as bools or null (`off`, `on`, `yes`, `no`, ...) are quoted (`"off"`).
std::string to_yaml(const ScenarioSpec& spec);

/// The embedded default scenario: the text of scenarios/paper/seq1.yaml (Problem A, Sequence 1).
const std::string& default_scenario_yaml();

}  // namespace tentacle
