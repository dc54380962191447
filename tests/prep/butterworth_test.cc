#include "prep/butterworth.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace jcsweep::prep {
namespace {

constexpr double kPi = std::numbers::pi;

// (sample rate, cutoff) pairs in Hz, from coarse to fc << fs.
struct Rates {
  double fs, fc;
};
const std::vector<Rates> kRates = {{50, 6},   {100, 6},  {400, 6},  {1000, 6},
                                   {100, 45}, {1000, 1}, {200, 0.5}};
const std::vector<int> kOrders = {1, 2, 3, 4, 5, 6, 7, 8, 12, 20};

// The bilinear-transform Butterworth magnitude, in closed form.
double ClosedFormMagnitude(int order, double f, double fc, double fs) {
  const double ratio = std::tan(kPi * f / fs) / std::tan(kPi * fc / fs);
  return 1.0 / std::sqrt(1.0 + std::pow(ratio, 2 * order));
}

// Prints a measured error so the test log documents the achieved accuracy.
void Report(const std::string& what, double value) {
  std::printf("[ measured ] %s = %.3e\n", what.c_str(), value);
}

// The what() of the std::invalid_argument thrown by f, or "" if none was.
std::string InvalidArgumentMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// Expects f to throw std::invalid_argument whose message contains `needle`.
void ExpectInvalid(const std::function<void()>& f, const std::string& needle) {
  const std::string message = InvalidArgumentMessage(f);
  EXPECT_NE(message.find(needle), std::string::npos)
      << "message \"" << message << "\" lacks \"" << needle << "\"";
}

std::vector<double> Sine(double f_hz, double phase, double fs, int n) {
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = std::sin(2 * kPi * f_hz * i / fs + phase);
  return x;
}

TEST(ButterworthTest, MagnitudeAtCutoffIsHalfPower) {
  double worst = 0.0;
  for (int order : kOrders) {
    for (const Rates& r : kRates) {
      const SosFilter f = SosFilter::ButterworthLowPass(order, r.fc, r.fs);
      const double err = std::abs(f.Magnitude(r.fc) - 1.0 / std::sqrt(2.0));
      EXPECT_LT(err, 1e-12) << "order " << order << " fs " << r.fs;
      worst = std::max(worst, err);
    }
  }
  Report("max |Magnitude(fc) - 1/sqrt(2)|", worst);
}

TEST(ButterworthTest, MagnitudeMatchesBilinearClosedForm) {
  // Tolerance: rounding the a-coefficients moves each section's denominator
  // by ~eps, which near DC is relative to 1 + a1 + a2 ~ 4 tan^2(pi fc / fs);
  // so allow 1e-15 (fs / fc)^2, at least 1e-14.
  double worst = 0.0;
  for (int order : kOrders) {
    for (const Rates& r : kRates) {
      const SosFilter f = SosFilter::ButterworthLowPass(order, r.fc, r.fs);
      const double tol = std::max(1e-14, 1e-15 * std::pow(r.fs / r.fc, 2));
      for (int k = 0; k < 400; ++k) {
        const double freq = 0.5 * r.fs * k / 400.0;
        const double err =
            std::abs(f.Magnitude(freq) - ClosedFormMagnitude(order, freq, r.fc, r.fs));
        EXPECT_LT(err, tol) << "order " << order << " fs " << r.fs << " fc " << r.fc << " f "
                            << freq;
        worst = std::max(worst, err / tol);
      }
    }
  }
  Report("max |Magnitude - closed form| / tolerance", worst);
}

TEST(ButterworthTest, DcGainIsOneAndNyquistGainIsZero) {
  for (int order : kOrders) {
    for (const Rates& r : kRates) {
      const SosFilter f = SosFilter::ButterworthLowPass(order, r.fc, r.fs);
      const double tol = std::max(1e-14, 1e-15 * std::pow(r.fs / r.fc, 2));
      const std::complex<double> dc = f.Response(0.0);
      EXPECT_NEAR(dc.real(), 1.0, tol) << "order " << order << " fs " << r.fs;
      EXPECT_NEAR(dc.imag(), 0.0, 1e-15);
      // All N zeros of the bilinear map sit at z = -1.
      EXPECT_LT(f.Magnitude(0.5 * r.fs), 1e-12);
    }
  }
}

TEST(ButterworthTest, SectionsAreBilinearImagesOfTheAnalogPrototype) {
  // Closed form: prototype poles p_k = exp(i pi (2k + N + 1) / (2N)) map to
  // z_k = (1 + K p_k) / (1 - K p_k), K = tan(pi fc / fs); zeros all at -1.
  double worst = 0.0;
  for (int order : kOrders) {
    for (const Rates& r : kRates) {
      const SosFilter f = SosFilter::ButterworthLowPass(order, r.fc, r.fs);
      ASSERT_EQ(f.sections().size(), static_cast<std::size_t>((order + 1) / 2));
      const double k = std::tan(kPi * r.fc / r.fs);
      std::vector<std::complex<double>> expected;
      for (int j = 0; j < order; ++j) {
        const std::complex<double> p = std::polar(1.0, kPi * (2 * j + order + 1) / (2.0 * order));
        expected.push_back((1.0 + k * p) / (1.0 - k * p));
      }
      std::vector<std::complex<double>> poles;
      for (const Biquad& s : f.sections()) {
        if (s.a2 == 0.0) {  // first order: zero at -1, pole at -a1
          EXPECT_EQ(s.b2, 0.0);
          EXPECT_NEAR(s.b1, s.b0, 1e-15);
          poles.push_back(-s.a1);
        } else {  // (1 + z^-1)^2 numerator
          EXPECT_NEAR(s.b1, 2.0 * s.b0, 1e-15);
          EXPECT_NEAR(s.b2, s.b0, 1e-15);
          const std::complex<double> root =
              std::sqrt(std::complex<double>(s.a1 * s.a1 - 4.0 * s.a2));
          poles.push_back((-s.a1 + root) / 2.0);
          poles.push_back((-s.a1 - root) / 2.0);
        }
      }
      ASSERT_EQ(poles.size(), expected.size());
      for (const std::complex<double>& z : poles) {
        EXPECT_LT(std::abs(z), 1.0);
        double nearest = std::numeric_limits<double>::infinity();
        for (const std::complex<double>& e : expected) {
          nearest = std::min(nearest, std::abs(z - e));
        }
        EXPECT_LT(nearest, 1e-12) << "order " << order << " fs " << r.fs;
        worst = std::max(worst, nearest);
      }
      EXPECT_LT(f.SlowestPoleRadius(), 1.0);
    }
  }
  Report("max |pole - bilinear closed form|", worst);
}

TEST(ButterworthTest, InvalidDesignArgumentsThrow) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto design = [](int order, double fc, double fs) {
    return [=] { SosFilter::ButterworthLowPass(order, fc, fs); };
  };
  ExpectInvalid(design(0, 6, 100), "got 0");
  ExpectInvalid(design(-3, 6, 100), "got -3");
  ExpectInvalid(design(21, 6, 100), "got 21");
  ExpectInvalid(design(4, 6, 0), "got 0 Hz");
  ExpectInvalid(design(4, 6, -100), "got -100 Hz");
  ExpectInvalid(design(4, 6, nan), "got nan Hz");
  ExpectInvalid(design(4, 6, inf), "got inf Hz");
  ExpectInvalid(design(4, 0, 100), "got 0 Hz");
  ExpectInvalid(design(4, -1, 100), "got -1 Hz");
  ExpectInvalid(design(4, 50, 100), "got 50 Hz");  // exactly Nyquist
  ExpectInvalid(design(4, 70, 100), "got 70 Hz");
  ExpectInvalid(design(4, nan, 100), "got nan Hz");
  EXPECT_NO_THROW(SosFilter::ButterworthLowPass(1, 49.9, 100));
  EXPECT_NO_THROW(SosFilter::ButterworthLowPass(20, 1e-3, 100));
}

