#include "sweep/gate.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <zlib.h>

namespace jcsweep::sweep {
namespace {

std::filesystem::path SourceDir() { return JCSWEEP_SOURCE_DIR; }

std::vector<Gate> Parse(const std::string& text) { return ParseGates(text, "t.toml"); }

// The GateError message of `f`, or "" when it succeeds.
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const GateError& e) {
    return e.what();
  }
  return "";
}

std::string ParseError(const std::string& text) {
  return ErrorOf([&] { Parse(text); });
}

constexpr const char* kHeader =
    "case_id,case,noise_scale,method,metric,n,n_failed,mean,std,min,max,ci95_low,ci95_high\n";

// Two cases x two noise scales, 3 replicates; case 4 at noise 10 lost every
// r_y replicate.
const std::string kSummary =
    std::string(kHeader) +
    "00000000000000a1,2,1,sfo,rmse_mm,3,0,0.36,0.01,0.35,0.37,0.34,0.38\n"
    "00000000000000a1,2,1,som,rmse_mm,3,0,21.22,0.02,21.2,21.25,21.17,21.27\n"
    "00000000000000a2,2,10,sfo,rmse_mm,3,0,0.9,0.1,0.8,1.2,0.65,1.15\n"
    "00000000000000b1,4,1,sfo,rmse_mm,3,0,7.31,0.01,7.3,7.32,7.29,7.33\n"
    "00000000000000b1,4,1,sfo,r_y,3,0,0.992,0.001,0.991,0.993,0.99,0.994\n"
    "00000000000000b2,4,10,sfo,rmse_mm,2,1,8.5,0.5,8,9,4,13\n"
    "00000000000000b2,4,10,sfo,r_y,0,3,,,,,,\n";

SummaryTable Summary(const std::string& text = kSummary) {
  return ParseSummaryCsv(text, "out/summary.csv");
}

GateReport Evaluate(const std::string& gates, const std::string& summary = kSummary) {
  return EvaluateGates(Parse(gates), Summary(summary));
}

std::string Gate1(const std::string& body) {
  return "[[gate]]\nmethod = \"sfo\"\nmetric = \"rmse_mm\"\n" + body;
}

TEST(GateTest, LoadsEveryKeyWithDefaults) {
  const std::vector<Gate> gates = Parse(
      "[[gate]]\n"
      "name = \"SFO RMSE, case 1\"\n"
      "method = \"sfo\"\n"
      "metric = \"rmse_ratio_to_som\"\n"
      "statistic = \"max\"\n"
      "max = 0.30\n"
      "min = 0\n"
      "allow_missing = true\n"
      "where = { case = \"1\", noise_scale = 10, spring_amplitude_m = [0.01, 0.03] }\n"
      "[[gate]]\n"
      "method = \"som\"\n"
      "metric = \"r_x\"\n"
      "min = 0.9\n");
  ASSERT_EQ(gates.size(), 2u);
  const Gate& g = gates[0];
  EXPECT_EQ(g.index, 1);
  EXPECT_EQ(g.Label(), "SFO RMSE, case 1");
  EXPECT_EQ(g.metric, "rmse_ratio_to_som");
  EXPECT_EQ(g.statistic, Statistic::kMax);
  EXPECT_EQ(g.max, 0.30);
  EXPECT_EQ(g.min, 0.0);
  EXPECT_TRUE(g.allow_missing);
  EXPECT_EQ(g.BoundText(), "in [0, 0.3]");
  ASSERT_EQ(g.where.size(), 3u);  // in file order
  EXPECT_EQ(g.where[0].column, "case");
  EXPECT_EQ(g.where[0].kind, WhereCondition::Kind::kText);
  EXPECT_EQ(g.where[0].location, "t.toml:9:11");
  EXPECT_EQ(g.where[1].kind, WhereCondition::Kind::kNumber);
  EXPECT_EQ(g.where[2].kind, WhereCondition::Kind::kRange);
  EXPECT_EQ(g.where[2].key, "gate[1].where.spring_amplitude_m");
  const Gate& h = gates[1];
  EXPECT_EQ(h.Label(), "gate[2]: som r_x");
  EXPECT_EQ(h.statistic, Statistic::kMean);
  EXPECT_FALSE(h.max.has_value());
  EXPECT_FALSE(h.allow_missing);
  EXPECT_TRUE(h.where.empty());
  EXPECT_EQ(h.BoundText(), ">= 0.9");
}

