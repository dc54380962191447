#include "sim/sensor_errors.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/errors.h"
#include "sim/random.h"

namespace jcsweep::sim {

namespace {

std::uint64_t StreamSeed(std::uint64_t seed, Triad triad, std::string_view component) {
  std::string label = triad == Triad::kAccelerometer ? "sensor_errors/acc/" : "sensor_errors/gyr/";
  label += component;
  return DeriveSeed(seed, label);
}

// Three deviates in the fixed order x, y, z (a Vec3 constructor's argument
// order would be unspecified).
Vec3 Draw3(NormalStream& stream) {
  Vec3 w;
  for (int axis = 0; axis < 3; ++axis) w[axis] = stream.Next();
  return w;
}

double DrawSign(NormalStream& stream) { return stream.NextUniform() < 0.5 ? -1.0 : 1.0; }

// (E7) on one axis: clip to full scale, then round half away from zero to a
// whole number of codes, never beyond full scale.
class Digitiser {
 public:
  Digitiser(double range, double quantum) : range_(range), quantum_(quantum) {
    if (range > 0.0 && quantum > 0.0) {
      // The 1e-12 keeps a range that is a multiple of the quantum up to
      // rounding (0.3 / 0.1 = 2.9999999999999996) at its full-scale code.
      max_code_ = std::floor(range / quantum * (1.0 + 1e-12));
    }
  }

  double operator()(double v) const {
    if (range_ > 0.0) v = std::clamp(v, -range_, range_);
    if (quantum_ > 0.0) {
      double code = std::round(v / quantum_);
      if (range_ > 0.0) code = std::clamp(code, -max_code_, max_code_);
      v = code * quantum_;
      // 3 * 0.1 = 0.30000000000000004 > 0.3: the full-scale code is +-range.
      if (range_ > 0.0) v = std::clamp(v, -range_, range_);
    }
    return v;
  }