TEST(ButterworthTest, SteadyStateStateStartsAConstantWithoutTransient) {
  // The raw cascade from SteadyStateState() * v on a constant v: no transient,
  // up to the sections' rounded DC gain (tolerance as in the DC-gain test,
  // times |v|; observed up to 1.2e-12 at fs / fc = 167). Filter() with
  // initial_level = v gives v bit-exactly.
  const double v = -2.75;
  double worst = 0.0;
  for (int order : {1, 2, 3, 4, 7}) {
    for (const Rates& r : {Rates{50, 6}, Rates{100, 6}, Rates{1000, 6}}) {
      const SosFilter f = SosFilter::ButterworthLowPass(order, r.fc, r.fs);
      const double tol = std::abs(v) * std::max(1e-14, 1e-15 * std::pow(r.fs / r.fc, 2));
      std::vector<SectionState> state = f.SteadyStateState();
      ASSERT_EQ(state.size(), f.sections().size());
      for (SectionState& s : state) {
        s[0] *= v;
        s[1] *= v;
      }
      const std::vector<double> x(3000, v);
      std::vector<double> y(x.size());
      f.FilterWithState(x, y, &state);
      for (double yi : y) {
        ASSERT_NEAR(yi, v, tol) << "order " << order << " fs " << r.fs;
        worst = std::max(worst, std::abs(yi - v));
      }
      f.Filter(x, y, v);
      for (double yi : y) ASSERT_EQ(yi, v);
    }
  }
  Report("steady-state start, max |y - v|", worst);
}

