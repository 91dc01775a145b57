// Thick-film curvature sensor: resistance law, quarter bridge, ADC, calibration (thick_film.hpp).
#include "tentacle/plant/chain/thick_film.hpp"

#include <algorithm>
#include <cmath>

namespace tentacle {
namespace {
double lsb(const ChainThickFilmSpec& f) { return 2.0 * f.adc_range / std::ldexp(1.0, f.adc_bits); }
}  // namespace

double film_resistance(const ChainThickFilmSpec& f, double kappa) { return f.r0 * std::exp(-f.beta * kappa); }

double film_bridge_voltage(const ChainThickFilmSpec& f, double resistance) {
  return f.excitation * (resistance / (resistance + f.r0) - 0.5);
}

long film_adc_counts(const ChainThickFilmSpec& f, double bridge_voltage, bool* saturated) {
  const double lo = -std::ldexp(1.0, f.adc_bits - 1), hi = std::ldexp(1.0, f.adc_bits - 1) - 1.0;
  const double raw = std::round(f.gain * bridge_voltage / lsb(f));
  if (saturated != nullptr) *saturated = raw < lo || raw > hi;
  return static_cast<long>(std::clamp(raw, lo, hi));
}

double film_curvature_from_counts(const ChainThickFilmSpec& f, long counts) {
  // V = counts LSB / G;  V = -(V_ex / 2) tanh(beta kappa / 2)  =>  kappa = (2 / beta) atanh(-2 V / V_ex).
  if (counts == 0) return 0.0;  // +0, not the -0 that -2 v / V_ex gives
  const double v = static_cast<double>(counts) * lsb(f) / f.gain;
  const double x = std::clamp(-2.0 * v / f.excitation, -1.0 + 1e-15, 1.0 - 1e-15);
  return 2.0 / f.beta * std::atanh(x);
}

ThickFilmReading read_thick_film(const ChainThickFilmSpec& f, double kappa) {
  ThickFilmReading r;
  r.curvature = kappa;
  r.resistance = film_resistance(f, kappa);
  r.bridge_voltage = film_bridge_voltage(f, r.resistance);
  r.counts = film_adc_counts(f, r.bridge_voltage, &r.saturated);
  r.measured = film_curvature_from_counts(f, r.counts);
  return r;
}

}  // namespace tentacle
