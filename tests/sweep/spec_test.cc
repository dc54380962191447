#include "sweep/spec.h"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "estimate/diagnostics.h"
#include "io/csv.h"
#include "pipeline/table1.h"
#include "sim/paper_cases.h"
#include "sim/random.h"
#include "sweep_test_util.h"

namespace jcsweep::sweep {
namespace {

std::filesystem::path SweepsDir() { return std::filesystem::path(JCSWEEP_SOURCE_DIR) / "sweeps"; }

using test_util::ErrorOf;
using test_util::Parse;

#define EXPECT_REJECTED(text, prefix)                                            \
  do {                                                                           \
    const std::string message = ErrorOf(text);                                   \
    EXPECT_EQ(message.substr(0, std::string(prefix).size()), prefix) << message; \
  } while (0)

void ExpectSameSimulation(const sim::SimulationParams& a, const sim::SimulationParams& b) {
  auto same_terms = [](const std::vector<sim::StaTerm>& x, const std::vector<sim::StaTerm>& y) {
    ASSERT_EQ(x.size(), y.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      EXPECT_EQ(x[i].amplitude, y[i].amplitude);  // bit for bit
      EXPECT_EQ(x[i].angular_frequency_rad_s, y[i].angular_frequency_rad_s);
      EXPECT_EQ(x[i].wave, y[i].wave);
    }
  };
  same_terms(a.sta.spring_m, b.sta.spring_m);
  same_terms(a.sta.rotation_rad, b.sta.rotation_rad);
  EXPECT_EQ(a.pendulum.link_length_m, b.pendulum.link_length_m);
  EXPECT_EQ(a.pendulum.release_angle_rad, b.pendulum.release_angle_rad);
  EXPECT_EQ(a.pendulum.gravity_m_s2, b.pendulum.gravity_m_s2);
  EXPECT_EQ(a.duration_s, b.duration_s);
  EXPECT_EQ(a.sample_rate_hz, b.sample_rate_hz);
  EXPECT_EQ(a.noise.acc_sigma_m_s2, b.noise.acc_sigma_m_s2);
  EXPECT_EQ(a.noise.gyr_sigma_rad_s, b.noise.gyr_sigma_rad_s);
}

void ExpectSameOptions(const pipeline::EstimatorOptions& a, const pipeline::EstimatorOptions& b) {
  EXPECT_EQ(a.gravity_m_s2, b.gravity_m_s2);
  EXPECT_EQ(a.prep.cutoff_hz, b.prep.cutoff_hz);
  EXPECT_EQ(a.prep.filter_order, b.prep.filter_order);
  EXPECT_EQ(a.post.cutoff_hz, b.post.cutoff_hz);
  EXPECT_EQ(a.post.filter_order, b.post.filter_order);
  EXPECT_EQ(a.post.window_s, b.post.window_s);
  EXPECT_EQ(a.post.low_pass, b.post.low_pass);
  EXPECT_EQ(a.frame.ridge_weight_s2, b.frame.ridge_weight_s2);
  EXPECT_EQ(a.frame.max_iterations, b.frame.max_iterations);
  EXPECT_EQ(a.vmm.fd_step_m, b.vmm.fd_step_m);
  EXPECT_EQ(a.vmm.max_iterations, b.vmm.max_iterations);
  EXPECT_EQ(a.som.max_iterations, b.som.max_iterations);
}

TEST(SweepSpecTest, SmokeExpandsInOrder) {
  const SweepSpec spec = LoadSweepSpec(SweepsDir() / "smoke.toml");
  EXPECT_EQ(spec.name, "smoke");
  EXPECT_EQ(spec.seed, 1u);
  EXPECT_EQ(spec.replicates, 2);
  ASSERT_EQ(spec.axes, (std::vector<std::string>{"spring_amplitude_m", "noise_scale"}));
  ASSERT_EQ(spec.cases.size(), 4u);
  const char* expected[4][2] = {{"0", "1"}, {"0", "10"}, {"0.03", "1"}, {"0.03", "10"}};
  std::set<std::string> ids;
  for (std::size_t i = 0; i < 4; ++i) {
    const SweepCase& c = spec.cases[i];
    EXPECT_EQ(c.index, i);
    EXPECT_EQ(c.axis_values.at("spring_amplitude_m"), expected[i][0]);
    EXPECT_EQ(c.axis_values.at("noise_scale"), expected[i][1]);
    EXPECT_EQ(c.ValueText("spring_amplitude_m"), expected[i][0]);
    EXPECT_EQ(c.spec.simulation.duration_s, 8.0);
    EXPECT_EQ(c.spec.paper_case, "4");
    ids.insert(c.case_id);
  }
  EXPECT_EQ(ids.size(), 4u);
  EXPECT_TRUE(spec.cases[0].spec.simulation.sta.spring_m.empty());
  EXPECT_EQ(spec.cases[3].spec.simulation.noise.acc_sigma_m_s2, 0.0076 * 10.0);
  EXPECT_EQ(spec.spec_hash.size(), 16u);
}

TEST(SweepSpecTest, Table1MatchesThePaperCases) {
  const SweepSpec spec = LoadSweepSpec(SweepsDir() / "table1.toml");
  EXPECT_EQ(spec.name, "table1");
  EXPECT_EQ(spec.replicates, 1);
  ASSERT_EQ(spec.cases.size(), sim::PaperCaseNames().size());
  std::set<std::string> ids;
  for (std::size_t i = 0; i < spec.cases.size(); ++i) {
    const std::string& name = sim::PaperCaseNames()[i];
    const SweepCase& c = spec.cases[i];
    EXPECT_EQ(c.spec.paper_case, name);
    const sim::SimulationParams paper = sim::PaperCase(name);
    ExpectSameSimulation(c.spec.simulation, paper);
    ExpectSameOptions(c.spec.options, pipeline::DefaultOptionsFor(paper));
    ids.insert(c.case_id);
  }
  EXPECT_EQ(ids.size(), spec.cases.size());
}

TEST(SweepSpecTest, TheSweepsBeyondThePlaneMatchTheirCommittedReports) {
  // Each committed report was made by its spec as it stands: the spec hash in
  // the report's provenance is the spec's.
  struct Shipped {
    const char* spec;
    std::size_t points;
    std::vector<sim::Mechanism> mechanisms;  // the grid points', each used
  };
  using sim::Mechanism;
  for (const Shipped& s :
       {Shipped{"3d", 243, {Mechanism::kSpherical}},
        Shipped{"two_sensor", 24, {Mechanism::kDoublePendulum}},
        Shipped{"moving_sta", 768, {Mechanism::kPlanar, Mechanism::kDoublePendulum}}}) {
    const SweepSpec spec = LoadSweepSpec(SweepsDir() / (std::string(s.spec) + ".toml"));
    EXPECT_EQ(spec.cases.size(), s.points) << s.spec;
    std::set<Mechanism> used;
    for (const SweepCase& c : spec.cases) used.insert(c.spec.simulation.mechanism);
    EXPECT_EQ(used, std::set<Mechanism>(s.mechanisms.begin(), s.mechanisms.end())) << s.spec;
    std::ifstream in(std::filesystem::path(JCSWEEP_SOURCE_DIR) / "reports" / s.spec /
                     "provenance.json");
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("\"spec_hash\": \"" + spec.spec_hash + "\""), std::string::npos)
        << s.spec << ": reports/" << s.spec << " was not made by this spec";
  }
  // The double pendulum is prepared above its motion's band, in both sweeps that have it.
  for (const char* name : {"two_sensor.toml", "moving_sta.toml"}) {
    EXPECT_EQ(LoadSweepSpec(SweepsDir() / name).cases[0].spec.options.prep.cutoff_hz, 15.0);
  }
}

TEST(SweepSpecTest, GravityBatchFamilyReachesTheOptionsAndKeepsDefaultIds) {
  const std::string base_id = Parse("name = \"x\"\n").cases[0].case_id;
  const SweepSpec spec =
      Parse("name = \"x\"\n[grid]\ngravity_batch_family = [\"prior\", \"least_moving\"]\n");
  ASSERT_EQ(spec.cases.size(), 2u);
  EXPECT_EQ(spec.cases[0].spec.options.gravity_batch.family, estimate::GravityFamily::kPrior);
  EXPECT_EQ(spec.cases[1].spec.options.gravity_batch.family, estimate::GravityFamily::kLeastMoving);
  EXPECT_EQ(spec.cases[0].case_id, base_id);  // the default is not part of the identity
  EXPECT_NE(spec.cases[1].case_id, base_id);
  EXPECT_REJECTED("name = \"x\"\n[base]\ngravity_batch_family = \"least\"\n",
                  "t.toml:3:24: key 'base.gravity_batch_family': unknown value 'least'");
}

TEST(SweepSpecTest, BaseCase4IsTable1Case4) {
  const SweepSpec spec = Parse("name = \"x\"\n[base]\ncase = \"4\"\n");
  ASSERT_EQ(spec.cases.size(), 1u);
  EXPECT_TRUE(spec.axes.empty());
  EXPECT_TRUE(spec.cases[0].axis_values.empty());
  const sim::SimulationParams paper = sim::PaperCase("4");
  ASSERT_EQ(spec.cases[0].spec.simulation.sta.spring_m.size(), 1u);
  ASSERT_EQ(spec.cases[0].spec.simulation.sta.rotation_rad.size(), 1u);
  ExpectSameSimulation(spec.cases[0].spec.simulation, paper);
  ExpectSameOptions(spec.cases[0].spec.options, pipeline::DefaultOptionsFor(paper));
  EXPECT_EQ(spec.cases[0].ValueText("rotation_amplitude_deg"), "5");
}

TEST(SweepSpecTest, CanonicalTextAndId) {
  const SweepSpec spec = Parse("name = \"x\"\n");
  const SweepCase& c = spec.cases.at(0);
  const std::string expected =
      "sta_shape=spring(),rotation();spring_amplitude_m=0;rotation_amplitude_deg=0;"
      "sta_frequency_scale=1;link_length_m=0.4;release_angle_deg=90;duration_s=25.12;"
      "sample_rate_hz=100;gravity_m_s2=9.8065;acc_noise_m_s2=" +
      io::FormatExact(0.0076) + ";gyr_noise_rad_s=" + io::FormatExact(2.75e-5) +
      ";noise_scale=1;cutoff_hz=6;filter_order=4;window_s=0;post_low_pass=true;"
      "post_cutoff_hz=6;frame_ridge_s2=" +
      io::FormatExact(1e-2) + ";frame_max_iterations=100;vmm_fd_step_m=" + io::FormatExact(1e-6) +
      ";vmm_max_iterations=100;som_max_iterations=200;";
  EXPECT_EQ(c.canonical, expected);
  std::uint64_t h = 14695981039346656037ULL;  // FNV-1a 64, independently
  for (unsigned char ch : expected) h = (h ^ ch) * 1099511628211ULL;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(sim::Mix64(h)));
  EXPECT_EQ(c.case_id, hex);

