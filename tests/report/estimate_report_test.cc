// What `jcsweep estimate` writes (report/estimate_report.h): the files of a
// segment, in order and in the right folder, tables with one row per frame,
// and the printed lines.
#include "report/estimate_report.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "io/csv.h"
#include "pipeline/table1.h"
#include "report/score_columns.h"
#include "sim/paper_cases.h"

namespace jcsweep::report {
namespace {

std::size_t LineCount(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

struct Estimated {
  io::RecordingFile file;
  std::vector<pipeline::SegmentEstimate> segments;
  pipeline::EstimatorOptions options;
};

Estimated EstimateSegments(std::size_t count, bool truth) {
  Estimated e;
  for (std::size_t s = 0; s < count; ++s) {
    sim::SimulationParams p = sim::PaperCase("4");
    p.duration_s = 4.0;
    e.file.segments.push_back(
        pipeline::RunSimulatedCase(p, pipeline::DefaultOptionsFor(p), s + 1).recording);
    if (!truth) e.file.segments.back().true_r.reset();
    e.file.segment_lines.push_back(2 + 400 * s);
  }
  e.options.methods = {pipeline::Method::kBatch};
  e.segments = pipeline::EstimateRecording({e.file.segments, e.file.segment_lines}, "imu.csv",
                                           nullptr, e.options, pipeline::kDefaultMaxHalfWidthMm,
                                           [](const std::string&) {});
  return e;
}

TEST(EstimateReportTest, ASegmentsFilesAreItsSeriesDiagnosticsSuitabilityAndScores) {
  const Estimated e = EstimateSegments(1, true);
  const EstimateOutput out =
      EstimateFiles(e.file, e.segments[0], e.options, {"keep", "none"}, "dir");
  EXPECT_EQ(out.dir, std::filesystem::path("dir"));
  ASSERT_EQ(out.files.size(), 5u);
  EXPECT_EQ(out.files[0].first, "estimate.csv");
  EXPECT_EQ(out.files[1].first, "diagnostics.csv");
  EXPECT_EQ(out.files[2].first, "suitability.csv");
  EXPECT_EQ(out.files[3].first, "estimate.png");
  EXPECT_EQ(out.files[4].first, "summary.csv");
  EXPECT_EQ(out.files[3].second.substr(0, 8), "\x89PNG\r\n\x1a\n");
  const std::size_t frames = e.file.segments[0].size();
  EXPECT_EQ(LineCount(out.files[0].second), frames + 1);
  EXPECT_EQ(LineCount(out.files[1].second), frames + 1);
  EXPECT_NE(out.files[2].second.find("non_viable_policy,keep\n"), std::string::npos);
  EXPECT_NE(out.files[2].second.find("frames," + std::to_string(frames) + "\n"), std::string::npos);
  // What the data decide: the threshold, the undecided axes (method:axis)
  // and each stated method's half-widths, x y z ("-" on the hinge's axis).
  const pipeline::SegmentEstimate& s = e.segments[0];
  EXPECT_NE(out.files[2].second.find("\nmax_half_width_mm,10\n"), std::string::npos);
  // The accelerometer's white noise the batch's intervals count: the simulation's 0.0076 m/s^2
  // (each axis' median of 401 samples: about 12 % on the variance, 6 % on its root).
  const std::string noise_key = "\naccelerometer_noise_m_s2,";
  const std::size_t at = out.files[2].second.find(noise_key);
  ASSERT_NE(at, std::string::npos) << out.files[2].second;
  EXPECT_NEAR(std::stod(out.files[2].second.substr(at + noise_key.size())), 0.0076, 0.0015);
  EXPECT_NE(out.files[2].second.find("\naccelerometer_noise_note,white above 12 Hz\n"),
            std::string::npos);
  std::string undecided;
  for (const pipeline::Undecided& u : s.undecided) {
    undecided += (undecided.empty() ? "" : " ") + u.vector.Vector() + ":" + "xyz"[u.axis];
  }
  EXPECT_NE(
      out.files[2].second.find("\nundecided," + (undecided.empty() ? "none" : undecided) + "\n"),
      std::string::npos)
      << out.files[2].second;
  ASSERT_EQ(s.widths.size(), 2u);  // som and batch
  for (const pipeline::StatedWidth& w : s.widths) {
    const std::string row = "\n" + w.Vector() + "_half_width95_mm," +
                            io::FormatNumber(w.half_width_mm[0], 6) + " " +
                            io::FormatNumber(w.half_width_mm[1], 6) + " -\n";
    EXPECT_NE(out.files[2].second.find(row), std::string::npos) << row << out.files[2].second;
  }
  EXPECT_EQ(out.files[4].second, ScoreSummaryCsv(*e.segments[0].scores));
  // The printed lines: observability, seeds, the further method, the
  // suitability, then the summary.
  EXPECT_EQ(out.report.rfind("observable: x and y (a hinge about the sensor's z)\nIC_VMM = (", 0),
            0u)
      << out.report;
  EXPECT_NE(out.report.find("\nbatch: bandwidth_hz = "), std::string::npos) << out.report;
  EXPECT_NE(out.report.find(" % of " + std::to_string(frames) + " frames informative"),
            std::string::npos);
  EXPECT_EQ(out.report.substr(out.report.size() - out.files[4].second.size()), out.files[4].second);
}

TEST(EstimateReportTest, SplitFilesGoToSegmentFoldersAndAreWrittenAsListed) {
  const Estimated e = EstimateSegments(2, false);
  const auto dir = std::filesystem::temp_directory_path() / "jcsweep_estimate_report_test";
  std::filesystem::remove_all(dir);
  std::vector<EstimateOutput> outputs;
  for (const pipeline::SegmentEstimate& s : e.segments) {
    outputs.push_back(EstimateFiles(e.file, s, e.options, {"gap", "informativeness"}, dir));
  }
  ASSERT_EQ(outputs.size(), 2u);
  EXPECT_EQ(outputs[1].dir, dir / "segment_2");
  EXPECT_EQ(outputs[1].files.size(), 4u);  // no truth: no summary
  EXPECT_EQ(outputs[1].report.rfind("segment 2: t = ", 0), 0u) << outputs[1].report;
  std::ostringstream printed;
  WriteEstimateOutputs(outputs, printed);
  for (const EstimateOutput& o : outputs) {
    for (const auto& [name, text] : o.files) {
      std::ifstream in(o.dir / name, std::ios::binary);
      std::ostringstream read;
      read << in.rdbuf();
      EXPECT_EQ(read.str(), text) << name;
    }
    EXPECT_NE(printed.str().find(o.report + "wrote " + o.dir.string() +
                                 "/{estimate.csv,diagnostics.csv,suitability.csv,estimate.png}\n"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace jcsweep::report