TEST(GateTest, RejectsEveryMistakeWithFileLineColumnAndKey) {
  const std::string ok = "[[gate]]\nmethod = \"sfo\"\nmetric = \"rmse_mm\"\nmax = 1\n";
  struct Case {
    std::string text;
    std::string message;
  };
  const Case cases[] = {
      {"[[gate]\n", "t.toml:1:8: "},  // TOML syntax
      {"", "t.toml:1:1: key 'gate': no [[gate]] entries"},
      {"gate = []\n", "t.toml:1:8: key 'gate': no [[gate]] entries"},
      {"[gate]\nmethod = \"sfo\"\n",
       "t.toml:1:1: key 'gate': expected [[gate]] tables, got a table"},
      {"gates = 1\n", "t.toml:1:1: key 'gates': unknown key; did you mean 'gate'?"},
      {ok + "[[gate]]\nmethod = \"sfo\"\nmetric = \"rmse_mm\"\nmax = 1\nmetrc = \"r_x\"\n",
       "t.toml:9:1: key 'gate[2].metrc': unknown key; did you mean 'metric'?"},
      {ok + "alow_missing = true\n",
       "t.toml:5:1: key 'gate[1].alow_missing': unknown key; did you mean 'allow_missing'?"},
      {"[[gate]]\nmetric = \"rmse_mm\"\nmax = 1\n",
       "t.toml:1:1: key 'gate[1].method': is required (sfo | sfo_unfiltered | som | "
       "windowed_som | batch | batch_rigid | gravity_batch | two_sensor_som | two_sensor_sfo | "
       "two_sensor_batch | two_sensor_gravity_batch)"},
      {"[[gate]]\nmethod = \"som\"\nmax = 1\n", "t.toml:1:1: key 'gate[1].metric': is required"},
      {"[[gate]]\nmethod = \"sf\"\n",
       "t.toml:2:10: key 'gate[1].method': unknown method 'sf'; expected one of sfo, "
       "sfo_unfiltered, som, windowed_som, batch, batch_rigid, gravity_batch, two_sensor_som, "
       "two_sensor_sfo, two_sensor_batch, two_sensor_gravity_batch, sta; did you mean 'sfo'?"},
      {ok + ok + ok + "metric = \"rmse\"\n", "t.toml:13:10: "},  // a duplicate key is a TOML error
      {"[[gate]]\nmethod = \"sfo\"\nmetric = \"rmse\"\nmax = 1\n",
       "t.toml:3:10: key 'gate[1].metric': unknown metric 'rmse'; expected one of rmse_mm, r_x, "
       "r_y, r_z, sd_mm, coverage95, z_rms, rmse_ratio_to_som, proximal_rmse_mm, proximal_sd_mm, "
       "proximal_coverage95, proximal_z_rms, rms_mm, "
       "confounded_mm, identifiable_rms_mm; did you mean 'rmse_mm'?"},
      {"[[gate]]\nmethod = \"sfo\"\nmetric = \"coverage95\"\nmin = 0.9\n",
       "t.toml:3:10: key 'gate[1].metric': coverage95 is defined for the methods that state "
       "intervals only (som, windowed_som, batch, batch_rigid, gravity_batch, two_sensor_som, "
       "two_sensor_batch, two_sensor_gravity_batch; got 'sfo')"},
      {"[[gate]]\nmethod = \"som\"\nmetric = \"rmse_ratio_to_som\"\nmax = 1\n",
       "t.toml:3:10: key 'gate[1].metric': rmse_ratio_to_som is defined for method 'sfo' only"},
      {"[[gate]]\nmethod = \"batch\"\nmetric = \"proximal_rmse_mm\"\nmax = 1\n",
       "t.toml:3:10: key 'gate[1].metric': proximal_rmse_mm is defined for the two-sensor methods "
       "only (got 'batch')"},
      {"[[gate]]\nmethod = \"batch\"\nmetric = \"proximal_coverage95\"\nmin = 0.9\n",
       "t.toml:3:10: key 'gate[1].metric': proximal_coverage95 is defined for the two-sensor "
       "methods only (got 'batch')"},
      {"[[gate]]\nmethod = \"two_sensor_sfo\"\nmetric = \"proximal_z_rms\"\nmax = 2\n",
       "t.toml:3:10: key 'gate[1].metric': proximal_z_rms is defined for the methods that state "
       "intervals only (som, windowed_som, batch, batch_rigid, gravity_batch, two_sensor_som, "
       "two_sensor_batch, two_sensor_gravity_batch; got 'two_sensor_sfo')"},
      {ok + "statistic = \"median\"\n",
       "t.toml:5:13: key 'gate[1].statistic': unknown statistic 'median'; expected one of mean, "
       "max, min"},
      {ok + "statistic = 1\n",
       "t.toml:5:13: key 'gate[1].statistic': expected a string, got an integer"},
      {Gate1(""), "t.toml:1:1: key 'gate[1]': needs a bound: max and/or min"},
      {Gate1("max = \"0.3\"\n"), "t.toml:4:7: key 'gate[1].max': expected a number, got a string"},
      {Gate1("max = inf\n"), "t.toml:4:7: key 'gate[1].max': must be finite (got inf)"},
      {Gate1("min = nan\n"), "t.toml:4:7: key 'gate[1].min': must be finite"},
      {Gate1("max = 1\nmin = 2\n"),
       "t.toml:5:7: key 'gate[1].min': min = 2 is greater than max = 1"},
      {Gate1("max = 1\nname = 3\n"),
       "t.toml:5:8: key 'gate[1].name': expected a string, got an integer"},
      {Gate1("max = 1\nallow_missing = \"yes\"\n"),
       "t.toml:5:17: key 'gate[1].allow_missing': expected a boolean, got a string"},
      {Gate1("max = 1\nwhere = \"case=1\"\n"), "t.toml:5:9: key 'gate[1].where': expected a table"},
      {Gate1("max = 1\nwhere = { case = true }\n"),
       "t.toml:5:18: key 'gate[1].where.case': expected a string, a number or a [lo, hi] range, "
       "got a boolean"},
      {Gate1("max = 1\nwhere = { noise_scale = [10, 1] }\n"),
       "t.toml:5:25: key 'gate[1].where.noise_scale': range [10, 1] has lo > hi"},
      {Gate1("max = 1\nwhere = { noise_scale = [1, 2, 3] }\n"),
       "t.toml:5:25: key 'gate[1].where.noise_scale': a range must be [lo, hi], two finite "
       "numbers"},
      {Gate1("max = 1\nwhere = { noise_scale = [1, \"2\"] }\n"),
       "t.toml:5:25: key 'gate[1].where.noise_scale': a range must be [lo, hi]"},
      {Gate1("max = 1\nwhere = { noise_scale = [1, inf] }\n"),
       "t.toml:5:25: key 'gate[1].where.noise_scale': a range must be [lo, hi]"},
      {Gate1("max = 1\nwhere = { noise_scale = -inf }\n"),
       "t.toml:5:25: key 'gate[1].where.noise_scale': must be finite"},
      {"[[gate]]\nmethod = \"sfo\"\nmetric = \"rms_mm\"\nmax = 1\n",
       "t.toml:3:10: key 'gate[1].metric': rms_mm is defined for method 'sta' only (got "
       "'sfo')"},
      {"[[gate]]\nmethod = \"sta\"\nmetric = \"rmse_mm\"\nmax = 1\n",
       "t.toml:3:10: key 'gate[1].metric': method 'sta' has the metrics rms_mm, confounded_mm "
       "and identifiable_rms_mm only (got 'rmse_mm')"},
      {ok + "where_any = {}\n", "t.toml:5:13: key 'gate[1].where_any': needs at least one key"},
      {ok + "over_grid = \"all\"\n",
       "t.toml:5:13: key 'gate[1].over_grid': unknown over_grid 'all'; expected one of each, "
       "mean, median"},
      {ok + "reference = \"som\"\n",
       "t.toml:5:13: key 'gate[1].reference': expected a table, e.g. { method = \"batch\", "
       "metric = \"rmse_mm\" }, got a string"},
      {ok + "reference = { method = \"som\" }\n",
       "t.toml:5:13: key 'gate[1].reference': needs both method and metric"},
      {ok + "reference = { method = \"som\", metric = \"rmse_mm\", ofset = 1 }\n",
       "t.toml:5:51: key 'gate[1].reference.ofset': unknown key; did you mean 'offset'?"},
      {ok + "reference = { method = \"som\", metric = \"rmse_mm\", offset = \"1\" }\n",
       "t.toml:5:60: key 'gate[1].reference.offset': expected a number, got a string"},
      {ok + "reference = { method = \"sfo\", metric = \"confounded_mm\" }\n",
       "t.toml:5:40: key 'gate[1].reference.metric': confounded_mm is defined for method "
       "'sta' only (got 'sfo')"},
      {ok + "reference = { method = \"batc\", metric = \"rmse_mm\" }\n",
       "t.toml:5:24: key 'gate[1].reference.method': unknown method 'batc'"},
  };
  for (const Case& c : cases) {
    const std::string message = ParseError(c.text);
    EXPECT_EQ(message.substr(0, c.message.size()), c.message) << c.text;
  }
  EXPECT_EQ(ErrorOf([] { LoadGates("/nonexistent/g.toml"); }),
            "/nonexistent/g.toml:1:1: cannot open the file");
}