  const SweepSpec four = Parse("name = \"x\"\n[base]\ncase = \"4\"\n");
  EXPECT_NE(four.cases[0].canonical.find("sta_shape=spring(1*sin(0.25*t)),rotation(1*sin(0.5*t));"
                                         "spring_amplitude_m=0.03;rotation_amplitude_deg=5;"),
            std::string::npos)
      << four.cases[0].canonical;
}

TEST(SweepSpecTest, EqualPhysicsGivesEqualIds) {
  const SweepSpec a = Parse("name = \"a\"\n[base]\ncase = \"2\"\n");
  const SweepSpec b =
      Parse("name = \"b\"\nseed = 7\n[base]\ncase = \"1\"\nspring_amplitude_m = 0.03\n");
  EXPECT_EQ(a.cases[0].canonical, b.cases[0].canonical);
  EXPECT_EQ(a.cases[0].case_id, b.cases[0].case_id);
  ExpectSameSimulation(a.cases[0].spec.simulation, b.cases[0].spec.simulation);
  EXPECT_NE(a.spec_hash, b.spec_hash);

  // The same case inside a grid with other axes, integer spelling included.
  const SweepSpec g =
      Parse("name = \"g\"\n[grid]\nnoise_scale = [0.5, 1]\ncase = [\"3\", \"2\"]\n");
  ASSERT_EQ(g.cases.size(), 4u);
  EXPECT_EQ(g.cases[3].axis_values.at("case"), "2");
  EXPECT_EQ(g.cases[3].axis_values.at("noise_scale"), "1");
  EXPECT_EQ(g.cases[3].case_id, a.cases[0].case_id);

  // No STA at all: the case's shape and the frequency scale do not matter.
  const SweepSpec none = Parse(
      "name = \"n\"\n[base]\ncase = \"5\"\nspring_amplitude_m = 0\n"
      "rotation_amplitude_deg = -0.0\nsta_frequency_scale = 3\n");
  EXPECT_EQ(none.cases[0].case_id, Parse("name = \"x\"\n").cases[0].case_id);
}

