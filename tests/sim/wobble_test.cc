// Tests sim/wobble: the oscillator (W1) against its closed forms (W4)-(W5), the drive (W2)
// against the mount's own geometry (sim/planar_mount.h (M1)), (W3), the validation and the
// reach check.
#include "sim/wobble.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "sim/ode.h"
#include "sim/planar_mount.h"

namespace jcsweep::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// (W1) integrated alone from y0 under drive(t) at the times t; one WobbleState per time.
template <typename Drive>
std::vector<WobbleState> Integrate(const WobbleModel& model, const std::vector<double>& y0,
                                   const std::vector<double>& t, Drive drive) {
  std::vector<WobbleState> out(t.size());
  out[0] = WobbleAt(model, y0.data(), drive(t[0]));
  IntegrateOde(
      "wobble", "WobbleTest", y0, t, IntegratorOptions{},
      [&](double time, const double* y, double* rate) { WobbleRates(model, y, drive(time), rate); },
      [&](std::size_t i, const double* y) { out[i] = WobbleAt(model, y, drive(t[i])); });
  return out;
}

std::vector<double> Grid(double end_s, double step_s) {
  std::vector<double> t;
  for (int i = 0; i * step_s <= end_s + 1e-12; ++i) t.push_back(i * step_s);
  return t;
}

// The maxima of a sampled x(t), located where x' turns from + to -, refined by one Newton step
// on x' with x'' and evaluated by the Taylor polynomial in x, x', x'' (all three exact states).
struct Peak {
  double t;
  double x;
};
std::vector<Peak> Maxima(const std::vector<double>& t, const std::vector<StaSample>& x) {
  std::vector<Peak> peaks;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(x[i - 1].rate > 0.0 && x[i].rate <= 0.0)) continue;
    const StaSample& s = x[i];
    const double d = -s.rate / s.accel;
    peaks.push_back({t[i] + d, s.value + s.rate * d + 0.5 * s.accel * d * d});
  }
  return peaks;
}

// Free response from x = x0, x' = 0: the damped period and the logarithmic decrement (W4), and
// the closed form x0 e^(-zeta w t) (cos w_d t + zeta w / w_d sin w_d t) at every sample.
TEST(WobbleTest, FreeResponseHasTheDampedPeriodAndLogarithmicDecrement) {
  for (const WobbleAxis axis : {WobbleAxis{3.0, 0.2, 1.0}, WobbleAxis{5.0, 0.05, 0.4}}) {
    WobbleModel model;
    model.tangential = axis;  // the second pair of states
    const double x0 = 0.01;
    const std::vector<double> t = Grid(1.5, 1e-4);
    const std::vector<WobbleState> states =
        Integrate(model, {0.0, 0.0, x0, 0.0}, t, [](double) { return WobbleDrive{}; });
    const double w = 2.0 * kPi * axis.frequency_hz, zeta = axis.damping_ratio;
    const double w_d = w * std::sqrt(1.0 - zeta * zeta);
    std::vector<StaSample> x;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double closed = x0 * std::exp(-zeta * w * t[i]) *
                            (std::cos(w_d * t[i]) + zeta * w / w_d * std::sin(w_d * t[i]));
      EXPECT_NEAR(states[i].tangential.value, closed, 1e-11) << "t = " << t[i];
      EXPECT_EQ(states[i].radial.value, 0.0);  // inactive: stays at rest
      x.push_back(states[i].tangential);
    }
    const std::vector<Peak> peaks = Maxima(t, x);
    ASSERT_GE(peaks.size(), 3u) << axis.frequency_hz;
    const double period = 2.0 * kPi / w_d;                                     // (W4)
    const double decrement = 2.0 * kPi * zeta / std::sqrt(1.0 - zeta * zeta);  // (W4)
    for (std::size_t k = 1; k < peaks.size(); ++k) {
      // The Newton step's error, about w (0.1 ms)^2 / 2 < 2e-7 s per peak.
      EXPECT_NEAR(peaks[k].t - peaks[k - 1].t, period, 1e-6) << "peak " << k;
      EXPECT_NEAR(std::log(peaks[k - 1].x / peaks[k].x), decrement, 1e-6) << "peak " << k;
    }
  }
}