TEST(ButterworthTest, FilterFromRestMatchesResponse) {
  // The recurrences against the transfer function: after the start-up
  // transient (> 2000 samples of r^k decay) a sinusoid comes out scaled by
  // |H(f)| and shifted by arg H(f).
  const double fs = 100.0;
  const SosFilter f = SosFilter::ButterworthLowPass(4, 6.0, fs);
  for (double freq : {1.0, 6.0, 10.0}) {
    const int n = 4000;
    std::vector<double> y(n);
    f.Filter(Sine(freq, 0.0, fs, n), y, 0.0);
    const std::complex<double> h = f.Response(freq);
    for (int i = 2000; i < n; ++i) {
      ASSERT_NEAR(y[i], std::abs(h) * std::sin(2 * kPi * freq * i / fs + std::arg(h)), 1e-12)
          << "f " << freq << " i " << i;
    }
  }
  std::vector<double> out(3);
  EXPECT_THROW(f.Filter(std::vector<double>(4, 0.0), out, 0.0), std::invalid_argument);
}

TEST(FiltFiltTest, ConstantPassesUnchangedEverywhere) {
  for (const Rates& r : kRates) {
    for (int order : {1, 4, 5}) {
      const SosFilter f = SosFilter::ButterworthLowPass(order, r.fc, r.fs);
      for (int n : {2, 3, 10, 1000, 20000}) {  // short ones cap the padding
        const std::vector<double> x(n, 9.81);
        const std::vector<double> y = FiltFilt(f, x);
        for (int i = 0; i < n; ++i) {
          ASSERT_NEAR(y[i], 9.81, 1e-12) << "fs " << r.fs << " n " << n;
        }
      }
    }
  }
}