TEST(SweepSpecTest, ChangedParameterChangesId) {
  const std::string base_id = Parse("name = \"x\"\n[base]\ncase = \"4\"\n").cases[0].case_id;
  for (const char* extra :
       {"cutoff_hz = 5.0", "noise_scale = 2", "post_low_pass = false", "filter_order = 2",
        "sta_frequency_scale = 2.0", "sample_rate_hz = 200", "release_angle_deg = -90"}) {
    const SweepSpec s = Parse(std::string("name = \"x\"\n[base]\ncase = \"4\"\n") + extra + "\n");
    EXPECT_NE(s.cases[0].case_id, base_id) << extra;
  }
}

TEST(SweepSpecTest, AngleDrivenStaReachesTheCaseAndKeepsDefaultIdsAlone) {
  const std::string plain = Parse("name = \"x\"\n[base]\ncase = \"4\"\n").cases[0].case_id;
  // At their default (0) the angle-driven coefficients are not part of the identity.
  EXPECT_EQ(
      Parse("name = \"x\"\n[base]\ncase = \"4\"\nangle_sta_spring_cos1_m = 0.0\n").cases[0].case_id,
      plain);
  const SweepSpec s = Parse(
      "name = \"x\"\n[base]\ncase = \"4\"\nangle_sta_across_sin2_m = 0.004\n"
      "angle_sta_rotation_cos1_deg = 3\n[grid]\nangle_sta_spring_cos1_m = [0.005, 0.01]\n");
  ASSERT_EQ(s.cases.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const sim::StaModel& sta = s.cases[i].spec.simulation.sta;
    EXPECT_EQ(sta.spring_by_angle_m.cos[0], i == 0 ? 0.005 : 0.01);
    EXPECT_EQ(sta.across_by_angle_m.sin[1], 0.004);
    EXPECT_DOUBLE_EQ(sta.rotation_by_angle_rad.cos[0], 3.0 * std::numbers::pi / 180.0);
    // Case 4's STA in time stands beside it.
    ExpectSameSimulation(s.cases[i].spec.simulation, sim::PaperCase("4"));
    EXPECT_NE(s.cases[i].case_id, plain);
  }
  EXPECT_NE(s.cases[0].case_id, s.cases[1].case_id);
  EXPECT_REJECTED("name = \"x\"\n[base]\nangle_sta_rotation_sin3_deg = 91\n",
                  "t.toml:3:31: key 'base.angle_sta_rotation_sin3_deg': |value| must be <= 90");
  // Half the link: 0.15 + 0.06 m over 0.2 m.
  EXPECT_NE(ErrorOf("name = \"x\"\n[base]\nangle_sta_spring_cos1_m = 0.15\n"
                    "angle_sta_spring_sin3_m = -0.06\n")
                .find("angle-driven spring STA reaches 0.21 m"),
            std::string::npos);
  // The spherical pendulum follows its link's swing angle (sim/spherical.h (S15)-(S17)): every
  // series reaches its sensor, the slide across as its own series.
  const sim::SphericalSensorParams ball =
      Parse(
          "name = \"x\"\n[base]\nmechanism = \"spherical\"\nangle_sta_spring_cos1_m = 0.01\n"
          "angle_sta_across_sin2_m = 0.004\nangle_sta_rotation_cos3_deg = 2\n")
          .cases[0]
          .spec.simulation.SphericalCase()
          .sensor;
  EXPECT_EQ(ball.spring_by_angle_m.cos[0], 0.01);
  EXPECT_EQ(ball.across_by_angle_m.sin[1], 0.004);
  EXPECT_DOUBLE_EQ(ball.rotation_by_angle_rad.cos[2], 2.0 * std::numbers::pi / 180.0);
  EXPECT_EQ(ball.translation_m[1].size(), 0u);       // case 1: no STA in time
  EXPECT_EQ(ball.swing_angle, sim::SwingAngle::kZ);  // the default, the planar angle
  const std::string base_id =
      Parse("name = \"x\"\n[base]\nmechanism = \"spherical\"\n").cases[0].case_id;
  const SweepSpec swing = Parse(
      "name = \"x\"\n[base]\nmechanism = \"spherical\"\n[grid]\n"
      "angle_sta_angle = [\"swing_z\", \"swing_x\"]\n");
  EXPECT_EQ(swing.cases[0].spec.simulation.SphericalCase().sensor.swing_angle, sim::SwingAngle::kZ);
  EXPECT_EQ(swing.cases[1].spec.simulation.SphericalCase().sensor.swing_angle, sim::SwingAngle::kX);
  EXPECT_EQ(swing.cases[0].case_id, base_id);  // at its default, not part of the identity
  EXPECT_NE(swing.cases[1].case_id, base_id);
  EXPECT_REJECTED(
      "name = \"x\"\n[base]\nmechanism = \"spherical\"\nangle_sta_angle = \"swing_y\"\n",
      "t.toml:4:19: key 'base.angle_sta_angle': unknown value 'swing_y'; did you mean "
      "'swing_z'?; valid values are swing_z, swing_x");
  EXPECT_REJECTED("name = \"x\"\n[base]\nangle_sta_angle = \"swing_x\"\n",
                  "t.toml:3:19: key 'base.angle_sta_angle': applies to mechanism spherical or arm "
                  "only; this case's mechanism is planar");
  // Its slide along the link is held to half the mount's distance |p0| (0.181 m), not the link's.
  EXPECT_NE(ErrorOf("name = \"x\"\n[base]\nmechanism = \"spherical\"\n"
                    "angle_sta_spring_cos1_m = 0.15\nangle_sta_spring_sin3_m = -0.04\n")
                .find("angle-driven spring STA reaches 0.19 m (the sum of its coefficients' "
                      "magnitudes), over half the mount's distance from the joint (0.180901 m)"),
            std::string::npos);
  // The double pendulum follows its elbow angle.
  const SweepSpec two = Parse(
      "name = \"x\"\n[base]\nmechanism = \"double_pendulum\"\nangle_sta_spring_cos1_m = 0.01\n");
  EXPECT_EQ(
      two.cases[0].spec.simulation.DoublePendulumCase().mount.distal_sta.spring_by_angle_m.cos[0],
      0.01);
}