// Under a_dir = A cos(W t), after the start-up has died away (e^(-zeta w t) < 1e-15), the
// response's Fourier coefficients over whole drive periods give (W5)'s amplitude and phase.
TEST(WobbleTest, ForcedSteadyStateHasTheClosedFormAmplitudeAndPhase) {
  struct Case {
    WobbleAxis axis;
    double drive_hz;
  };
  for (const Case& c : {Case{{3.0, 0.2, 0.7}, 2.0}, Case{{2.0, 0.5, 1.0}, 3.0}}) {
    WobbleModel model;
    model.radial = c.axis;
    const double amplitude = 1.5;  // m/s^2
    const double big_w = 2.0 * kPi * c.drive_hz;
    const double settle = 36.0 / (c.axis.damping_ratio * 2.0 * kPi * c.axis.frequency_hz);
    const double periods = 4.0, step = 1.0 / (c.drive_hz * 400.0);
    std::vector<double> t = {0.0};
    for (int i = 0; i < 400 * periods; ++i) t.push_back(settle + i * step);
    const std::vector<WobbleState> states =
        Integrate(model, {0.0, 0.0, 0.0, 0.0}, t, [&](double time) {
          return WobbleDrive{amplitude * std::cos(big_w * time), 0.0};
        });
    // Rectangle rule over whole periods: exact for the sinusoid's coefficients.
    double a = 0.0, b = 0.0;
    for (std::size_t i = 1; i < t.size(); ++i) {
      a += states[i].radial.value * std::cos(big_w * t[i]);
      b += states[i].radial.value * std::sin(big_w * t[i]);
    }
    a *= 2.0 / static_cast<double>(t.size() - 1);
    b *= 2.0 / static_cast<double>(t.size() - 1);
    // x = -X cos(W t - phase) = -X cos(phase) cos(W t) - X sin(phase) sin(W t).
    const double w = 2.0 * kPi * c.axis.frequency_hz, zeta = c.axis.damping_ratio;
    const double d = std::hypot(w * w - big_w * big_w, 2.0 * zeta * w * big_w);  // (W5)
    const double expected_amplitude = c.axis.gain * amplitude / d;
    const double expected_phase = std::atan2(2.0 * zeta * w * big_w, w * w - big_w * big_w);
    EXPECT_NEAR(std::hypot(a, b), expected_amplitude, 1e-9 * expected_amplitude);
    EXPECT_NEAR(std::atan2(-b, -a), expected_phase, 1e-8);
    EXPECT_GT(expected_amplitude, 1e-3);  // a response the tolerance can tell apart
  }
}

// (W2)'s directions are the ones (M1) moves the IMU along: d(p - p_j)/ds and d(p - p_j)/dc,
// by differences of MountOnLink's offset, for either side and any link angle.
TEST(WobbleTest, DriveProjectsOnTheDirectionsTheMountMovesAlong) {
  const Eigen::Vector2d a(1.7, -2.9);
  for (const double side : {+1.0, -1.0}) {
    for (const double th : {0.0, 0.4, -2.3}) {
      auto offset = [&](double s, double c) {
        StaState sta;
        sta.spring.value = s;
        sta.across.value = c;
        return MountOnLink(side, 0.3, sta, th, 0.0, 0.0, kPi).offset;
      };
      const Eigen::Vector2d along = (offset(1e-3, 0.0) - offset(0.0, 0.0)) / 1e-3;
      const Eigen::Vector2d across = (offset(0.0, 1e-3) - offset(0.0, 0.0)) / 1e-3;
      const WobbleDrive drive = PlanarWobbleDrive(side, th, a);
      EXPECT_NEAR(drive.radial, a.dot(along), 1e-12) << side << " " << th;
      EXPECT_NEAR(drive.tangential, a.dot(across), 1e-12) << side << " " << th;
    }
  }
}