TEST(GateTest, ReadsSummaryCsv) {
  const SummaryTable t = Summary();
  EXPECT_EQ(t.parameters, (std::vector<std::string>{"case", "noise_scale"}));
  ASSERT_EQ(t.rows.size(), 7u);
  const SummaryRow& r = t.rows[5];
  EXPECT_EQ(r.line, 7);
  EXPECT_EQ(r.case_id, "00000000000000b2");
  EXPECT_EQ(r.parameters, (std::vector<std::string>{"4", "10"}));
  EXPECT_EQ(r.method, "sfo");
  EXPECT_EQ(r.n, 2);
  EXPECT_EQ(r.n_failed, 1);
  EXPECT_EQ(r.Cell(Statistic::kMean), "8.5");
  EXPECT_EQ(r.Cell(Statistic::kMin), "8");
  EXPECT_EQ(r.Cell(Statistic::kMax), "9");
  EXPECT_EQ(r.ci95_high, "13");
  EXPECT_EQ(t.rows[6].mean, "");
  // No axis columns, CRLF line ends and a quoted cell are fine too.
  const SummaryTable bare = Summary(
      "case_id,method,metric,n,n_failed,mean,std,min,max,ci95_low,ci95_high\r\n"
      "0123456789abcdef,\"sfo\",rmse_mm,1,0,7.31,,7.31,7.31,,\r\n");
  EXPECT_TRUE(bare.parameters.empty());
  ASSERT_EQ(bare.rows.size(), 1u);
  EXPECT_EQ(bare.rows[0].method, "sfo");
  EXPECT_EQ(bare.rows[0].ci95_high, "");
}

