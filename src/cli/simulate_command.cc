// jcsweep simulate --case C [--mechanism M] [--seed N] --out FILE.csv
//                  [--proximal-out FILE.csv]
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>

#include "cli/commands.h"
#include "io/atomic_file.h"
#include "io/recording_csv.h"
#include "sim/imu.h"
#include "sim/paper_cases.h"
#include "sim/scenario.h"
#include "sweep/table1_cases.h"

namespace jcsweep::cli {

namespace {

struct SimulateOptions {
  std::string case_name;
  std::uint64_t seed = 1;
  std::string out;
  sim::SimulationParams defaults;
  double link_length_m = defaults.pendulum.link_length_m;
  double release_angle_deg = defaults.pendulum.release_angle_rad * 180.0 / std::numbers::pi;
  double duration_s = defaults.duration_s;
  double sample_rate_hz = defaults.sample_rate_hz;
  double gravity_m_s2 = defaults.pendulum.gravity_m_s2;
  double noise_scale = 1.0;
  std::string mechanism = "planar";
  std::string proximal_out;
};

// The mechanism, after the checks that span options: planar-only options, --proximal-out
// exactly for the mechanisms with two IMUs (double_pendulum, arm), a release angle that moves the
// pendulum.
sim::Mechanism CheckedMechanism(const SimulateOptions& options,
                                std::initializer_list<const CLI::Option*> planar_only) {
  const sim::Mechanism mechanism = ValueOf(sim::MechanismChoices(), options.mechanism);
  if (mechanism != sim::Mechanism::kPlanar) {
    for (const CLI::Option* o : planar_only) {
      if (o->count() > 0) {
        throw UsageError(o->get_name() + ": applies to mechanism planar only");
      }
    }
  }
  if (sim::HasTwoSensors(mechanism) == options.proximal_out.empty()) {
    throw UsageError(options.proximal_out.empty()
                         ? "--proximal-out: " + options.mechanism +
                               " has two IMUs: give a file for the proximal one"
                         : std::string("--proximal-out: only a mechanism with two IMUs "
                                       "(double_pendulum or arm) has a second IMU"));
  }
  if (options.release_angle_deg == 0.0) {
    throw UsageError(
        "--release-angle-deg: must not be 0: released at rest at the bottom, the "
        "pendulum never moves");
  }
  return mechanism;
}

// The paper case with the options' mechanism, pendulum, timing and noise, validated.
sim::Scenario MakeScenario(const SimulateOptions& options, sim::Mechanism mechanism) {
  sim::Scenario params(sim::PaperCase(options.case_name));
  params.mechanism = mechanism;
  params.pendulum.link_length_m = options.link_length_m;
  params.pendulum.release_angle_rad = options.release_angle_deg * std::numbers::pi / 180.0;
  params.duration_s = options.duration_s;
  params.sample_rate_hz = options.sample_rate_hz;
  params.pendulum.gravity_m_s2 = options.gravity_m_s2;
  params.noise.acc_sigma_m_s2 *= options.noise_scale;
  params.noise.gyr_sigma_rad_s *= options.noise_scale;
  if (std::string e = params.Validate(); !e.empty()) throw UsageError(e);
  return params;
}

// Writes the recording CSV(s), each with its provenance comment, and says so on stdout.
void WriteRecordings(const SimulateOptions& options, std::uint64_t seed,
                     const sim::ScenarioRecordings& recordings) {
  const Recording& rec = recordings.recording;
  auto comment = [&](const char* which) {
    return "jcsweep simulate --case " + options.case_name + " --mechanism " + options.mechanism +
           " --seed " + std::to_string(options.seed) +
           (recordings.proximal ? std::string("; the ") + which + " IMU" : "") + "\nnoise seed " +
           std::to_string(seed) +
           "; SI units: t s, acc m/s^2 (specific force, sensor frame), gyr rad/s, "
           "true_r m (joint centre -> IMU, sensor frame), "
           "true_q the sensor's orientation (sensor -> world, world y up, gravity -y)";
  };
  // Both files are formatted before either is written.
  const std::string text = io::FormatRecordingCsv(rec, comment("distal"));
  const std::string proximal_text =
      recordings.proximal ? io::FormatRecordingCsv(*recordings.proximal, comment("proximal"))
                          : std::string();
  if (recordings.proximal) io::WriteFileAtomically(options.proximal_out, proximal_text);
  io::WriteFileAtomically(options.out, text);
  std::cout << "wrote " << options.out;
  if (recordings.proximal) std::cout << " and " << options.proximal_out;
  std::cout << " (" << rec.size() << " samples at " << rec.sample_rate_hz << " Hz)\n";
}

// Check the options, simulate, write.
int RunSimulateCommand(const SimulateOptions& options,
                       std::initializer_list<const CLI::Option*> planar_only) {
  const sim::Mechanism mechanism = CheckedMechanism(options, planar_only);
  const sim::Scenario params = MakeScenario(options, mechanism);
  const std::uint64_t seed = sweep::PaperCaseSeed(options.seed, options.case_name);
  WriteRecordings(options, seed, sim::SimulateScenario(params, seed));
  return kExitOk;
}

}  // namespace

Command RegisterSimulate(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand(
      "simulate", "Simulate a paper case and write the IMU recording as CSV (with truth)");
  sub->add_option("--case", options->case_name, "paper case: 1, 2, 3, 4, 5 or 5hz")
      ->required()
      ->check(CLI::IsMember(sim::PaperCaseNames()));
  sub->add_option("--seed", options->seed,
                  "root seed of the sensor noise (as for `jcsweep table1`)")
      ->check(Seed())
      ->capture_default_str();
  sub->add_option("--out", options->out,
                  "recording CSV to write (double_pendulum, arm: the distal IMU's)")
      ->required();
  sub->add_option("--mechanism", options->mechanism,
                  "planar (the paper's pendulum), spherical (a ball joint: 3-D motion, an "
                  "off-axis, turned mount), double_pendulum (an accelerating elbow, one IMU "
                  "on each side) or arm (a ball-joint upper arm and a driven elbow in 3-D, one "
                  "IMU on each side); the case's STA moves every IMU")
      ->check(OneOfChoices(sim::MechanismChoices()))
      ->capture_default_str();
  sub->add_option("--proximal-out", options->proximal_out,
                  "double_pendulum, arm: CSV for the IMU on the other side of the elbow");
  CLI::Option* planar_only =
      sub->add_option("--link-length-m", options->link_length_m, "planar: link length L")
          ->check(NumberIn(0.0, 100.0, true))
          ->capture_default_str();
  CLI::Option* release = sub->add_option("--release-angle-deg", options->release_angle_deg,
                                         "planar: release angle from the downward vertical")
                             ->check(NumberIn(-180.0, 180.0))
                             ->capture_default_str();
  sub->add_option("--duration-s", options->duration_s, "duration")
      ->check(NumberIn(2.0, 1e5))
      ->capture_default_str();
  sub->add_option("--sample-rate-hz", options->sample_rate_hz, "sample rate")
      ->check(NumberIn(0.0, 1e5, true))
      ->capture_default_str();
  sub->add_option("--gravity", options->gravity_m_s2, "gravity, m/s^2")
      ->check(NumberIn(0.1, 100.0))
      ->capture_default_str();
  sub->add_option("--noise-scale", options->noise_scale,
                  "multiplies both noise levels (0.0076 m/s^2, 2.75e-5 rad/s)")
      ->check(NonNegativeNumber())
      ->capture_default_str();

  return {sub, [options, planar_only, release]() {
            return RunSimulateCommand(*options, {planar_only, release});
          }};
}

}  // namespace jcsweep::cli
