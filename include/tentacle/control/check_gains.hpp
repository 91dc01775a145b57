#pragma once
/// \file check_gains.hpp
/// `tentacle check-gains`: the gain certificates (gain_certificate.hpp) of every controlled phase and
/// channel of a scenario, plus an optional gain synthesis (gain_synthesis.hpp).
///
/// Mapping from a ScenarioSpec to certificate inputs (one CertificateTarget per phase and channel):
///   - phases whose controller.kind is kTheorem1 or kTheorem2 (phases with kNone are skipped, with a
///     note). A scenario without phases is read as one phase with the scenario-level controller.
///   - channels: theta always; q too when plant.dimension == 3.
///   - I_rho, EI, b, c from plant.theta / plant.q; sigma_C = plant.c_sign.
///   - Lambda = pi^2 / w^2 with w = sensors.angle_network.width (spec §4.1; 684 at w = 0.12012 m).
///     Used by Theorem 1 only; it does not depend on locking.
///   - k1, k2 = controller.k1[ch], controller.k2[ch]; M = controller.M (the phase's merged controller).
///   - l (Theorem 2 only) = the length of the moving part: the summed length of the segments NOT listed
///     in phases[i].locked (segments [s_{k-1}, s_k], s_0 = 0, from plant.segments; plant.length when
///     plant.segments is empty). For the experiment's Step 2 (segment 1 of [0, 0.5, 1] locked) this is
///     0.5 m: the reduced model (3.47) is written from the clamped end of the moving part, where
///     kappa = 0 is assumed (3.43), to the tip sensor. A phase with every segment locked is skipped.
///
/// Exit status rule (io/certificate_report.hpp): 0 iff the CORRECTED conditions hold for every checked
/// phase and channel (vacuously 0 when nothing is checked); the printed variants and the synthesis are
/// informative only.

#include <optional>
#include <string>
#include <vector>

#include "tentacle/control/gain_certificate.hpp"
#include "tentacle/control/gain_synthesis.hpp"
#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle {

/// One (phase, channel) to certify.
struct CertificateTarget {
  std::size_t phase_index = 0;  ///< index into ScenarioSpec::phases (0 for the implicit phase)
  std::string phase_name;       ///< phases[i].name, or "phase <i>" when empty
  int channel = 0;              ///< 0 theta, 1 q
  ControllerKind controller = ControllerKind::kTheorem1;  ///< kTheorem1 or kTheorem2
  CertificateChannel inputs;    ///< the certificate inputs (mapping above)
  double sensor_width = 0.0;    ///< w used for Lambda, m
};

/// The targets of `spec`, in phase then channel order. Appends to *notes (if given) one line per
/// skipped phase. Throws InputError listing every problem of the fields it reads, each with its
/// scenario path ("plant.theta.EI", "phases[1].controller.k2[0]", "sensors.angle_network.width").
std::vector<CertificateTarget> certificate_targets(const ScenarioSpec& spec, std::vector<std::string>* notes = nullptr);

/// The decay rate of the "smallest certified gains" suggested when a corrected certificate fails.
inline constexpr double kSuggestionGamma = 1.0e-3;  // 1/s

struct ChannelCheck {
  CertificateTarget target;
  CertificateReport printed;     ///< Theorem 1 or 2 as printed
  CertificateReport corrected;   ///< Theorem 1 or 2 corrected: decides the exit status
  ReducedPoles poles;            ///< reduced closed loop of the theorem's model
  std::optional<GainSynthesis> synthesis;   ///< present when a gamma was requested
  /// Present when `corrected` fails: the smallest gains (min k1 + k2) with gamma >= kSuggestionGamma
  /// at this plant and M, or the reason none exist.
  std::optional<GainSynthesis> suggestion;
};

struct CheckGainsResult {
  std::string scenario;                ///< ScenarioSpec::name
  std::optional<double> synth_gamma;   ///< the requested decay rate, 1/s
  AlphaGrid grid;                      ///< the alpha grid used by every scan
  std::vector<ChannelCheck> checks;
  std::vector<std::string> notes;      ///< skipped phases and other remarks
  /// True iff every check's corrected certificate holds (true when there are no checks).
  [[nodiscard]] bool corrected_hold() const;
};

/// Certifies every target of `spec`; with synth_gamma, also synthesises gains for that decay rate
/// (1/s, > 0, else std::invalid_argument). `suggest` false leaves ChannelCheck::suggestion empty (its synthesis is
/// most of the time a failing check takes: a sweep, which reads only the verdicts, skips it). Throws InputError
/// as certificate_targets().
CheckGainsResult check_gains(const ScenarioSpec& spec, std::optional<double> synth_gamma = std::nullopt,
                             bool suggest = true);

}  // namespace tentacle