TEST(SweepSpecTest, WobbleReachesTheCaseAndKeepsDefaultIdsAlone) {
  const std::string plain = Parse("name = \"x\"\n[base]\ncase = \"4\"\n").cases[0].case_id;
  // Off by default (gain 0), and at its defaults not part of the identity.
  EXPECT_EQ(
      Parse("name = \"x\"\n[base]\ncase = \"4\"\nwobble_radial_gain = 0.0\n").cases[0].case_id,
      plain);
  EXPECT_FALSE(Parse("name = \"x\"\n").cases[0].spec.simulation.wobble.active());
  const SweepSpec s = Parse(
      "name = \"x\"\n[base]\ncase = \"4\"\nwobble_radial_frequency_hz = 3\n"
      "wobble_radial_damping_ratio = 0.2\nwobble_tangential_frequency_hz = 5\n"
      "wobble_tangential_damping_ratio = 0.1\nwobble_tangential_gain = 0.5\n"
      "[grid]\nwobble_radial_gain = [1.0, 2.0]\n");
  ASSERT_EQ(s.cases.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const sim::WobbleModel& w = s.cases[i].spec.simulation.wobble;
    EXPECT_EQ(w.radial, (sim::WobbleAxis{3.0, 0.2, i == 0 ? 1.0 : 2.0}));
    EXPECT_EQ(w.tangential, (sim::WobbleAxis{5.0, 0.1, 0.5}));
    ExpectSameSimulation(s.cases[i].spec.simulation, sim::PaperCase("4"));  // STA in time kept
    EXPECT_NE(s.cases[i].case_id, plain);
  }
  EXPECT_NE(s.cases[0].case_id, s.cases[1].case_id);
  EXPECT_REJECTED("name = \"x\"\n[base]\nwobble_radial_damping_ratio = -0.1\n",
                  "t.toml:3:31: key 'base.wobble_radial_damping_ratio': must be >= 0 (got -0.1)");
  EXPECT_REJECTED("name = \"x\"\n[base]\nwobble_tangential_gain = -1\n",
                  "t.toml:3:26: key 'base.wobble_tangential_gain': must be >= 0 (got -1)");
  // A gain without its frequency, refused at the gain's key.
  EXPECT_REJECTED("name = \"x\"\n[base]\nwobble_radial_gain = 1\n",
                  "t.toml:3:22: key 'base.wobble_radial_gain': wobble_radial_gain = 1 needs "
                  "wobble_radial_frequency_hz > 0 (got 0)");
  EXPECT_REJECTED(
      "name = \"x\"\n[base]\nwobble_tangential_gain = 1\n[grid]\n"
      "wobble_tangential_frequency_hz = [2.0, 0.0]\n",
      "t.toml:3:26: key 'base.wobble_tangential_gain': wobble_tangential_gain = 1 needs "
      "wobble_tangential_frequency_hz > 0 (got 0) (grid point 1, wobble_tangential_frequency_hz "
      "= 0)");
  // The spherical pendulum's sensor gets it too.
  const SweepSpec ball = Parse(
      "name = \"x\"\n[base]\nmechanism = \"spherical\"\nwobble_tangential_frequency_hz = 4\n"
      "wobble_tangential_gain = 0.3\n");
  EXPECT_EQ(ball.cases[0].spec.simulation.SphericalCase().sensor.wobble.tangential,
            (sim::WobbleAxis{4.0, 0.0, 0.3}));
  // The double pendulum gives it to both IMUs.
  const SweepSpec two = Parse(
      "name = \"x\"\n[base]\nmechanism = \"double_pendulum\"\nwobble_radial_frequency_hz = 3\n"
      "wobble_radial_gain = 0.5\n");
  const sim::TwoSensorMount mount = two.cases[0].spec.simulation.DoublePendulumCase().mount;
  EXPECT_EQ(mount.proximal_wobble.radial, (sim::WobbleAxis{3.0, 0.0, 0.5}));
  EXPECT_EQ(mount.distal_wobble.radial, (sim::WobbleAxis{3.0, 0.0, 0.5}));
}