TEST(GateTest, RejectsMalformedSummaryWithFileAndLine) {
  const std::string row = "0123456789abcdef,4,1,sfo,rmse_mm,1,0,7.31,,7.31,7.31,,\n";
  struct Case {
    std::string text;
    std::string message;
  };
  const Case cases[] = {
      {"", "out/summary.csv:1: empty file"},
      {"case,method\n", "out/summary.csv:1: expected the header case_id,<parameters...>,method,"},
      {"case_id,case,case,method,metric,n,n_failed,mean,std,min,max,ci95_low,ci95_high\n",
       "out/summary.csv:1: parameter column 2 'case' is empty or not unique"},
      {kHeader + row + "0123456789abcdef,4,1,sfo,rmse_mm,1,0,7.31\n",
       "out/summary.csv:3: expected 13 cells, got 8"},
      {kHeader + row + "0123456789ABCDEF,4,1,sfo,r_x,1,0,1,,1,1,,\n",
       "out/summary.csv:3: case_id '0123456789ABCDEF' is not 16 hex digits"},
      {kHeader + std::string("0123456789abcdef,4,1,sfo,rmse_mm,one,0,7.31,,7.31,7.31,,\n"),
       "out/summary.csv:2: column 'n': 'one' is not a count"},
      {kHeader + std::string("0123456789abcdef,4,1,sfo,rmse_mm,1,-1,7.31,,7.31,7.31,,\n"),
       "out/summary.csv:2: column 'n_failed': '-1' is not a count"},
      {kHeader + std::string("0123456789abcdef,4,1,sfo,rmse_mm,1,0,7.31,,7.31x,7.31,,\n"),
       "out/summary.csv:2: column 'min': '7.31x' is not a finite number"},
      {kHeader + std::string("0123456789abcdef,4,1,,rmse_mm,1,0,7.31,,7.31,7.31,,\n"),
       "out/summary.csv:2: empty method or metric"},
      {kHeader + std::string("0123456789abcdef,4,1,\"sfo,rmse_mm,1,0,7.31,,7.31,7.31,,\n"),
       "out/summary.csv:2: unterminated quoted cell"},
      {kHeader + row + "\n" + row,
       "out/summary.csv:4: duplicate row for case=4 noise_scale=1, sfo rmse_mm (first at line 2)"},
  };
  for (const Case& c : cases) {
    const std::string message = ErrorOf([&] { Summary(c.text); });
    EXPECT_EQ(message.substr(0, c.message.size()), c.message) << c.text;
  }
  // Grid points with the same physics share a case_id, not their axis values.
  EXPECT_EQ(Summary(kHeader + row + "0123456789abcdef,4,1.0,sfo,rmse_mm,1,0,7.31,,7.31,7.31,,\n")
                .rows.size(),
            2u);
  EXPECT_EQ(ErrorOf([] { ReadSummaryCsv("/nonexistent/summary.csv"); }),
            "/nonexistent/summary.csv: cannot open the file");
}

// (gate, grid point, value, passed) of each report row.
std::vector<std::string> Lines(const GateReport& report) {
  std::vector<std::string> out;
  for (const GateResult& r : report.rows) {
    out.push_back(r.point + " " + r.value + " " + (r.passed ? "PASS" : "FAIL"));
  }
  return out;
}

TEST(GateTest, WhereSelectsByTextNumberAndRange) {
  using V = std::vector<std::string>;
  struct Case {
    std::string where;
    V lines;
  };
  const Case cases[] = {
      {"", V{"case=2 noise_scale=1 0.36 PASS", "case=2 noise_scale=10 0.9 PASS",
             "case=4 noise_scale=1 7.31 FAIL", "case=4 noise_scale=10 8.5 FAIL"}},
      {"where = { case = \"2\" }\n",
       V{"case=2 noise_scale=1 0.36 PASS", "case=2 noise_scale=10 0.9 PASS"}},
      {"where = { case = 4 }\n",  // a number matches the cell read as a number
       V{"case=4 noise_scale=1 7.31 FAIL", "case=4 noise_scale=10 8.5 FAIL"}},
      {"where = { noise_scale = 10.0 }\n",
       V{"case=2 noise_scale=10 0.9 PASS", "case=4 noise_scale=10 8.5 FAIL"}},
      {"where = { noise_scale = \"10.0\" }\n", V{"- - FAIL"}},  // text is compared as written
      {"where = { noise_scale = [0.5, 1] }\n",                  // inclusive
       V{"case=2 noise_scale=1 0.36 PASS", "case=4 noise_scale=1 7.31 FAIL"}},
      {"where = { case = \"2\", noise_scale = [1, 100] }\n",
       V{"case=2 noise_scale=1 0.36 PASS", "case=2 noise_scale=10 0.9 PASS"}},
      {"where = { case_id = \"00000000000000b1\" }\n", V{"case=4 noise_scale=1 7.31 FAIL"}},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(Lines(Evaluate(Gate1("max = 1\n" + c.where))), c.lines) << c.where;
  }
}