TEST(WobbleTest, AddsToTheSlidesAlongAndAcrossOnlyWhenActive) {
  StaState sta;
  sta.spring = {0.01, 0.02, 0.03};
  sta.across = {-0.01, -0.02, -0.03};
  sta.rotation = {0.1, 0.2, 0.3};
  const WobbleState x{{0.001, 0.002, 0.003}, {0.004, 0.005, 0.006}};
  WobbleModel model;
  model.radial = {3.0, 0.2, 1.0};
  const StaState moved = AddWobble(sta, x, model);
  EXPECT_DOUBLE_EQ(moved.spring.value, 0.011);
  EXPECT_DOUBLE_EQ(moved.spring.rate, 0.022);
  EXPECT_DOUBLE_EQ(moved.spring.accel, 0.033);
  EXPECT_EQ(moved.across.value, -0.01);  // tangential off: nothing added
  EXPECT_EQ(moved.rotation.accel, 0.3);
  model.tangential = {5.0, 0.0, 0.5};
  EXPECT_DOUBLE_EQ(AddWobble(sta, x, model).across.accel, -0.024);
  // (W1) on the state: x'' = -2 zeta w x' - w^2 x - G a.
  const double w = 2.0 * kPi * 3.0;
  EXPECT_DOUBLE_EQ(model.radial.Acceleration(0.01, -0.2, 4.0),
                   -2.0 * 0.2 * w * -0.2 - w * w * 0.01 - 4.0);
}

TEST(WobbleTest, ValidateNamesTheDirectionAndTheValue) {
  EXPECT_EQ(WobbleModel{}.Validate(), "");
  WobbleModel ok;
  ok.radial = {0.0, 0.3, 0.0};  // off: the frequency does not matter
  ok.tangential = {12.0, 0.0, 2.0};
  EXPECT_EQ(ok.Validate(), "");
  auto error = [](WobbleAxis radial, WobbleAxis tangential) {
    WobbleModel m;
    m.radial = radial;
    m.tangential = tangential;
    return m.Validate();
  };
  EXPECT_EQ(error({3.0, -0.1, 1.0}, {}), "radial wobble damping ratio must be >= 0, got -0.1");
  EXPECT_EQ(error({}, {3.0, 0.1, -1.0}), "tangential wobble gain must be >= 0, got -1");
  EXPECT_EQ(error({0.0, 0.2, 1.0}, {}),
            "radial wobble frequency must be > 0 Hz with a non-zero gain (1), got 0 Hz");
  EXPECT_NE(error({}, {std::nan(""), 0.1, 1.0}).find("tangential wobble needs a finite frequency"),
            std::string::npos);
  EXPECT_NE(error({3.0, INFINITY, 1.0}, {}).find("radial wobble needs a finite"),
            std::string::npos);
}

TEST(WobbleTest, ReachCheckNamesTheRadialParameters) {
  WobbleModel model;
  model.radial = {0.5, 0.1, 1.0};
  std::vector<WobbleState> states(3);
  states[1].radial.value = 0.19;
  states[2].radial.value = -0.21;
  const std::vector<double> t = {0.0, 0.5, 1.25};
  EXPECT_EQ(CheckWobbleReach(model, states, t, 0.4),
            "the radial wobble (wobble_radial_frequency_hz = 0.5, wobble_radial_damping_ratio = "
            "0.1, wobble_radial_gain = 1) carries the IMU -0.21 m along the link at t = 1.25 s, "
            "over half the mount's distance from the joint (0.2 m)");
  EXPECT_EQ(CheckWobbleReach(model, states, t, 0.5), "");
  model.radial.gain = 0.0;  // off: its states do not move the IMU
  EXPECT_EQ(CheckWobbleReach(model, states, t, 0.4), "");
}

}  // namespace
}  // namespace jcsweep::sim
