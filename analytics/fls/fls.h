// Fundamentals of Laparoscopic Surgery (FLS) proficiency: the five tasks' proficiency times and criteria,
// a trainee's proficiency status per task from the trial history, and a normalised task score.
//
// A trial meets the proficiency level when its time is at most the task's proficiency time and it has no
// error against the task's accuracy criterion (the published criteria allow no drop, no cut off the line,
// no knot insecurity, no avulsion). Repetition rules, as published: "2 consecutive" = two consecutive trials
// at the level; "2 consecutive + 10 nonconsecutive" = two consecutive ones and ten further ones at any
// point (twelve in all). Normalised score (the FLS style: time penalised by errors, scaled between the
// proficiency level and the cut-off):
//   score = 100 (T_cut - t - penalty_s errors) / (T_cut - T_prof), clamped to >= 0,
// 100 at the proficiency time without error, 0 at the cut-off. T_cut is the task's time limit when
// published, else the national PGY-5 mean + 3 SD (beyond almost every examinee's time).
// Thread-safety: plain values and free functions; safe from any thread.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace st::analytics {

struct FlsRepetitionRule {
  int consecutive = 2;      // trials in a row at the proficiency level
  int nonconsecutive = 0;   // further trials at the level, anywhere in the history
};

// Parses "2 consecutive", "2 consecutive + 10 nonconsecutive"; throws std::invalid_argument otherwise.
FlsRepetitionRule ParseFlsRepetitionRule(const std::string& text);

struct FlsTask {
  std::string name;                  // peg_transfer, pattern_cut, ligating_loop, extracorporeal_suture, intracorporeal_suture
  double proficiency_time_s = 0;
  std::string accuracy_criterion;    // as published
  FlsRepetitionRule rule;
  double mean_time_pgy5_s = 0, sd_time_pgy5_s = 0;
  std::optional<double> max_time_s;  // published time limit
  double cutoff_time_s() const;      // max_time_s, else mean + 3 SD
};

struct FlsTrial {
  double time_s = 0;
  int errors = 0;  // violations of the accuracy criterion
};

struct FlsOptions {
  // Seconds added per accuracy error in the normalised score: FLS penalises errors on the time scale;
  // 10 s per error makes one error cost about a tenth of the proficiency-to-cut-off range of pattern cut.
  double penalty_s_per_error = 10.0;
};

struct FlsStatus {
  std::string task;
  bool proficient = false;
  int trials = 0, at_level = 0;
  int best_consecutive = 0;
  bool consecutive_met = false, nonconsecutive_met = false;
  std::optional<int> proficient_at_trial;  // 1-based trial at which proficiency was reached
  int remaining_consecutive = 0, remaining_nonconsecutive = 0;  // still needed now (0 when met)
  double last_score = 0, best_score = 0;
};

bool MeetsProficiencyLevel(const FlsTask& task, const FlsTrial& trial);
// Throws std::invalid_argument for a negative or non-finite time or negative errors.
double NormalisedFlsScore(const FlsTask& task, const FlsTrial& trial, const FlsOptions& options = {});
// Status after the trials in order; throws like NormalisedFlsScore.
FlsStatus EvaluateFlsHistory(const FlsTask& task, const std::vector<FlsTrial>& trials, const FlsOptions& options = {});

}  // namespace st::analytics