TEST(GateTest, StatisticSelectsMeanMaxOrMin) {
  const std::string where = "where = { case = \"2\", noise_scale = 10 }\n";
  // mean 0.9, min 0.8, max 1.2
  EXPECT_EQ(Lines(Evaluate(Gate1("max = 1\n" + where))),
            std::vector<std::string>{"case=2 noise_scale=10 0.9 PASS"});
  EXPECT_EQ(Lines(Evaluate(Gate1("statistic = \"max\"\nmax = 1\n" + where))),
            std::vector<std::string>{"case=2 noise_scale=10 1.2 FAIL"});
  EXPECT_EQ(Lines(Evaluate(Gate1("statistic = \"min\"\nmin = 0.85\n" + where))),
            std::vector<std::string>{"case=2 noise_scale=10 0.8 FAIL"});
  EXPECT_EQ(Lines(Evaluate(Gate1("statistic = \"min\"\nmin = 0.8\nmax = 0.8\n" + where))),
            std::vector<std::string>{"case=2 noise_scale=10 0.8 PASS"});  // inclusive
}

TEST(GateTest, MissingValueFailsUnlessAllowed) {
  const std::string gate = "[[gate]]\nmethod = \"sfo\"\nmetric = \"r_y\"\nmin = 0.99\n";
  const GateReport report = Evaluate(gate);
  EXPECT_EQ(Lines(report), (std::vector<std::string>{"case=4 noise_scale=1 0.992 PASS",
                                                     "case=4 noise_scale=10 missing FAIL"}));
  EXPECT_EQ(report.rows[1].note, "no value (n = 0)");
  EXPECT_EQ(report.rows[1].replicates, "0 (3 failed)");
  EXPECT_EQ(report.passed, 1);
  EXPECT_EQ(report.failed, 1);
  const GateReport allowed = Evaluate(gate + "allow_missing = true\n");
  EXPECT_EQ(allowed.failed, 0);
  EXPECT_EQ(allowed.rows[1].note, "no value (n = 0), allowed");
}

TEST(GateTest, AGateMatchingNothingFails) {
  for (const std::string& gate :
       {std::string("[[gate]]\nmethod = \"som\"\nmetric = \"r_x\"\nmin = 0\n"),
        Gate1("max = 1\nwhere = { case = \"5hz\" }\n")}) {
    const GateReport report = Evaluate(gate);
    ASSERT_EQ(report.rows.size(), 1u);
    EXPECT_FALSE(report.rows[0].passed);
    EXPECT_EQ(report.rows[0].note, "no matching grid point");
    EXPECT_EQ(report.failed, 1);
  }
  // An empty summary matches nothing either.
  EXPECT_EQ(Evaluate(Gate1("max = 1\n"), kHeader).failed, 1);
}

// Three grid points of a sweep with a gravity batch, a batch and what the data determine; the
// third point lost its batch value.
const std::string kRatioSummary =
    "case_id,angle_sta_m,method,metric,n,n_failed,mean,std,min,max,ci95_low,ci95_high\n"
    "00000000000000c1,0.01,gravity_batch,rmse_mm,5,0,1,0,1,1,1,1\n"
    "00000000000000c1,0.01,batch,rmse_mm,5,0,2,0,2,2,2,2\n"
    "00000000000000c1,0.01,sta,confounded_mm,5,0,0.5,0,0.5,0.5,0.5,0.5\n"
    "00000000000000c2,0.02,gravity_batch,rmse_mm,5,0,2,0,2,2,2,2\n"
    "00000000000000c2,0.02,batch,rmse_mm,5,0,4,0,4,4,4,4\n"
    "00000000000000c2,0.02,sta,confounded_mm,5,0,3.5,0,3.5,3.5,3.5,3.5\n"
    "00000000000000c3,0.03,gravity_batch,rmse_mm,5,0,9,0,9,9,9,9\n"
    "00000000000000c3,0.03,batch,rmse_mm,5,5,,,,,,\n"
    "00000000000000c3,0.03,sta,confounded_mm,5,0,2.5,0,2.5,2.5,2.5,2.5\n";

std::string GravityGate(const std::string& body) {
  return "[[gate]]\nmethod = \"gravity_batch\"\nmetric = \"rmse_mm\"\n" + body;
}