TEST(FiltFiltTest, PassbandSineKeepsAmplitudeAndPhase) {
  // Forward-backward gain is |H|^2 = ClosedFormMagnitude^2 (here 1 - 5e-7),
  // with zero phase: away from the edges y = |H|^2 x sample by sample. A lag
  // of d samples would add an error of ~2 pi f d / fs, so 1e-10 also bounds
  // any lag below 2e-9 samples.
  const double fs = 100.0, fc = 6.0, freq = 1.0;
  const int n = 2000;
  const SosFilter f = SosFilter::ButterworthLowPass(4, fc, fs);
  const std::vector<double> x = Sine(freq, 0.4, fs, n);
  const std::vector<double> y = FiltFilt(f, x);
  const double gain = std::pow(ClosedFormMagnitude(4, freq, fc, fs), 2);
  EXPECT_NEAR(gain, 1.0, 1e-6);
  double worst = 0.0;
  for (int i = 300; i < n - 300; ++i) {  // 3 s = 18 / fc from the edges
    worst = std::max(worst, std::abs(y[i] - gain * x[i]));
  }
  EXPECT_LT(worst, 1e-10);
  Report("passband interior |y - |H|^2 x|", worst);
}

TEST(FiltFiltTest, GainAtCutoffIsOneHalf) {
  double worst = 0.0;
  for (double fs : {50.0, 100.0, 1000.0}) {
    const double fc = 6.0;
    const int n = static_cast<int>(30 * fs);
    const SosFilter f = SosFilter::ButterworthLowPass(4, fc, fs);
    const std::vector<double> x = Sine(fc, 0.0, fs, n);
    const std::vector<double> y = FiltFilt(f, x);
    const int margin = static_cast<int>(5 * fs);  // 30 / fc
    for (int i = margin; i < n - margin; ++i) {
      worst = std::max(worst, std::abs(y[i] - 0.5 * x[i]));
    }
  }
  EXPECT_LT(worst, 1e-10);
  Report("cutoff interior |y - x / 2|", worst);
}

TEST(FiltFiltTest, RampPassesUnchangedUpToTheEdges) {
  // The odd extension of a ramp is the same ramp and a zero-phase low-pass
  // keeps linear signals; what is left is the start-up transient after the
  // padding, (slope x group delay) x kFiltFiltPadDecay, ~1e-10 here.
  // Tolerance 1e-8 on a ramp spanning 20 units.
  double worst = 0.0;
  for (double fs : {50.0, 100.0, 400.0, 1000.0}) {
    const SosFilter f = SosFilter::ButterworthLowPass(4, 6.0, fs);
    const int n = static_cast<int>(10 * fs);
    std::vector<double> x(n);
    for (int i = 0; i < n; ++i) x[i] = -3.0 + 2.0 * i / fs;
    const std::vector<double> y = FiltFilt(f, x);
    for (int i = 0; i < n; ++i) worst = std::max(worst, std::abs(y[i] - x[i]));
  }
  EXPECT_LT(worst, 1e-8);
  Report("ramp max |y - x| (all samples)", worst);
}

// The edge error of a smooth signal should not depend on the sample rate.
// Signal: sin(2 pi 0.7 t + 0.3) for 10 s, cutoff 6 Hz, 4th order.
struct EdgeErrors {
  double first, last, all;
};
EdgeErrors SmoothSineErrors(double fs, int pad_samples) {
  const SosFilter f = SosFilter::ButterworthLowPass(4, 6.0, fs);
  const int n = static_cast<int>(10 * fs);
  const std::vector<double> x = Sine(0.7, 0.3, fs, n);
  const std::vector<double> y = FiltFilt(f, x, pad_samples);
  EdgeErrors e{std::abs(y[0] - x[0]), std::abs(y[n - 1] - x[n - 1]), 0.0};
  for (int i = 0; i < n; ++i) e.all = std::max(e.all, std::abs(y[i] - x[i]));
  return e;
}

