// Rise time, settling time and RMS error against signals whose answers are known by hand.

#include "core/response_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace nsq::core {
namespace {

struct Signal {
  std::vector<double> t, y;
};

// f sampled every dt from 0 to `end` inclusive.
Signal sample(const std::function<double(double)>& f, double end, double dt) {
  Signal s;
  const long n = std::lround(end / dt);
  for (long i = 0; i <= n; ++i) {
    s.t.push_back(i * dt);
    s.y.push_back(f(i * dt));
  }
  return s;
}

TEST(RiseTime, RampCrossesTenAndNinetyPercentAtTheirTimes) {
  // y = t / 2 reaches 0.1 at 0.2 s and 0.9 at 1.8 s (amplitude 1): 1.6 s, sampled coarsely so
  // that the interpolation matters.
  const Signal s = sample([](double t) { return 0.5 * t; }, 3.0, 0.3);
  const std::optional<double> rise = rise_time(s.t, s.y, 0.0, 1.0);
  ASSERT_TRUE(rise);
  EXPECT_NEAR(*rise, 1.6, 1e-12);
}

TEST(RiseTime, FirstOrderLagIsTauLnNine) {
  const double tau = 0.3, start = 0.5;
  const Signal s =
      sample([&](double t) { return t < start ? 0.0 : 0.04 * (1 - std::exp(-(t - start) / tau)); },
             4.0, 1e-3);
  const std::optional<double> rise = rise_time(s.t, s.y, start, 0.04);
  ASSERT_TRUE(rise);
  EXPECT_NEAR(*rise, tau * std::log(9.0), 1e-5);
}

TEST(RiseTime, NegativeStepRisesDownwards) {
  const double tau = 0.2;
  const Signal s = sample([&](double t) { return -0.05 * (1 - std::exp(-t / tau)); }, 3.0, 1e-3);
  const std::optional<double> rise = rise_time(s.t, s.y, 0.0, -0.05);
  ASSERT_TRUE(rise);
  EXPECT_NEAR(*rise, tau * std::log(9.0), 1e-5);
}

TEST(RiseTime, SamplesBeforeTheStartAreIgnored) {
  // A spike to the full amplitude before the step starts must not count as the rise.
  Signal s = sample([](double t) { return t < 1.0 ? 0.0 : (t - 1.0); }, 3.0, 0.01);
  s.y[10] = 1.0;  // t = 0.1
  const std::optional<double> rise = rise_time(s.t, s.y, 1.0, 1.0);
  ASSERT_TRUE(rise);
  EXPECT_NEAR(*rise, 0.8, 1e-9);
}

TEST(RiseTime, NullWhenNinetyPercentIsNeverReached) {
  const Signal s = sample([](double t) { return 0.85 * (1 - std::exp(-t)); }, 10.0, 0.01);
  EXPECT_FALSE(rise_time(s.t, s.y, 0.0, 1.0));
  EXPECT_FALSE(rise_time(s.t, s.y, 0.0, 0.0));
}

TEST(SettlingTime, FirstOrderLagIsTauLnFifty) {
  const double tau = 0.25, start = 0.5;
  const Signal s =
      sample([&](double t) { return t < start ? 0.0 : 0.04 * (1 - std::exp(-(t - start) / tau)); },
             4.0, 1e-3);
  const std::optional<double> settling = settling_time(s.t, s.y, start, 0.04);
  ASSERT_TRUE(settling);
  EXPECT_NEAR(*settling, tau * std::log(50.0), 1e-5);
}

TEST(SettlingTime, OvershootCountsUntilTheLastExitFromTheBand) {
  // Band ±0.02 around 1: the sample at t = 2 (1.1, 0.08 outside) is the last one outside; the
  // next (0.99) is inside, so the exit is interpolated at 2 + 0.08 / 0.09 s.
  const std::vector<double> t = {0, 1, 2, 3, 4, 5}, y = {0, 0.5, 1.1, 0.99, 1.0, 1.0};
  const std::optional<double> settling = settling_time(t, y, 0.0, 1.0);
  ASSERT_TRUE(settling);
  EXPECT_NEAR(*settling, 2.0 + 0.08 / 0.09, 1e-12);
}

TEST(SettlingTime, NullWhileTheEndIsOutsideTheBand) {
  const std::vector<double> t = {0, 1, 2, 3}, y = {0, 0.9, 1.0, 0.97};
  EXPECT_FALSE(settling_time(t, y, 0.0, 1.0));
}

TEST(SettlingTime, ZeroWhenInsideTheBandFromTheStart) {
  const std::vector<double> t = {0, 1, 2, 3}, y = {0, 1.0, 1.01, 0.99};
  const std::optional<double> settling = settling_time(t, y, 1.0, 1.0);
  ASSERT_TRUE(settling);
  EXPECT_EQ(*settling, 0.0);
}

TEST(RmsError, SineOverWholePeriodsIsAmplitudeOverRootTwo) {
  const Signal s = sample([](double t) { return 0.01 * std::sin(2 * M_PI * t / 2.0); }, 6.0, 1e-3);
  const std::optional<double> rms = rms_error(s.t, s.y, 2.0, 6.0);
  ASSERT_TRUE(rms);
  EXPECT_NEAR(*rms, 0.01 / std::sqrt(2.0), 1e-6);
}

TEST(RmsError, OnlyTheWindowCounts) {
  const std::vector<double> t = {0, 1, 2, 3}, e = {5, 3, -4, 100};
  const std::optional<double> rms = rms_error(t, e, 1.0, 2.0);
  ASSERT_TRUE(rms);
  EXPECT_NEAR(*rms, std::sqrt((9.0 + 16.0) / 2.0), 1e-12);
  EXPECT_FALSE(rms_error(t, e, 3.5, 4.0));
}

}  // namespace
}  // namespace nsq::core