TEST(SweepSpecTest, OverridesReachTheCase) {
  const SweepSpec s = Parse(
      "name = \"x\"\n[base]\ncase = \"5hz\"\nrotation_amplitude_deg = 4\n"
      "sta_frequency_scale = 2\ngravity_m_s2 = 9\nfilter_order = 2\nwindow_s = 1.5\n"
      "sample_rate_hz = 200\n");
  const CaseSpec& c = s.cases[0].spec;
  const sim::StaModel expected = [] {
    sim::PaperSta sta = sim::PaperCaseSta("5hz");
    sta.rotation.amplitude = 4.0 * std::numbers::pi / 180.0;
    return sim::ToStaModel(sta, 2.0);
  }();
  sim::SimulationParams want = sim::PaperCase("5hz");
  want.sta = expected;
  want.pendulum.gravity_m_s2 = 9.0;
  want.sample_rate_hz = 200.0;
  ExpectSameSimulation(c.simulation, want);
  EXPECT_EQ(c.options.gravity_m_s2, 9.0);
  EXPECT_EQ(c.options.prep.filter_order, 2);
  EXPECT_EQ(c.options.post.filter_order, 2);
  EXPECT_EQ(c.options.post.window_s, 1.5);
}

TEST(SweepSpecTest, ReplicateSeeds) {
  const std::string id = Parse("name = \"x\"\n").cases[0].case_id;
  EXPECT_NE(ReplicateSeed(1, id, 0), ReplicateSeed(1, id, 1));
  EXPECT_NE(ReplicateSeed(1, id, 0), ReplicateSeed(2, id, 0));
  EXPECT_EQ(ReplicateSeed(1, id, 1), sim::DeriveSeed(1, "case/" + id + "/replicate/1"));
}

TEST(SweepSpecTest, ParametersAddedLaterLeaveEarlierCaseIdsAlone) {
  // integrator_max_steps came after ids were published: at its default it is
  // not part of the identity (the committed Table 1 report, seeded from case
  // ids, checks the earlier ids themselves).
  const std::string plain = Parse("name = \"x\"\n").cases[0].case_id;
  EXPECT_EQ(Parse("name = \"x\"\n[base]\nintegrator_max_steps = 100000\n").cases[0].case_id, plain);
  EXPECT_NE(Parse("name = \"x\"\n[base]\nintegrator_max_steps = 5000\n").cases[0].case_id, plain);
  EXPECT_REJECTED("name = \"x\"\n[base]\nintegrator_max_steps = 0\n",
                  "t.toml:3:24: key 'base.integrator_max_steps': must be >= 1 (got 0)");
}

TEST(SweepSpecTest, ScreeningParametersReachEveryMethodAndKeepDefaultIdsAlone) {
  const std::string plain = Parse("name = \"x\"\n").cases[0].case_id;
  EXPECT_EQ(Parse("name = \"x\"\n[base]\nnon_viable = \"keep\"\nframe_weighting = \"none\"\n")
                .cases[0]
                .case_id,
            plain);
  const SweepSpec screened = Parse(
      "name = \"x\"\n[base]\nframe_weighting = \"informativeness\"\n[grid]\n"
      "non_viable = [\"keep\", \"hold\", \"gap\"]\n");
  ASSERT_EQ(screened.cases.size(), 3u);
  EXPECT_EQ(screened.cases[1].spec.options.viability.policy, estimate::NonViablePolicy::kHold);
  EXPECT_EQ(screened.cases[2].spec.options.viability.policy, estimate::NonViablePolicy::kGap);
  EXPECT_EQ(screened.cases[0].spec.options.weighting, estimate::FrameWeighting::kInformativeness);
  EXPECT_NE(screened.cases[0].case_id, plain);
  EXPECT_EQ(Parse("name = \"x\"\n[base]\nwindowed_som_window_s = 0.0\n").cases[0].case_id, plain);
  EXPECT_EQ(Parse("name = \"x\"\n[base]\nwindowed_som_window_s = 2.5\n")
                .cases[0]
                .spec.options.windowed_som.window_s,
            2.5);
  EXPECT_REJECTED("name = \"x\"\n[base]\nnon_viable = \"drop\"\n",
                  "t.toml:3:14: key 'base.non_viable': unknown value 'drop'; valid values are "
                  "keep, hold, gap");
  EXPECT_REJECTED("name = \"x\"\n[base]\nframe_weighting = \"informative\"\n",
                  "t.toml:3:19: key 'base.frame_weighting': unknown value 'informative'; did you "
                  "mean 'informativeness'?");
}

TEST(SweepSpecTest, SensorErrorParametersReachTheSimulationAndKeepDefaultIdsAlone) {
  const std::string plain = Parse("name = \"x\"\n").cases[0].case_id;
  EXPECT_EQ(Parse("name = \"x\"\n[base]\ngyr_bias_rad_s = 0.0\njitter_s = 0\n").cases[0].case_id,
            plain);
  const SweepSpec spec = Parse(
      "name = \"x\"\n[base]\nacc_scale_factor = 0.01\nbias_correlation_time_s = 30\n"
      "gyr_quantum_rad_s = 0.001\njitter_s = 1e-4\n[grid]\ngyr_bias_rad_s = [0.0, 0.02]\n");
  ASSERT_EQ(spec.cases.size(), 2u);
  const sim::SensorErrorParams& e = spec.cases[1].spec.simulation.errors;
  EXPECT_EQ(e.gyr.bias, 0.02);
  EXPECT_EQ(e.acc.scale_factor, 0.01);
  EXPECT_EQ(e.gyr.quantum, 0.001);
  EXPECT_EQ(e.acc.bias_correlation_time_s, 30.0);
  EXPECT_EQ(e.gyr.bias_correlation_time_s, 30.0);
  EXPECT_EQ(e.jitter_s, 1e-4);
  EXPECT_EQ(spec.cases[0].spec.simulation.errors.gyr.bias, 0.0);
  EXPECT_NE(spec.cases[0].case_id, spec.cases[1].case_id);
  EXPECT_REJECTED("name = \"x\"\n[base]\nacc_bias_m_s2 = -1\n",
                  "t.toml:3:17: key 'base.acc_bias_m_s2': must be >= 0 (got -1)");
  // The simulation's own check (jitter within a tenth of the sample step)
  // catches what the registry cannot.
  EXPECT_REJECTED("name = \"x\"\n[base]\njitter_s = 0.01\n", "t.toml:1:1: key 'case': jitter_s");
}

