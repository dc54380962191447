// `jcsweep gate THRESHOLDS.toml DIR` as CI meets it: exit 0 and the table
// when every bound holds, 1 when one fails, 2 for a bad thresholds file or
// a missing summary.csv. The summaries are written here, not by a sweep.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "run_command.h"

namespace jcsweep::testing {
namespace {

bool Contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// A sweep of sweeps/table1.toml, as the runner summarises it (1 replicate;
// values of reports/table1).
constexpr const char* kTable1Summary =
    "case_id,case,method,metric,n,n_failed,mean,std,min,max,ci95_low,ci95_high\n"
    "0000000000000001,1,sfo,rmse_mm,1,0,0.18,,0.18,0.18,,\n"
    "0000000000000001,1,som,rmse_mm,1,0,0.05,,0.05,0.05,,\n"
    "0000000000000002,2,sfo,rmse_mm,1,0,0.35,,0.35,0.35,,\n"
    "0000000000000002,2,sfo,r_y,1,0,0.99995,,0.99995,0.99995,,\n"
    "0000000000000002,2,sfo,rmse_ratio_to_som,1,0,0.0167,,0.0167,0.0167,,\n"
    "0000000000000002,2,som,rmse_mm,1,0,21.22,,21.22,21.22,,\n"
    "0000000000000002,2,batch,rmse_mm,1,0,0.100,,0.100,0.100,,\n"
    "0000000000000002,2,batch,r_y,1,0,0.99999,,0.99999,0.99999,,\n"
    "0000000000000003,3,sfo,rmse_mm,1,0,7.31,,7.31,7.31,,\n"
    "0000000000000003,3,sfo,r_x,1,0,0.976,,0.976,0.976,,\n"
    "0000000000000003,3,sfo,rmse_ratio_to_som,1,0,0.296,,0.296,0.296,,\n"
    "0000000000000003,3,som,rmse_mm,1,0,24.67,,24.67,24.67,,\n"
    "0000000000000003,3,batch,rmse_mm,1,0,0.099,,0.099,0.099,,\n"
    "0000000000000003,3,batch,r_x,1,0,1.000,,1.000,1.000,,\n"
    "0000000000000003,3,batch,r_y,1,0,0.988,,0.988,0.988,,\n"
    "0000000000000004,4,sfo,rmse_mm,1,0,7.31,,7.31,7.31,,\n"
    "0000000000000004,4,sfo,r_x,1,0,0.976,,0.976,0.976,,\n"
    "0000000000000004,4,sfo,r_y,1,0,0.992,,0.992,0.992,,\n"
    "0000000000000004,4,sfo,rmse_ratio_to_som,1,0,0.225,,0.225,0.225,,\n"
    "0000000000000004,4,som,rmse_mm,1,0,32.55,,32.55,32.55,,\n"
    "0000000000000004,4,batch,rmse_mm,1,0,0.106,,0.106,0.106,,\n"
    "0000000000000004,4,batch,r_x,1,0,1.000,,1.000,1.000,,\n"
    "0000000000000004,4,batch,r_y,1,0,1.000,,1.000,1.000,,\n"
    "0000000000000005,5,sfo,rmse_mm,1,0,1.31,,1.31,1.31,,\n"
    "0000000000000001,1,gravity_batch,rmse_mm,1,0,0.041,,0.041,0.041,,\n"
    "0000000000000002,2,gravity_batch,rmse_mm,1,0,0.101,,0.101,0.101,,\n"
    "0000000000000003,3,gravity_batch,rmse_mm,1,0,0.106,,0.106,0.106,,\n"
    "0000000000000004,4,gravity_batch,rmse_mm,1,0,0.099,,0.099,0.099,,\n"
    "0000000000000005,5,gravity_batch,rmse_mm,1,0,0.267,,0.267,0.267,,\n"
    "0000000000000006,5hz,gravity_batch,rmse_mm,1,0,1.778,,1.778,1.778,,\n"
    "0000000000000006,5hz,batch,rmse_mm,1,0,3.740,,3.740,3.740,,\n"
    "0000000000000006,5hz,batch,r_x,1,0,0.971,,0.971,0.971,,\n"
    "0000000000000006,5hz,batch,r_y,1,0,0.966,,0.966,0.966,,\n"
    "0000000000000006,5hz,sfo,rmse_mm,1,0,6.31,,6.31,6.31,,\n"
    "0000000000000006,5hz,sfo,r_x,1,0,0.847,,0.847,0.847,,\n"
    "0000000000000006,5hz,sfo,r_y,1,0,0.928,,0.928,0.928,,\n"
    "0000000000000006,5hz,sfo,rmse_ratio_to_som,1,0,0.449,,0.449,0.449,,\n"
    "0000000000000006,5hz,som,rmse_mm,1,0,14.04,,14.04,14.04,,\n";

// The output line that starts with `prefix`, or "".
std::string LineOf(const std::string& output, const std::string& prefix) {
  const std::size_t at = output.find("\n" + prefix);
  if (at == std::string::npos) return "";
  return output.substr(at + 1, output.find('\n', at + 1) - at - 1);
}

std::filesystem::path SweepDir(const std::string& name, const std::string& summary) {
  const auto dir = FreshDir(name);
  std::ofstream(dir / "summary.csv") << summary;
  return dir;
}

std::string Shipped() { return (SourceDir() / "sweeps/gates/table1.toml").string(); }

TEST(GateCliTest, ShippedTable1GatesPassWithExit0AndPrintTheTable) {
  const auto dir = SweepDir("gate_pass", kTable1Summary);
  const CommandResult r = RunJcsweep("gate " + Shipped() + " " + dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(r.output.starts_with("gate ")) << r.output;
  const std::string som = LineOf(r.output, "SOM RMSE within 3 % of 21.22 mm ");
  EXPECT_TRUE(Contains(som, " case=2 ") && Contains(som, " mean som rmse_mm ") &&
              Contains(som, " 21.22 ") && Contains(som, " in [20.5834, 21.8566] ") &&
              som.ends_with(" PASS"))
      << r.output;
  EXPECT_TRUE(Contains(r.output, "SFO r_x >= 0.78")) << r.output;
  EXPECT_FALSE(Contains(r.output, "FAIL")) << r.output;
  EXPECT_TRUE(r.output.ends_with("\n36 passed, 0 failed\n")) << r.output;
}

TEST(GateCliTest, AFailedBoundGivesExit1) {
  // SFO in case 1 just over its 0.30 mm bound; case 5hz's SOM row lost.
  std::string summary = kTable1Summary;
  summary.replace(summary.find(",0.18,,0.18,0.18,,"), 18, ",0.29,,0.31,0.31,,");
  summary.erase(summary.find("0000000000000006,5hz,som"));
  const auto dir = SweepDir("gate_fail", summary);
  const CommandResult r = RunJcsweep("gate " + Shipped() + " " + dir.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const std::string sfo = LineOf(r.output, "SFO RMSE <= 0.30 mm ");
  EXPECT_TRUE(Contains(sfo, " case=1 ") && Contains(sfo, " max sfo rmse_mm ") &&
              Contains(sfo, " 0.31 ") && sfo.ends_with(" FAIL"))  // the max, not the mean
      << r.output;
  EXPECT_TRUE(LineOf(r.output, "SOM RMSE within 5 % of 13.85 mm ")
                  .ends_with(" FAIL: no matching grid point"))
      << r.output;
  EXPECT_TRUE(r.output.ends_with("\n34 passed, 2 failed\n")) << r.output;
}

TEST(GateCliTest, MissingValuesFailUnlessAllowed) {
  const auto dir =
      SweepDir("gate_missing",
               "case_id,noise_scale,method,metric,n,n_failed,mean,std,min,max,ci95_low,ci95_high\n"
               "00000000000000aa,1,sfo,rmse_mm,2,0,7.3,0.1,7.2,7.4,6.4,8.2\n"
               "00000000000000bb,100,sfo,rmse_mm,0,2,,,,,,\n");
  const auto gates = dir / "gates.toml";
  const std::string gate =
      "[[gate]]\nmethod = \"sfo\"\nmetric = \"rmse_mm\"\nmax = 8\n"
      "where = { noise_scale = [0, 100] }\n";
  std::ofstream(gates) << gate;
  const CommandResult strict = RunJcsweep("gate " + gates.string() + " " + dir.string());
  EXPECT_EQ(strict.exit_code, 1) << strict.output;
  EXPECT_TRUE(Contains(strict.output, "missing")) << strict.output;
  EXPECT_TRUE(Contains(strict.output, "1 passed, 1 failed")) << strict.output;
  std::ofstream(gates) << gate << "allow_missing = true\n";
  const CommandResult allowed = RunJcsweep("gate " + gates.string() + " " + dir.string());
  EXPECT_EQ(allowed.exit_code, 0) << allowed.output;
  EXPECT_TRUE(Contains(allowed.output, "2 passed, 0 failed")) << allowed.output;
}

TEST(GateCliTest, BadInputsGiveExit2WithFileLineAndColumn) {
  const auto dir = SweepDir("gate_bad", kTable1Summary);
  const auto gates = dir / "gates.toml";
  auto run = [&](const std::string& text) {
    std::ofstream(gates) << text;
    return RunJcsweep("gate " + gates.string() + " " + dir.string());
  };
  const std::string ok = "[[gate]]\nmethod = \"sfo\"\nmetric = \"rmse_mm\"\nmax = 1\n";
  const struct {
    std::string text;
    std::string message;
  } cases[] = {
      {ok + ok + "[[gate]]\nmethod = \"sfo\"\nmetric = \"rmse_nm\"\nmax = 1\n",
       ":11:10: key 'gate[3].metric': unknown metric 'rmse_nm'"},
      {ok + "where = { cas = \"1\" }\n",
       ":5:11: key 'gate[1].where.cas': " + (dir / "summary.csv").string() +
           " has no column 'cas'"},
      {"[[gate]]\nmethod = \"sfo\"\nmetric = \"rmse_mm\"\nmin = 2\nmax = 1\n",
       ":4:7: key 'gate[1].min': min = 2 is greater than max = 1"},
      {"[[gate]]\nmethod = \"sfo\"\n metric = \n", ":3:"},  // TOML syntax
  };
  for (const auto& c : cases) {
    const CommandResult r = run(c.text);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_TRUE(Contains(r.output, "jcsweep: error: " + gates.string() + c.message)) << r.output;
  }

  std::ofstream(gates) << ok;
  const auto empty = FreshDir("gate_no_summary");
  const CommandResult missing = RunJcsweep("gate " + gates.string() + " " + empty.string());
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_TRUE(Contains(missing.output, (empty / "summary.csv").string() + ": cannot open the file"))
      << missing.output;

  const auto broken =
      SweepDir("gate_broken_summary", std::string(kTable1Summary) + "0000000000000007,5hz,sfo\n");
  const CommandResult malformed = RunJcsweep("gate " + gates.string() + " " + broken.string());
  EXPECT_EQ(malformed.exit_code, 2) << malformed.output;
  EXPECT_TRUE(Contains(malformed.output,
                       (broken / "summary.csv").string() + ":40: expected 12 cells, got 3"))
      << malformed.output;

  const CommandResult no_dir = RunJcsweep("gate " + gates.string());
  EXPECT_EQ(no_dir.exit_code, 2) << no_dir.output;
  EXPECT_TRUE(Contains(no_dir.output, "DIR")) << no_dir.output;
}

}  // namespace
}  // namespace jcsweep::testing