TEST(GateTest, AReferenceBoundsTheRatioAtEachGridPoint) {
  const std::string batch = "reference = { method = \"batch\", metric = \"rmse_mm\" }\n";
  const GateReport report = Evaluate(GravityGate("max = 0.5\n" + batch), kRatioSummary);
  EXPECT_EQ(Lines(report),
            (std::vector<std::string>{"angle_sta_m=0.01 0.5 PASS", "angle_sta_m=0.02 0.5 PASS",
                                      "angle_sta_m=0.03 missing FAIL"}));
  EXPECT_EQ(report.rows[2].note, "no reference value");
  EXPECT_EQ(report.rows[0].statistic, "mean gravity_batch rmse_mm / (batch rmse_mm)");
  // 1 / (0.5 + 0.5), 2 / (3.5 + 0.5), 9 / (2.5 + 0.5).
  const std::string sta =
      "reference = { method = \"sta\", metric = \"confounded_mm\", offset = 0.5 }\n";
  EXPECT_EQ(Lines(Evaluate(GravityGate("max = 1\n" + sta), kRatioSummary)),
            (std::vector<std::string>{"angle_sta_m=0.01 1 PASS", "angle_sta_m=0.02 0.5 PASS",
                                      "angle_sta_m=0.03 3 FAIL"}));
  // An offset that leaves nothing to divide by is a missing value, not a division by zero.
  const GateReport zero =
      Evaluate(GravityGate("max = 1\nreference = { method = \"sta\", metric = \"confounded_mm\", "
                           "offset = -0.5 }\nwhere = { angle_sta_m = 0.01 }\n"),
               kRatioSummary);
  EXPECT_EQ(Lines(zero), std::vector<std::string>{"angle_sta_m=0.01 missing FAIL"});
  EXPECT_EQ(zero.rows[0].note, "reference + offset = 0 is not positive");
}

TEST(GateTest, OverGridChecksTheSelectedPointsTogether) {
  const std::string batch = "reference = { method = \"batch\", metric = \"rmse_mm\" }\n";
  // Mean with a reference: the ratio of the means, (1 + 2) / (2 + 4), not the mean ratio; the
  // point without a batch value fails the line unless allowed, which leaves it out.
  const GateReport strict =
      Evaluate(GravityGate("max = 0.5\nover_grid = \"mean\"\n" + batch), kRatioSummary);
  EXPECT_EQ(Lines(strict), std::vector<std::string>{"2 grid points missing FAIL"});
  EXPECT_EQ(strict.rows[0].note,
            "1 of 3 grid points without a value (first: angle_sta_m=0.03: no reference value)");
  const GateReport allowed =
      Evaluate(GravityGate("max = 0.5\nover_grid = \"mean\"\nallow_missing = true\n" + batch),
               kRatioSummary);
  EXPECT_EQ(Lines(allowed), std::vector<std::string>{"2 grid points 0.5 PASS"});
  EXPECT_EQ(allowed.rows[0].replicates, "15");  // gravity_batch's runs, all ok
  EXPECT_EQ(allowed.rows[0].statistic,
            "mean over grid of mean gravity_batch rmse_mm / (batch rmse_mm)");
  // Mean without a reference: (1 + 2 + 9) / 3. Median of the ratios 1, 0.5 and 3 (offset 0.5).
  EXPECT_EQ(Lines(Evaluate(GravityGate("max = 4\nover_grid = \"mean\"\n"), kRatioSummary)),
            std::vector<std::string>{"3 grid points 4 PASS"});
  const std::string sta =
      "reference = { method = \"sta\", metric = \"confounded_mm\", offset = 0.5 }\n";
  EXPECT_EQ(
      Lines(Evaluate(GravityGate("max = 0.99\nover_grid = \"median\"\n" + sta), kRatioSummary)),
      std::vector<std::string>{"3 grid points 1 FAIL"});
  // An even count takes the middle two's mean: ratios 1 and 0.5.
  EXPECT_EQ(Lines(Evaluate(GravityGate("max = 1\nover_grid = \"median\"\n" + sta +
                                       "where = { angle_sta_m = [0, 0.02] }\n"),
                           kRatioSummary)),
            std::vector<std::string>{"2 grid points 0.75 PASS"});
  // where_any: a point meeting either condition (and every where key).
  const std::string any = "where_any = { angle_sta_m = 0.01, case_id = \"00000000000000c3\" }\n";
  EXPECT_EQ(Lines(Evaluate(GravityGate("max = 9\n" + any), kRatioSummary)),
            (std::vector<std::string>{"angle_sta_m=0.01 1 PASS", "angle_sta_m=0.03 9 PASS"}));
  EXPECT_EQ(Lines(Evaluate(GravityGate("max = 9\nwhere = { angle_sta_m = [0.02, 1] }\n" + any),
                           kRatioSummary)),
            std::vector<std::string>{"angle_sta_m=0.03 9 PASS"});
  EXPECT_EQ(ErrorOf([&] {
              Evaluate(GravityGate("max = 1\nwhere_any = { angle = 1 }\n"), kRatioSummary);
            }),
            "t.toml:5:15: key 'gate[1].where_any.angle': out/summary.csv has no column 'angle' (it "
            "has case_id, angle_sta_m); did you mean 'angle_sta_m'?");
  // Method "sta" may be gated itself, and a selection of nothing still fails.
  EXPECT_EQ(Lines(Evaluate("[[gate]]\nmethod = \"sta\"\nmetric = \"confounded_mm\"\n"
                           "max = 3\nover_grid = \"median\"\n",
                           kRatioSummary)),
            std::vector<std::string>{"3 grid points 2.5 PASS"});
  EXPECT_EQ(Evaluate(GravityGate("max = 1\nover_grid = \"mean\"\nwhere = { angle_sta_m = 1 }\n"),
                     kRatioSummary)
                .rows[0]
                .note,
            "no matching grid point");
}

