// The analytics engine behind the service's SessionAnalyzer seam: cohort scoring of training sessions and
// the procedure monitor's live status, on synthetic sessions whose skill is known by construction.
#include <catch2/catch.hpp>

#include <random>

#include "analytics/metrics/session_metrics.h"
#include "server/analysis/engine_analyzer.h"

namespace analysis = st::server::analysis;
using st::analytics::InstrumentSample;

namespace {

// One port tracing a circle: an expert is quick and tight (small radius, short), a novice slow and wide.
std::vector<InstrumentSample> Trial(double radius_mm, double duration_s, double hz_motion, std::mt19937& rng) {
  std::normal_distribution<double> jitter(0.0, 0.3);
  std::vector<InstrumentSample> out;
  for (int i = 0; i < static_cast<int>(duration_s * 30); ++i) {
    const double t = i / 30.0, a = 2 * M_PI * hz_motion * t;
    InstrumentSample s;
    s.t_us = static_cast<std::int64_t>(t * 1e6);
    s.port = "P1";
    s.code = "red+blue";
    s.insertion_mm = 120 + 5 * std::sin(a);
    s.tilt_deg = 10;
    s.roll_deg = 0;
    s.tip_in_room_mm = {radius_mm * std::cos(a) + jitter(rng), radius_mm * std::sin(a) + jitter(rng), 1500 + jitter(rng)};
    s.confidence = 0.95;
    out.push_back(s);
  }
  return out;
}

}  // namespace

TEST_CASE("training sessions are scored against the task's cohort: an expert-like session outscores a novice-like one",
          "[server][analysis]") {
  std::mt19937 rng(11);
  std::vector<st::analytics::LabelledTrial> trials;
  for (int k = 0; k < 4; ++k) {
    const auto expert = Trial(30 + 2 * k, 20 + k, 0.5, rng);
    const auto novice = Trial(70 + 3 * k, 60 + 4 * k, 0.5, rng);
    trials.push_back({"E" + std::to_string(k), 2, -1, st::analytics::ComputeSessionMetrics(expert).summary});
    trials.push_back({"N" + std::to_string(k), 0, -1, st::analytics::ComputeSessionMetrics(novice).summary});
  }
  analysis::EngineAnalyzerOptions options;
  options.cohorts["peg_transfer"] = st::analytics::BuildCohort("peg_transfer", trials);
  const analysis::EngineSessionAnalyzer analyzer(options);
  analysis::SessionInfo info;
  info.kind = "training";
  info.task = "peg_transfer";
  const auto expert = analyzer.finish(info, Trial(31, 21, 0.5, rng));
  const auto novice = analyzer.finish(info, Trial(72, 63, 0.5, rng));
  REQUIRE(expert.score["method"] == "cohort");
  CHECK(expert.score["skill"]["level"] == "E");
  CHECK(novice.score["skill"]["level"] == "N");
  CHECK(expert.score["score"].get<double>() > 50.0);
  CHECK(novice.score["score"].get<double>() < 50.0);
  // A task without a cohort keeps the basic score and says so.
  info.task = "suturing";
  const auto other = analyzer.finish(info, Trial(31, 21, 0.5, rng));
  CHECK(other.score["method"] == "basic_time_path");
  CHECK(other.score["cohort"].is_null());
}

TEST_CASE("a procedure's live analysis is the procedure monitor: insertions, phase and a predicted end",
          "[server][analysis]") {
  const auto analyzer = analysis::MakeDefaultAnalyzer();
  analysis::SessionInfo info;
  info.kind = "procedure";
  info.procedure_type = "cholecystectomy";
  info.instruments["red+blue"] = {"Maryland grasper", "grasper"};
  auto live = analyzer->start(info);
  std::mt19937 rng(3);
  const auto samples = Trial(40, 20, 0.2, rng);
  int insertions = 0;
  for (std::size_t i = 0; i < samples.size(); i += 3) {
    const std::vector<InstrumentSample> batch(samples.begin() + static_cast<long>(i),
                                              samples.begin() + static_cast<long>(std::min(i + 3, samples.size())));
    for (const auto& e : live->add(batch).events) insertions += e.kind == "insertion";
  }
  CHECK(insertions == 1);
  const auto status = live->status();
  CHECK(status["in_procedure"] == true);
  CHECK(status["predicted_end_s"].is_number());
  CHECK(status["predicted_end_s"].get<double>() > 20.0);
  CHECK(status["ports"]["P1"] == "red+blue");
}