TEST(SweepSpecTest, MechanismsAndTheirOwnParameters) {
  const std::string plain = Parse("name = \"x\"\n").cases[0].case_id;
  EXPECT_EQ(Parse("name = \"x\"\n[base]\nmechanism = \"planar\"\nobservability = \"auto\"\n")
                .cases[0]
                .case_id,
            plain);
  const SweepSpec spec = Parse(
      "name = \"x\"\n[base]\nmechanism = \"spherical\"\nsta_rotation_axis = \"oblique\"\n"
      "spherical_tilt_deg = 45\n[grid]\nsta_translation_axis = [\"link\", \"across\"]\n");
  ASSERT_EQ(spec.cases.size(), 2u);
  const sim::Scenario& s = spec.cases[1].spec.simulation;
  EXPECT_EQ(s.mechanism, sim::Mechanism::kSpherical);
  EXPECT_EQ(s.sta_translation_axis, Vec3::UnitX());
  EXPECT_NEAR(s.sta_rotation_axis.norm(), 1.0, 1e-15);
  EXPECT_NEAR(s.spherical.initial_rotation.x(), std::numbers::pi / 4.0, 1e-15);
  const sim::Scenario d =
      Parse(
          "name = \"x\"\n[base]\nmechanism = \"double_pendulum\"\ndistal_distance_m = 0.3\n"
          "double_release_scale = 0.5\n")
          .cases[0]
          .spec.simulation;
  EXPECT_TRUE(d.two_sensor());
  EXPECT_EQ(d.mount.distal_distance_m, 0.3);
  EXPECT_NEAR(d.double_pendulum.initial_theta2_rad, 50.0 * std::numbers::pi / 180.0, 1e-15);
  // A mechanism's own parameter on another mechanism would be ignored:
  // refused, at its key, naming both.
  EXPECT_REJECTED("name = \"x\"\n[base]\nspherical_tilt_deg = 30\n",
                  "t.toml:3:22: key 'base.spherical_tilt_deg': applies to mechanism spherical "
                  "only; this case's mechanism is planar");
  EXPECT_REJECTED(
      "name = \"x\"\n[base]\nmechanism = \"spherical\"\n[grid]\n"
      "link_length_m = [0.3, 0.4]\n",
      "t.toml:5:18: key 'grid.link_length_m': applies to mechanism planar only; this "
      "case's mechanism is spherical (grid point 0, link_length_m = 0.3)");
  // The arm reads the ball joint's STA axes and swing angle (both IMUs), and its elbow's own.
  const SweepSpec arm = Parse(
      "name = \"x\"\n[base]\nmechanism = \"arm\"\nsta_translation_axis = \"across\"\n"
      "angle_sta_angle = \"swing_x\"\nelbow_flexion_amplitude_deg = 10\n"
      "[grid]\nelbow_second_amplitude_deg = [0, 20]\nelbow_flexion_frequency_hz = [0.6, 0.0]\n");
  ASSERT_EQ(arm.cases.size(), 4u);
  const sim::Scenario& a = arm.cases[1].spec.simulation;
  EXPECT_TRUE(a.two_sensor());
  EXPECT_EQ(a.sta_translation_axis, Vec3::UnitX());
  EXPECT_EQ(a.ArmCase().proximal.swing_angle, sim::SwingAngle::kX);
  EXPECT_EQ(a.ArmCase().distal.swing_angle, sim::SwingAngle::kX);
  EXPECT_NEAR(a.arm.flexion_amplitude_rad, 10.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_EQ(a.arm.flexion_frequency_hz, 0.0);
  EXPECT_EQ(a.arm.second_amplitude_rad, 0.0);  // the hinge
  EXPECT_EQ(arm.cases[0].spec.simulation.arm.flexion_frequency_hz, 0.6);
  EXPECT_NEAR(arm.cases[3].spec.simulation.arm.second_amplitude_rad,
              20.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_EQ(arm.cases[3].spec.simulation.arm.flexion_frequency_hz, 0.0);
  // Its default elbow is no part of a case's identity.
  EXPECT_EQ(Parse("name = \"x\"\n[base]\nmechanism = \"arm\"\nelbow_flexion_frequency_hz = 0.6\n"
                  "elbow_second_amplitude_deg = 12\n")
                .cases[0]
                .case_id,
            Parse("name = \"x\"\n[base]\nmechanism = \"arm\"\n").cases[0].case_id);
  EXPECT_REJECTED(
      "name = \"x\"\n[base]\nmechanism = \"double_pendulum\"\n"
      "sta_rotation_axis = \"link\"\n",
      "t.toml:4:21: key 'base.sta_rotation_axis': applies to mechanism spherical or "
      "arm only; this case's mechanism is double_pendulum");
  EXPECT_REJECTED("name = \"x\"\n[base]\nelbow_flexion_amplitude_deg = 5\n",
                  "t.toml:3:31: key 'base.elbow_flexion_amplitude_deg': applies to mechanism arm "
                  "only; this case's mechanism is planar");
  EXPECT_REJECTED(
      "name = \"x\"\n[base]\nmechanism = \"spherical\"\n[grid]\n"
      "elbow_second_amplitude_deg = [0, 5]\n",
      "t.toml:5:31: key 'grid.elbow_second_amplitude_deg': applies to mechanism arm only; this "
      "case's mechanism is spherical (grid point 0, elbow_second_amplitude_deg = 0)");
  EXPECT_REJECTED("name = \"x\"\n[base]\nmechanism = \"arm\"\nelbow_second_amplitude_deg = -1\n",
                  "t.toml:4:30: key 'base.elbow_second_amplitude_deg': must be >= 0 (got -1)");
  EXPECT_REJECTED(
      "name = \"x\"\n[base]\nmechanism = \"arm\"\nwobble_radial_gain = 1\n"
      "wobble_radial_frequency_hz = 3\n",
      "t.toml:1:1: key 'case': the arm mechanism has no wobbling mass");
  EXPECT_REJECTED("name = \"x\"\n[base]\nmechanism = \"spherica\"\n",
                  "t.toml:3:13: key 'base.mechanism': unknown value 'spherica'; did you mean "
                  "'spherical'?");
  EXPECT_REJECTED("name = \"x\"\n[base]\nsta_rotation_axis = \"diagonal\"\n",
                  "t.toml:3:21: key 'base.sta_rotation_axis': unknown value 'diagonal'");
  // The double pendulum's mount is checked against its links.
  EXPECT_REJECTED(
      "name = \"x\"\n[base]\nmechanism = \"double_pendulum\"\n"
      "distal_distance_m = 0.5\n",
      "t.toml:1:1: key 'case': ");
}

TEST(SweepSpecTest, MethodsReachEveryCaseWithoutChangingIds) {
  const SweepSpec plain = Parse("name = \"x\"\n[grid]\ncase = [\"1\", \"4\"]\n");
  const SweepSpec paper =
      Parse("name = \"x\"\nmethods = [\"paper\"]\n[grid]\ncase = [\"1\", \"4\"]\n");
  EXPECT_EQ(paper.spec_hash, plain.spec_hash);  // no further methods: the hash of old
  const SweepSpec with = Parse(
      "name = \"x\"\nmethods = [\"batch\", \"windowed_som\"]\n[grid]\ncase = [\"1\", \"4\"]\n");
  EXPECT_EQ(with.methods, (std::vector<pipeline::Method>{pipeline::Method::kWindowedSom,
                                                         pipeline::Method::kBatch}));
  EXPECT_EQ(with.methods_line, 2);
  EXPECT_NE(with.spec_hash, plain.spec_hash);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(with.cases[i].case_id, plain.cases[i].case_id);  // same seeds
    EXPECT_EQ(with.cases[i].spec.options.methods, with.methods);
  }
  // Setting them afterwards (sweep --methods) gives the same spec.
  SweepSpec set = plain;
  SetMethods(set, with.methods);
  EXPECT_EQ(set.spec_hash, with.spec_hash);
  EXPECT_EQ(set.cases[1].spec.options.methods, with.methods);
  EXPECT_REJECTED("name = \"x\"\nmethods = [\"batch\", \"bach\"]\n",
                  "t.toml:2:21: key 'methods': unknown method 'bach'; did you mean 'batch'?");
  EXPECT_REJECTED("name = \"x\"\nmethods = [1]\n",
                  "t.toml:2:12: key 'methods': expected a method name, got an integer");
  EXPECT_REJECTED("name = \"x\"\nmethods = \"batch\"\n",
                  "t.toml:2:11: key 'methods': expected an array of method names, got a string");
  EXPECT_REJECTED("name = \"x\"\nmethods = []\n",
                  "t.toml:2:11: key 'methods': the method list is empty");
}

// toml++ 3.3.0 as Debian ships it reaches __builtin_unreachable on a
// non-ASCII character where it expects whitespace (marzer/tomlplusplus#190);
// jcsweep compiles it patched (cmake/TomlPlusPlus.cmake): a parse error. (GCC's
// code for the unpatched parser happens to give one too; the asan preset's
// UBSan, which instruments the header-only parser, is what would catch the
// unreachable being reached.)
TEST(SweepSpecTest, NonAsciiWhereWhitespaceBelongsIsAParseError) {
  for (const char* text :
       {"name = \"x\"\xC2\xA7\n", "name = \"x\"\n\xE2\x82\xAC = 1\n", "name\xC2\xA0= \"x\"\n"}) {
    const std::string message = ErrorOf(text);
    EXPECT_EQ(message.rfind("t.toml:", 0), 0u) << message;
  }
}

TEST(SweepSpecTest, RejectsWithPositions) {
  EXPECT_REJECTED("name = \"x\"\nseed = \n", "t.toml:2:");  // TOML syntax
  EXPECT_REJECTED("seed = 1\n", "t.toml:1:1: key 'name': is required");
  EXPECT_REJECTED("name = \"x\"\nsed = 1\n",
                  "t.toml:2:1: key 'sed': unknown key; did you mean 'seed'?");
  EXPECT_REJECTED("name = \"x\"\n[base]\nsample_rat_hz = 1\n",
                  "t.toml:3:1: key 'base.sample_rat_hz': unknown parameter; did you mean "
                  "'sample_rate_hz'?");
  EXPECT_REJECTED("name = \"x\"\n[grid]\ncutoff = [1]\n",
                  "t.toml:3:1: key 'grid.cutoff': unknown parameter; did you mean 'cutoff_hz'?");
  EXPECT_REJECTED("name = \"x\"\n[base]\nzzz = 1\n",
                  "t.toml:3:1: key 'base.zzz': unknown parameter");
  EXPECT_EQ(ErrorOf("name = \"x\"\n[base]\nzzz = 1\n").find("did you mean"), std::string::npos);
  EXPECT_REJECTED("name = \"x\"\n[base]\nsample_rate_hz = \"100\"\n",
                  "t.toml:3:18: key 'base.sample_rate_hz': expected a number, got a string");
  EXPECT_REJECTED("name = \"x\"\n[base]\nfilter_order = 4.0\n",
                  "t.toml:3:16: key 'base.filter_order': expected an integer, got a float");
  EXPECT_REJECTED("name = \"x\"\n[base]\npost_low_pass = 1\n",
                  "t.toml:3:17: key 'base.post_low_pass': expected a boolean");
  EXPECT_REJECTED("name = \"x\"\n[base]\ncutoff_hz = [5.0]\n",
                  "t.toml:3:13: key 'base.cutoff_hz': expected a single value");
  EXPECT_REJECTED("name = \"x\"\n[grid]\ncutoff_hz = 5.0\n",
                  "t.toml:3:13: key 'grid.cutoff_hz': a grid axis must be an array");
  EXPECT_REJECTED("name = \"x\"\n[grid]\ncutoff_hz = []\n",
                  "t.toml:3:13: key 'grid.cutoff_hz': axis is empty");
  EXPECT_REJECTED(
      "name = \"x\"\n[grid]\ncutoff_hz = [4.0, 5.0, 4]\n",
      "t.toml:3:24: key 'grid.cutoff_hz': duplicate value 4 (first at line 3, column 14)");
  EXPECT_REJECTED("name = \"x\"\n[grid]\nnoise_scale = [1.0,\n  -2.0]\n",
                  "t.toml:4:3: key 'grid.noise_scale': must be >= 0 (got -2)");
  EXPECT_REJECTED("name = \"x\"\n[base]\nsample_rate_hz = -100.0\n",
                  "t.toml:3:18: key 'base.sample_rate_hz': must be > 0 (got -100)");
  EXPECT_REJECTED("name = \"x\"\n[base]\nduration_s = 0\n",
                  "t.toml:3:14: key 'base.duration_s': must be >= 2 (got 0)");
  EXPECT_REJECTED("name = \"x\"\n[base]\ncase = \"6\"\n",
                  "t.toml:3:8: key 'base.case': unknown paper case '6'");
  EXPECT_REJECTED("name = \"x\"\n[base]\ncutoff_hz = nan\n",
                  "t.toml:3:13: key 'base.cutoff_hz': must be finite");
  EXPECT_REJECTED("name = \"x\"\nreplicates = 0\n",
                  "t.toml:2:14: key 'replicates': must be in [1, ");
  EXPECT_REJECTED("name = \"x\"\nseed = -1\n", "t.toml:2:8: key 'seed': must be >= 0");
  EXPECT_REJECTED("name = \"x\"\nseed = 1.0\n", "t.toml:2:8: key 'seed': expected an integer");
  EXPECT_REJECTED("name = \"x\"\n[base]\ncutoff_hz = 5.0\n[grid]\ncutoff_hz = [4.0]\n",
                  "t.toml:5:1: key 'grid.cutoff_hz': is set in both [base] (line 3) and [grid]");
  EXPECT_REJECTED("name = \"x\"\n[base]\nlink_length_m = 0.05\ncase = \"2\"\n",
                  "t.toml:3:17: key 'base.link_length_m': spring_amplitude_m = 0.03 m exceeds half "
                  "the link length");
  EXPECT_REJECTED("name = \"x\"\n[base]\npost_cutoff_hz = 50\n",
                  "t.toml:3:18: key 'base.post_cutoff_hz': post_cutoff_hz = 50 Hz is at or above "
                  "the Nyquist frequency 50 Hz of sample_rate_hz = 100");
}

TEST(SweepSpecTest, NyquistIsCheckedOnEveryGridPoint) {
  const std::string text =
      "name = \"x\"\n"
      "[grid]\n"
      "sample_rate_hz = [1000, 100]\n"
      "cutoff_hz = [6, 60]\n";
  EXPECT_EQ(ErrorOf(text),
            "t.toml:4:17: key 'grid.cutoff_hz': cutoff_hz = 60 Hz is at or above the Nyquist "
            "frequency 50 Hz of sample_rate_hz = 100 (grid point 3, sample_rate_hz = 100, "
            "cutoff_hz = 60)");
  // Each value is fine somewhere; only the combination fails.
  EXPECT_EQ(ErrorOf("name = \"x\"\n[grid]\nsample_rate_hz = [1000, 100]\ncutoff_hz = [6, 40]\n"),
            "");
}

// Found by tests/fuzz/spec_fuzz: integer parameters were narrowed to int
// unchecked, so filter_order = 2^32 + 2 passed its <= 20 check and ran as
// order 2 under the case id of 4294967298, and iteration counts of 2^32 or
// more wrapped (to 0, or to negative values).
TEST(SweepSpecTest, IntegersBeyondIntAreRejectedNotWrapped) {
  EXPECT_EQ(ErrorOf("name = \"x\"\n[base]\nfilter_order = 4294967298\n"),
            "t.toml:3:16: key 'base.filter_order': must be <= 20 (got 4294967298)");
  EXPECT_EQ(ErrorOf("name = \"x\"\n[grid]\nframe_max_iterations = [100, 4294967297]\n"),
            "t.toml:3:30: key 'grid.frame_max_iterations': must be <= 100000 "
            "(got 4294967297)");
  EXPECT_EQ(ErrorOf("name = \"x\"\n[base]\nvmm_max_iterations = 2147483648\n"),
            "t.toml:3:22: key 'base.vmm_max_iterations': must be <= 10000 (got 2147483648)");
  EXPECT_EQ(ErrorOf("name = \"x\"\n[base]\nsom_max_iterations = -4294967295\n"),
            "t.toml:3:22: key 'base.som_max_iterations': must be >= 1 (got -4294967295)");
  // The bounds are the stages' own: the largest they accept passes.
  const SweepSpec largest = Parse("name = \"x\"\n[base]\nsom_max_iterations = 100000\n");
  EXPECT_EQ(largest.cases[0].spec.options.som.max_iterations, 100000);
  EXPECT_EQ(largest.cases[0].ValueText("som_max_iterations"), "100000");
}

TEST(SweepSpecTest, IntegersAreAcceptedForFloats) {
  const SweepSpec s = Parse("name = \"x\"\n[base]\nsample_rate_hz = 200\n");
  EXPECT_EQ(s.cases[0].spec.simulation.sample_rate_hz, 200.0);
}

TEST(SweepSpecTest, MissingFileIsASpecError) {
  EXPECT_THROW(LoadSweepSpec("/nonexistent/spec.toml"), SpecError);
}

}  // namespace
}  // namespace jcsweep::sweep
