// Thick-film curvature sensor: law, bridge, ADC, calibration; and where it sits on the chain.
#include <gtest/gtest.h>

#include <cmath>

#include "tentacle/plant/chain/chain_step.hpp"

using namespace tentacle;

TEST(ThickFilm, ResistanceFallsWithCurvatureAndTheBridgeIsBalancedStraight) {
  const ChainThickFilmSpec f;
  EXPECT_DOUBLE_EQ(film_resistance(f, 0.0), f.r0);
  EXPECT_LT(film_resistance(f, 2.0), film_resistance(f, 1.0));
  EXPECT_GT(film_resistance(f, -1.0), f.r0);
  EXPECT_DOUBLE_EQ(film_bridge_voltage(f, f.r0), 0.0);
  EXPECT_EQ(read_thick_film(f, 0.0).counts, 0);
  // Quarter bridge with three R0 arms: V = V_ex (R / (R + R0) - 1/2).
  EXPECT_NEAR(film_bridge_voltage(f, 3.0 * f.r0), f.excitation * (0.75 - 0.5), 1e-15);
}

TEST(ThickFilm, CalibrationReturnsCurvatureWithinHalfAnAdcStep) {
  const ChainThickFilmSpec f;
  const double lsb = 2.0 * f.adc_range / std::pow(2.0, f.adc_bits);
  for (double kappa = -10.0; kappa <= 10.0; kappa += 0.0137) {
    const ThickFilmReading r = read_thick_film(f, kappa);
    ASSERT_FALSE(r.saturated) << kappa;
    // Half a step of the amplified voltage in curvature units: dV/dkappa = -(V_ex beta / 4) sech^2(beta kappa / 2).
    const double sech = 1.0 / std::cosh(f.beta * kappa / 2);
    const double step = lsb / (f.gain * f.excitation * f.beta / 4 * sech * sech);
    EXPECT_LE(std::abs(r.measured - kappa), 0.5 * step * 1.001) << kappa;
  }
}

TEST(ThickFilm, SaturatesOutsideTheAdcRange) {
  ChainThickFilmSpec f;
  f.gain = 100.0;
  const ThickFilmReading r = read_thick_film(f, 5.0);
  EXPECT_TRUE(r.saturated);
  EXPECT_EQ(r.counts, -(1L << (f.adc_bits - 1)));
}

TEST(ThickFilm, ReadsTheJointUnderTheUpperElementOfEachSegment) {
  ChainSpec s;
  s.actuator = ChainActuator::kTipCouple;
  ChainGeometry g;
  const ChainModel m = compile_chain(s, g);
  ChainData d = make_chain_data(m);
  // The segment-1 film spans mid vertebra 10 to mid vertebra 11: it sees joint 11 only.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.n_dof);
  q(11) = 0.05;
  q(10) = 0.3;  // outside the film span
  q(23) = -0.02;  // segment 2's film: joint 23
  chain_set_state(m, d, q, Eigen::VectorXd::Zero(m.n_dof));
  EXPECT_NEAR(d.films[0].curvature, 0.05 / m.spacing, 1e-12);
  EXPECT_NEAR(d.films[1].curvature, -0.02 / m.spacing, 1e-12);
  EXPECT_NEAR(d.films[0].measured, 0.05 / m.spacing, 1e-3);
}