 private:
  double range_;
  double quantum_;
  double max_code_ = 0.0;
};

// (E1)-(E7) for one triad, in place.
void ApplyTriadErrors(const TriadErrorParams& p, double sample_rate_hz, std::uint64_t seed,
                      Triad triad, const Series3& truth, Series3* reading) {
  if (!p.Active()) return;  // bit for bit unchanged
  const TriadErrorDraw draw = DrawTriadErrors(p, seed, triad);
  const Eigen::Matrix3d map_error = draw.map - Eigen::Matrix3d::Identity();
  const double dt = 1.0 / sample_rate_hz;
  const double tau = p.bias_correlation_time_s;
  const double phi = std::exp(-dt / tau);
  // sigma sqrt(1 - phi^2), with 1 - exp(-2 dt / tau) via expm1 for dt << tau.
  const double gm_drive = p.bias_instability * std::sqrt(-std::expm1(-2.0 * dt / tau));
  const double rw_step = p.bias_random_walk * std::sqrt(dt);
  const double white_sigma = p.white_noise_density * std::sqrt(sample_rate_hz);
  NormalStream gm(StreamSeed(seed, triad, "gauss_markov"));
  NormalStream rw(StreamSeed(seed, triad, "random_walk"));
  NormalStream white(StreamSeed(seed, triad, "white"));
  // Streams of zero-size components are never drawn: nothing to keep.
  auto scaled = [](double size, NormalStream& stream) -> Vec3 {
    return size > 0.0 ? Vec3(size * Draw3(stream)) : Vec3::Zero();
  };
  const Digitiser digitise(p.range, p.quantum);

  Vec3 b_gm = scaled(p.bias_instability, gm);  // stationary start (E3)
  Vec3 b_rw = Vec3::Zero();                    // (E4)
  for (std::size_t k = 0; k < reading->size(); ++k) {
    if (k > 0) {
      b_gm = phi * b_gm + scaled(gm_drive, gm);
      b_rw += scaled(rw_step, rw);
    }
    Vec3 v = (*reading)[k] + map_error * truth[k] + draw.bias + b_gm + b_rw +
             scaled(white_sigma, white);  // (E6)
    for (int axis = 0; axis < 3; ++axis) v[axis] = digitise(v[axis]);
    (*reading)[k] = v;
  }
}

}  // namespace

bool TriadErrorParams::Active() const {
  return bias != 0.0 || bias_instability != 0.0 || bias_random_walk != 0.0 ||
         white_noise_density != 0.0 || scale_factor != 0.0 || misalignment_rad != 0.0 ||
         quantum != 0.0 || range != 0.0;
}

std::string TriadErrorParams::Validate(std::string_view sensor) const {
  std::ostringstream out;
  auto bad = [&](std::string_view field, double value, std::string_view rule) {
    out << sensor << ' ' << field << " must be " << rule << " (got " << value << ")";
    return out.str();
  };
  const struct {
    std::string_view field;
    double value;
  } non_negative[] = {{"bias", bias},
                      {"bias_instability", bias_instability},
                      {"bias_random_walk", bias_random_walk},
                      {"white_noise_density", white_noise_density},
                      {"quantum", quantum},
                      {"range", range}};
  for (const auto& [field, value] : non_negative) {
    if (!(std::isfinite(value) && value >= 0.0)) return bad(field, value, "finite and >= 0");
  }
  if (!(std::isfinite(bias_correlation_time_s) && bias_correlation_time_s > 0.0)) {
    return bad("bias_correlation_time_s", bias_correlation_time_s, "finite and > 0");
  }
  if (!(std::isfinite(scale_factor) && scale_factor >= 0.0 && scale_factor < 0.5)) {
    return bad("scale_factor", scale_factor, "finite, >= 0 and < 0.5");
  }
  if (!(std::isfinite(misalignment_rad) && misalignment_rad >= 0.0 && misalignment_rad < 0.1)) {
    return bad("misalignment_rad", misalignment_rad, "finite, >= 0 and < 0.1");
  }
  if (range > 0.0 && range < quantum) {
    out << sensor << " range must be 0 or >= quantum = " << quantum << " (got " << range << ")";
  }
  return out.str();
}

bool SensorErrorParams::Active() const { return acc.Active() || gyr.Active() || jitter_s != 0.0; }

std::string SensorErrorParams::Validate(double sample_rate_hz) const {
  if (std::string e = acc.Validate("accelerometer"); !e.empty()) return e;
  if (std::string e = gyr.Validate("gyroscope"); !e.empty()) return e;
  std::ostringstream out;
  if (!(std::isfinite(sample_rate_hz) && sample_rate_hz > 0.0)) {
    out << "sample rate must be positive and finite (got " << sample_rate_hz << " Hz)";
  } else if (const double limit = 0.1 / sample_rate_hz;
             !(std::isfinite(jitter_s) && jitter_s >= 0.0 && jitter_s <= limit)) {
    out << "jitter_s must be finite, >= 0 and <= 0.1 / sample rate = " << limit << " s (got "
        << jitter_s << ")";
  }
  return out.str();
}

TriadErrorDraw DrawTriadErrors(const TriadErrorParams& params, std::uint64_t seed, Triad triad) {
  TriadErrorDraw draw;
  if (params.bias > 0.0) {
    // An isotropic normal vector over its norm is uniform on the sphere.
    NormalStream stream(StreamSeed(seed, triad, "bias_direction"));
    Vec3 d;
    do {
      d = Draw3(stream);
    } while (d.squaredNorm() == 0.0);
    draw.bias = params.bias * (d / d.norm());
  }
  if (params.scale_factor > 0.0) {
    NormalStream stream(StreamSeed(seed, triad, "scale_factor_signs"));
    for (int i = 0; i < 3; ++i) draw.scale[i] = DrawSign(stream) * params.scale_factor;
  }
  if (params.misalignment_rad > 0.0) {
    NormalStream stream(StreamSeed(seed, triad, "misalignment_signs"));
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) {
        if (row != col) draw.misalignment(row, col) = DrawSign(stream) * params.misalignment_rad;
      }
    }
  }
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  draw.map = (identity + Eigen::Matrix3d(draw.scale.asDiagonal())) * (identity + draw.misalignment);
  return draw;
}

void ApplySensorErrors(const SensorErrorParams& params, double sample_rate_hz, std::uint64_t seed,
                       const Series3& true_acc, const Series3& true_gyr, Series3* acc,
                       Series3* gyr) {
  ThrowIfInvalid(params.Validate(sample_rate_hz));
  if (true_acc.size() != acc->size() || true_gyr.size() != gyr->size()) {
    std::ostringstream out;
    out << "sensor errors need truth and reading of one length, got accelerometer "
        << true_acc.size() << " and " << acc->size() << ", gyroscope " << true_gyr.size() << " and "
        << gyr->size();
    throw std::invalid_argument(out.str());
  }
  ApplyTriadErrors(params.acc, sample_rate_hz, seed, Triad::kAccelerometer, true_acc, acc);
  ApplyTriadErrors(params.gyr, sample_rate_hz, seed, Triad::kGyroscope, true_gyr, gyr);
}

std::vector<double> JitteredTimes(const std::vector<double>& t, double jitter_s,
                                  double sample_rate_hz, std::uint64_t seed) {
  SensorErrorParams params;
  params.jitter_s = jitter_s;
  ThrowIfInvalid(params.Validate(sample_rate_hz));
  if (jitter_s == 0.0) return t;
  const double limit = 0.45 / sample_rate_hz;
  NormalStream stream(DeriveSeed(seed, "sensor_errors/jitter"));
  std::vector<double> jittered(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    jittered[i] = t[i] + std::clamp(jitter_s * stream.Next(), -limit, limit);
  }
  return jittered;
}

}  // namespace jcsweep::sim
