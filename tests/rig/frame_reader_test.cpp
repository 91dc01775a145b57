// The runtime's readings from sensor frames (rig/frame_mapping.hpp): the films calibrated from their counts, and the
// film rate estimate over the real interval when frames were lost.
#include <gtest/gtest.h>

#include "sim/sim_test_util.hpp"
#include "tentacle/plant/chain/thick_film.hpp"
#include "tentacle/rig/frame_mapping.hpp"

namespace tentacle::rig {
namespace {

TEST(FrameReader, AFilmRateAfterALostFrameIsTakenOverTheRealInterval) {
  // the experiment's films sampled every step (1 ms), unfiltered: the rate is the difference over the interval
  const Model m = compile(testing::load_repo_scenario("scenarios/paper/experiment.yaml", {"sensors.film.rate_filter=0"}));
  FrameReader reader(m);
  SensorFrame f = make_sensor_frame(rig_layout(m));
  const double dt = m.spec.integrator.dt, slope = 50.0;  // rad/m per s: a film bending steadily
  const auto frame_at = [&](std::int64_t step) {
    for (auto& c : f.film_counts) c = film_counts_of(m.chain.spec.film, slope * static_cast<double>(step) * dt);
    return reader.read(f, static_cast<double>(step) * dt, step).film_kappa_rate[0];
  };
  frame_at(0);
  frame_at(1);
  const double one = frame_at(2);  // one period
  EXPECT_NEAR(one, slope, 0.02 * slope);
  const double after_gap = frame_at(5);  // frames 3 and 4 lost: three periods
  EXPECT_NEAR(after_gap, slope, 0.02 * slope);  // not 3 x slope
  EXPECT_NEAR(frame_at(6), slope, 0.02 * slope);
}

TEST(FrameReader, TheFilmsAreCalibratedFromTheirCounts) {
  const Model m = compile(testing::load_repo_scenario("scenarios/paper/experiment.yaml"));
  FrameReader reader(m);
  SensorFrame f = make_sensor_frame(rig_layout(m));
  f.film_counts = {1234, -4321};
  const Readings& r = reader.read(f, 0.0, 0);
  EXPECT_EQ(r.film_kappa[0], film_curvature_from_counts(m.chain.spec.film, 1234));
  EXPECT_EQ(r.film_kappa[1], film_curvature_from_counts(m.chain.spec.film, -4321));
  EXPECT_EQ(film_counts_of(m.chain.spec.film, r.film_kappa[0]), 1234);  // the counts the reading came from
}

}  // namespace
}  // namespace tentacle::rig