TEST(GateTest, WhereOnAColumnTheSummaryLacksIsAnInputError) {
  EXPECT_EQ(ErrorOf([] { Evaluate(Gate1("max = 1\nwhere = { cas = \"2\" }\n")); }),
            "t.toml:5:11: key 'gate[1].where.cas': out/summary.csv has no column 'cas' (it has "
            "case_id, case, noise_scale); did you mean 'case'?");
  EXPECT_NE(ErrorOf([] { Evaluate(Gate1("max = 1\nwhere = { method = \"sfo\" }\n")); }), "");
}

TEST(GateTest, TableListsEveryLineThenTheCounts) {
  const GateReport report = Evaluate(
      "[[gate]]\nname = \"SFO RMSE\"\nmethod = \"sfo\"\nmetric = \"rmse_mm\"\n"
      "statistic = \"max\"\nmax = 1\nwhere = { noise_scale = 1 }\n"
      "[[gate]]\nmethod = \"sfo\"\nmetric = \"r_y\"\nmin = 0.99\nmax = 1\n"
      "[[gate]]\nmethod = \"som\"\nmetric = \"r_x\"\nmin = 0.9\n");
  EXPECT_EQ(report.passed, 2);
  EXPECT_EQ(report.failed, 3);
  EXPECT_EQ(report.Table(),
            "gate              grid point             statistic        value    bound         n"
            "             result\n"
            "SFO RMSE          case=2 noise_scale=1   max sfo rmse_mm  0.37     <= 1          3"
            "             PASS\n"
            "SFO RMSE          case=4 noise_scale=1   max sfo rmse_mm  7.32     <= 1          3"
            "             FAIL\n"
            "gate[2]: sfo r_y  case=4 noise_scale=1   mean sfo r_y     0.992    in [0.99, 1]  3"
            "             PASS\n"
            "gate[2]: sfo r_y  case=4 noise_scale=10  mean sfo r_y     missing  in [0.99, 1]  "
            "0 (3 failed)  FAIL: no value (n = 0)\n"
            "gate[3]: som r_x  -                      mean som r_x     -        >= 0.9        -"
            "             FAIL: no matching grid point\n"
            "2 passed, 3 failed\n");
}

// The shipped Table 1 gates pass on the committed reproduction
// (reports/table1/table1.csv, written by `jcsweep table1 --seed 1`) recast
// as a sweep summary, and each bound bites when its value moves past it.
TEST(GateTest, ShippedTable1GatesPassOnTheCommittedTable1) {
  std::ifstream in(SourceDir() / "reports/table1/table1.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream h(line);
  for (std::string cell; std::getline(h, cell, ',');) header.push_back(cell);
  std::string summary =
      "case_id,case,method,metric,n,n_failed,mean,std,min,max,ci95_low,ci95_high\n";
  int id = 0;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::stringstream s(line);
    for (std::size_t i = 0; i < header.size(); ++i) std::getline(s, row[header[i]], ',');
    char case_id[17];
    std::snprintf(case_id, sizeof case_id, "%016x", ++id);
    auto add = [&](const std::string& method, const std::string& metric, const std::string& v) {
      summary += std::string(case_id) + "," + row["case"] + "," + method + "," + metric + "," +
                 (v.empty() ? "0" : "1") + ",0," + v + ",," + v + "," + v + ",,\n";
    };
    add("sfo", "rmse_mm", row["sfo_rmse_mm"]);
    add("sfo", "r_x", row["sfo_r_x"]);
    add("sfo", "r_y", row["sfo_r_y"]);
    add("sfo", "rmse_ratio_to_som",
        std::to_string(std::stod(row["sfo_rmse_mm"]) / std::stod(row["som_rmse_mm"])));
    add("sfo_unfiltered", "rmse_mm", row["sfo_unfiltered_rmse_mm"]);
    add("som", "rmse_mm", row["som_rmse_mm"]);
    add("batch", "rmse_mm", row["batch_rmse_mm"]);
    add("batch", "r_x", row["batch_r_x"]);
    add("batch", "r_y", row["batch_r_y"]);
    add("gravity_batch", "rmse_mm", row["gravity_batch_rmse_mm"]);
  }
  ASSERT_EQ(id, 6) << "cases 1, 2, 3, 4, 5, 5hz";
  const std::vector<Gate> gates = LoadGates(SourceDir() / "sweeps/gates/table1.toml");
  ASSERT_EQ(gates.size(), 36u);
  const GateReport report = EvaluateGates(gates, Summary(summary));
  EXPECT_EQ(report.failed, 0) << report.Table();
  EXPECT_EQ(report.passed, 36) << report.Table();
  EXPECT_NE(report.Table().find("\n36 passed, 0 failed\n"), std::string::npos);
  for (const Gate& g : gates) {
    // One grid point each, named by case; SOM's bounds bracket the paper.
    ASSERT_EQ(g.where.size(), 1u);
    EXPECT_EQ(g.where[0].column, "case");
    if (g.method == "som") {
      EXPECT_TRUE(g.min && g.max) << g.Label();
    } else {
      EXPECT_EQ(g.statistic, g.max ? Statistic::kMax : Statistic::kMin) << g.Label();
      EXPECT_NE(g.min.has_value(), g.max.has_value()) << g.Label();
    }
  }
}

