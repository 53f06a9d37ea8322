#include "analytics/fls/fls.h"

#include <algorithm>
#include <cmath>
#include <cctype>
#include <stdexcept>

namespace st::analytics {

FlsRepetitionRule ParseFlsRepetitionRule(const std::string& text) {
  // Words of the rule with '+' as its own word: "2 consecutive + 10 nonconsecutive".
  std::vector<std::string> words;
  std::string word;
  for (char c : text + " ") {
    if (std::isspace(static_cast<unsigned char>(c)) || c == '+') {
      if (!word.empty()) words.push_back(word), word.clear();
      if (c == '+') words.emplace_back("+");
    } else {
      word += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
  }
  const auto count = [&](const std::string& w) {
    if (w.empty() || w.size() > 3 || !std::all_of(w.begin(), w.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
      return -1;
    return std::stoi(w);
  };
  FlsRepetitionRule r;
  const bool single = words.size() == 2, with_further = words.size() == 5;
  if (!(single || with_further) || words[1] != "consecutive" || (r.consecutive = count(words[0])) < 1 ||
      (with_further && (words[2] != "+" || (words[4] != "nonconsecutive" && words[4] != "non-consecutive") ||
                (r.nonconsecutive = count(words[3])) < 0)))
    throw std::invalid_argument("repetition rule must read 'N consecutive' or 'N consecutive + M nonconsecutive' (N >= 1), got '" +
                                text + "'");
  return r;
}

double FlsTask::cutoff_time_s() const { return max_time_s ? *max_time_s : mean_time_pgy5_s + 3 * sd_time_pgy5_s; }

namespace {

void CheckTrial(const FlsTrial& t) {
  if (!std::isfinite(t.time_s) || t.time_s < 0) throw std::invalid_argument("FLS trial time must be a finite number >= 0, got " + std::to_string(t.time_s));
  if (t.errors < 0) throw std::invalid_argument("FLS trial errors must be >= 0, got " + std::to_string(t.errors));
}

}  // namespace

bool MeetsProficiencyLevel(const FlsTask& task, const FlsTrial& trial) {
  CheckTrial(trial);
  return trial.time_s <= task.proficiency_time_s && trial.errors == 0;
}

double NormalisedFlsScore(const FlsTask& task, const FlsTrial& trial, const FlsOptions& options) {
  CheckTrial(trial);
  const double cut = task.cutoff_time_s();
  if (!(cut > task.proficiency_time_s))
    throw std::invalid_argument("FLS task " + task.name + ": cut-off time must exceed the proficiency time");
  const double raw = cut - trial.time_s - options.penalty_s_per_error * trial.errors;
  return std::max(0.0, 100.0 * raw / (cut - task.proficiency_time_s));
}

FlsStatus EvaluateFlsHistory(const FlsTask& task, const std::vector<FlsTrial>& trials, const FlsOptions& options) {
  FlsStatus s;
  s.task = task.name;
  s.trials = static_cast<int>(trials.size());
  int run = 0;
  // Passes outside the first qualifying consecutive run count towards the non-consecutive requirement.
  int passes_before_run = 0, passes_after = 0;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const double score = NormalisedFlsScore(task, trials[i], options);
    s.last_score = score;
    s.best_score = std::max(s.best_score, score);
    const bool pass = MeetsProficiencyLevel(task, trials[i]);
    s.at_level += pass;
    run = pass ? run + 1 : 0;
    s.best_consecutive = std::max(s.best_consecutive, run);
    if (!s.consecutive_met) {
      if (run >= task.rule.consecutive) {
        s.consecutive_met = true;
        passes_before_run = s.at_level - task.rule.consecutive;
      }
    } else if (pass) {
      ++passes_after;
    }
    const int further = s.consecutive_met ? passes_before_run + passes_after : std::max(0, s.at_level - run);
    s.nonconsecutive_met = further >= task.rule.nonconsecutive;
    if (!s.proficient && s.consecutive_met && s.nonconsecutive_met) {
      s.proficient = true;
      s.proficient_at_trial = static_cast<int>(i + 1);
    }
  }
  const int further = s.consecutive_met ? passes_before_run + passes_after : std::max(0, s.at_level - run);
  s.remaining_consecutive = s.consecutive_met ? 0 : task.rule.consecutive - run;
  s.remaining_nonconsecutive = std::max(0, task.rule.nonconsecutive - further);
  s.nonconsecutive_met = s.remaining_nonconsecutive == 0;
  return s;
}

}  // namespace st::analytics