TEST(FiltFiltTest, SmoothSignalEdgeErrorDoesNotGrowWithSampleRate) {
  // First and last samples: odd extension + a zero-phase response flat to
  // order 2N makes the edge sample itself exact up to the 1e-9 leftover
  // transient (observed ~2e-11 at every rate). A few samples in, the flipped
  // curvature of the odd extension leaves a ripple of ~1e-3 (at ~0.2 / fc
  // from the edge, observed 1.03e-3..1.06e-3); it too must stay flat in fs.
  std::vector<EdgeErrors> errors;
  for (double fs : {50.0, 100.0, 400.0, 1000.0}) {
    const EdgeErrors e = SmoothSineErrors(fs, -1);
    EXPECT_LT(e.first, 1e-9) << "fs " << fs;
    EXPECT_LT(e.last, 1e-9) << "fs " << fs;
    EXPECT_LT(e.all, 1.5e-3) << "fs " << fs;
    Report("fs " + std::to_string(static_cast<int>(fs)) + " first", e.first);
    Report("fs " + std::to_string(static_cast<int>(fs)) + " last", e.last);
    Report("fs " + std::to_string(static_cast<int>(fs)) + " max", e.all);
    errors.push_back(e);
  }
  EXPECT_LT(errors.back().all, 1.1 * errors.front().all);
}

TEST(FiltFiltTest, ScipyDefaultPadDegradesWithSampleRate) {
  // Why the default pad is long: scipy's 3 * (2 * sections + 1) = 15 samples
  // is 0.3 s at 50 Hz but only 15 ms at 1000 Hz. The same checks as above
  // would fail with it.
  const EdgeErrors slow = SmoothSineErrors(50.0, 15);
  const EdgeErrors fast = SmoothSineErrors(1000.0, 15);
  EXPECT_GT(fast.last, 1e-2);
  EXPECT_GT(fast.last, 10.0 * slow.last);
  Report("pad 15, fs 50 last", slow.last);
  Report("pad 15, fs 1000 last", fast.last);
}

TEST(FiltFiltTest, DefaultPadSpansAFixedTime) {
  // Closed form for fc << fs: ln(1e9) / (2 pi sin(pi / 8)) fs / fc samples.
  for (double fs : {300.0, 1000.0, 4000.0}) {
    const SosFilter f = SosFilter::ButterworthLowPass(4, 6.0, fs);
    const double expected = std::log(1e9) / (2 * kPi * std::sin(kPi / 8)) * fs / 6.0;
    EXPECT_NEAR(DefaultPadLength(f, 1000000), expected, 0.02 * expected);
    EXPECT_EQ(DefaultPadLength(f, 100), 99);  // capped at n - 1
  }
}

TEST(FiltFiltTest, Series3FiltersEachAxisLikeTheScalarVersion) {
  const SosFilter f = SosFilter::ButterworthLowPass(4, 6.0, 100.0);
  const int n = 500;
  Series3 x(n);
  std::vector<double> axes[3];
  for (int i = 0; i < n; ++i) {
    x[i] = Vec3(std::sin(0.1 * i), std::cos(0.05 * i) + 9.81, 0.01 * i);
    for (int d = 0; d < 3; ++d) axes[d].push_back(x[i][d]);
  }
  const Series3 y = FiltFilt(f, x);
  ASSERT_EQ(y.size(), x.size());
  for (int d = 0; d < 3; ++d) {
    const std::vector<double> yd = FiltFilt(f, axes[d]);
    for (int i = 0; i < n; ++i) EXPECT_EQ(y[i][d], yd[i]);
  }
}

TEST(FiltFiltTest, InvalidInputsThrow) {
  const SosFilter f = SosFilter::ButterworthLowPass(4, 6.0, 100.0);
  ExpectInvalid([&] { FiltFilt(f, std::vector<double>{}); }, "got 0");
  ExpectInvalid([&] { FiltFilt(f, std::vector<double>{1.0}); }, "got 1");
  const std::vector<double> x(10, 1.0);
  ExpectInvalid([&] { FiltFilt(f, x, 10); }, "got 10");
  ExpectInvalid([&] { FiltFilt(f, x, -2); }, "got -2");
  EXPECT_NO_THROW(FiltFilt(f, x, 9));
  EXPECT_NO_THROW(FiltFilt(f, x, 0));
}

}  // namespace
}  // namespace jcsweep::prep