// The moving-STA gates on the committed reports/moving_sta/summary.csv.gz give what a direct
// computation from the file gives, per mechanism: the ratio of the gravity-tracked batch's to
// the batch's mean RMSE summed over the points with angle-driven STA, and the median over the
// points of its RMSE / (confounded + 0.5) (planar: gravity_batch against batch; the double
// pendulum: their two-sensor forms). Whether they pass is the report's finding
// (reports/moving_sta/README.md), not this test's.
// A gzip file's contents (the committed report's summary is kept compressed).
std::string ReadGzip(const std::filesystem::path& path) {
  gzFile file = gzopen(path.c_str(), "rb");
  if (file == nullptr) throw std::runtime_error("cannot open " + path.string());
  std::string text;
  char buffer[1 << 16];
  int got = 0;
  while ((got = gzread(file, buffer, sizeof buffer)) > 0) text.append(buffer, got);
  const bool ok = got == 0;
  gzclose(file);
  if (!ok) throw std::runtime_error("cannot decompress " + path.string());
  return text;
}

TEST(GateTest, ShippedMovingStaGatesComputeTheirTargetsOnTheCommittedReport) {
  const SummaryTable summary = ParseSummaryCsv(
      ReadGzip(SourceDir() / "reports/moving_sta/summary.csv.gz"), "summary.csv.gz");
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(
        std::find(summary.parameters.begin(), summary.parameters.end(), name) -
        summary.parameters.begin());
  };
  const std::size_t mechanism = column("mechanism");
  const std::size_t angle[] = {column("angle_sta_spring_cos1_m"), column("angle_sta_across_sin2_m"),
                               column("angle_sta_rotation_sin1_deg")};
  ASSERT_LT(angle[2], summary.parameters.size());
  // The two numbers for one mechanism's points: method, its reference and the confounded STA.
  const auto targets = [&](const std::string& which, const std::string& method,
                           const std::string& reference) {
    std::map<std::vector<std::string>, std::map<std::string, double>> points;
    for (const SummaryRow& row : summary.rows) {
      if (row.parameters[mechanism] != which || row.mean.empty()) continue;
      const std::string key = row.method + " " + row.metric;
      if (key == method + " rmse_mm" || key == reference + " rmse_mm" ||
          key == "sta confounded_mm") {
        points[row.parameters][key] = std::stod(row.mean);
      }
    }
    EXPECT_EQ(points.size(), 384u) << which;
    double sum = 0, reference_sum = 0;
    std::vector<double> ratios;
    for (const auto& [parameters, v] : points) {
      EXPECT_EQ(v.size(), 3u) << which;
      ratios.push_back(v.at(method + " rmse_mm") / (v.at("sta confounded_mm") + 0.5));
      bool moving = false;
      for (std::size_t a : angle) moving = moving || std::stod(parameters[a]) != 0.0;
      if (!moving) continue;
      sum += v.at(method + " rmse_mm");
      reference_sum += v.at(reference + " rmse_mm");
    }
    std::sort(ratios.begin(), ratios.end());
    return std::pair{sum / reference_sum, 0.5 * (ratios[191] + ratios[192])};
  };
  const auto planar = targets("planar", "gravity_batch", "batch");
  const auto pair = targets("double_pendulum", "two_sensor_gravity_batch", "two_sensor_batch");
  const std::vector<Gate> gates = LoadGates(SourceDir() / "sweeps/gates/moving_sta.toml");
  ASSERT_EQ(gates.size(), 4u);
  const GateReport report = EvaluateGates(gates, summary);
  ASSERT_EQ(report.rows.size(), 4u);
  const double expected[] = {planar.first, planar.second, pair.first, pair.second};
  for (std::size_t g = 0; g < 4; ++g) {
    // 384 points a mechanism, 32 of them without angle-driven STA
    EXPECT_EQ(report.rows[g].point, g % 2 == 0 ? "352 grid points" : "384 grid points") << g;
    EXPECT_NEAR(std::stod(report.rows[g].value), expected[g], 1e-5) << g;
  }
}

}  // namespace
}  // namespace jcsweep::sweep
