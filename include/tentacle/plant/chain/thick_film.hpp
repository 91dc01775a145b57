#pragma once
/// \file thick_film.hpp
/// The polymer thick-film curvature sensor of the paper's Section 6: "placed on the upper element of
/// each segment ... measures the curvature variable kappa_theta in the theta-plane. The sensor
/// exhibits a decrease in resistance when an increase of the film curvature is used. A Wheatstone
/// bridge system is used to measure the variation of the resistance."
///
/// Chain of the measurement (parameters in ChainThickFilmSpec, defaults in chain_spec.hpp):
/// 1. Curvature of the film span. The film of segment k is glued to the middle of the segment's
///    upper (last) vertebra and, L_s lower along the backbone, to the vertebra there; it reads
///        kappa = (theta_upper - theta_lower) / L_s            [rad/m]
///    i.e. the theta rotation accumulated by the joints it spans over its length (spec §4.2's
///    kappa_m = (omega(l) - omega(l - L_s)) / L_s on the chain). Default L_s = d: one joint.
/// 2. Resistance, falling with curvature (exponential piezoresistive law, always positive):
///        R(kappa) = R0 exp(-beta kappa)                        [Ohm]
///    beta = gauge factor x film offset from the neutral axis (10 x 10 mm = 0.1 m by default: R drops
///    to 80 % at kappa = 2.25 rad/m and to 37 % at 10 rad/m).
/// 3. Quarter Wheatstone bridge with three R0 resistors, balanced at kappa = 0:
///        V = V_ex (R / (R + R0) - 1/2) = -(V_ex / 2) tanh(beta kappa / 2)     [V]
/// 4. Amplifier gain G and a bipolar ADC over [-V_ref, V_ref] with b bits, LSB = 2 V_ref / 2^b:
///        counts = clamp(round(G V / LSB), -2^(b-1), 2^(b-1) - 1)
/// Calibration (counts -> curvature) inverts 4-3-2 with the nominal parameters:
///        kappa = (2 / beta) atanh(-2 counts LSB / (G V_ex))
/// so it returns the film curvature to within half an ADC step (in curvature units) while the reading
/// is not saturated.

#include "tentacle/plant/chain_spec.hpp"

namespace tentacle {

struct ThickFilmReading {
  double curvature = 0.0;       ///< true film-span curvature kappa, rad/m
  double resistance = 0.0;      ///< R, Ohm
  double bridge_voltage = 0.0;  ///< V (before the amplifier), V
  long counts = 0;              ///< ADC output
  bool saturated = false;       ///< the ADC clipped
  double measured = 0.0;        ///< calibrated curvature from counts, rad/m
};

/// R(kappa) = R0 exp(-beta kappa), Ohm.
double film_resistance(const ChainThickFilmSpec& film, double kappa);
/// Quarter-bridge output V_ex (R / (R + R0) - 1/2), V.
double film_bridge_voltage(const ChainThickFilmSpec& film, double resistance);
/// ADC counts of the amplified voltage, clamped to the converter range; sets *saturated if given.
long film_adc_counts(const ChainThickFilmSpec& film, double bridge_voltage, bool* saturated = nullptr);
/// The calibration: curvature from counts, rad/m.
double film_curvature_from_counts(const ChainThickFilmSpec& film, long counts);
/// The whole chain 2-4 plus calibration for a film-span curvature kappa.
ThickFilmReading read_thick_film(const ChainThickFilmSpec& film, double kappa);

}  // namespace tentacle
