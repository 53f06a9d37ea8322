#include "analytics/scoring/cohort.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>

#include "analytics/metrics/metric_catalog.h"
#include "analytics/stats/summary.h"

namespace st::analytics {

namespace {

std::optional<double> Find(const std::vector<NamedValue>& values, const std::string& name) {
  for (const auto& v : values)
    if (v.name == name && std::isfinite(v.value)) return v.value;
  return std::nullopt;
}

std::string Format(double v) {
  std::ostringstream s;
  const double a = std::fabs(v);
  s << std::fixed << std::setprecision(a >= 100 ? 0 : a >= 10 ? 1 : a >= 1 ? 2 : 3) << v;
  return s.str();
}

}  // namespace

int SkillLevelIndex(const std::string& level) {
  for (std::size_t i = 0; i < kSkillLevels.size(); ++i)
    if (level == kSkillLevels[i]) return static_cast<int>(i);
  return -1;
}

Eigen::VectorXd FeatureVector(const Cohort& cohort, const std::vector<NamedValue>& metrics, std::vector<std::string>* missing) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(cohort.features.size()));
  for (std::size_t j = 0; j < cohort.features.size(); ++j) {
    const auto v = Find(metrics, cohort.features[j]);
    const auto jj = static_cast<Eigen::Index>(j);
    if (!v) {
      x[jj] = cohort.standardizer.mean.size() > jj ? cohort.standardizer.mean[jj] : 0.0;
      if (missing) missing->push_back(cohort.features[j]);
      continue;
    }
    x[jj] = cohort.log_scaled[j] ? std::log(std::max(*v, cohort.log_floor[j])) : *v;
  }
  return x;
}

Cohort BuildCohort(const std::string& task, const std::vector<LabelledTrial>& trials, const CohortOptions& options) {
  if (trials.size() < 4) throw std::invalid_argument("cohort " + task + ": needs at least 4 labelled trials, got " + std::to_string(trials.size()));
  std::set<int> levels;
  for (const auto& t : trials) {
    if (t.level < 0 || t.level >= static_cast<int>(kSkillLevels.size()))
      throw std::invalid_argument("cohort " + task + ": trial " + t.name + " has no valid level");
    levels.insert(t.level);
  }
  if (levels.size() < 2) throw std::invalid_argument("cohort " + task + ": needs trials of at least 2 levels");
  Cohort c;
  c.task = task;
  for (const auto& t : trials) c.trials.push_back(t.name);
  // Features: catalogue cohort features every trial has; logs for positive metrics with a unit.
  for (const MetricInfo& info : MetricCatalog()) {
    if (!info.cohort_feature) continue;
    bool all = true, positive = true;
    double smallest = INFINITY;
    for (const auto& t : trials) {
      const auto v = Find(t.metrics, info.name);
      if (!v) { all = false; break; }
      positive = positive && *v > 0;
      smallest = std::min(smallest, *v);
    }
    if (!all) continue;
    c.features.push_back(info.name);
    c.log_scaled.push_back(positive && info.unit != "1");
    c.log_floor.push_back(c.log_scaled.back() ? smallest / 2 : 0.0);
  }
  if (c.features.empty()) throw std::invalid_argument("cohort " + task + ": no metric is common to every trial");
  Eigen::MatrixXd x(static_cast<Eigen::Index>(trials.size()), static_cast<Eigen::Index>(c.features.size()));
  std::vector<int> y, groups;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    x.row(static_cast<Eigen::Index>(i)) = FeatureVector(c, trials[i].metrics).transpose();
    y.push_back(trials[i].level);
    groups.push_back(trials[i].group);
  }
  if (!options.grouped_cv || std::any_of(groups.begin(), groups.end(), [](int g) { return g < 0; })) groups.clear();
  c.selection = CrossValidate(options.candidates, x, y, groups, static_cast<int>(kSkillLevels.size()));
  c.chosen = BestCandidate(c.selection);
  c.standardizer = Standardizer::Fit(x);
  c.model = FitModel(c.selection[c.chosen].spec, c.standardizer.apply_rows(x), y, static_cast<int>(kSkillLevels.size()));
  // Reference distributions per metric and level.
  for (const MetricInfo& info : MetricCatalog()) {
    for (int level : levels) {
      std::vector<double> values;
      for (const auto& t : trials)
        if (t.level == level)
          if (const auto v = Find(t.metrics, info.name)) values.push_back(*v);
      if (values.empty()) continue;
      std::sort(values.begin(), values.end());
      ReferenceDistribution d;
      d.mean = Mean(values);
      d.sd = StandardDeviation(values);
      d.values = std::move(values);
      c.reference[info.name][kSkillLevels[static_cast<std::size_t>(level)]] = std::move(d);
    }
  }
  return c;
}

SkillScore ScoreTrial(const Cohort& cohort, const std::vector<NamedValue>& metrics) {
  SkillScore s;
  const Eigen::VectorXd p = cohort.model.probabilities(cohort.standardizer.apply(FeatureVector(cohort, metrics, &s.imputed)));
  Eigen::Index best = 0;
  p.maxCoeff(&best);
  s.level = kSkillLevels[static_cast<std::size_t>(best)];
  for (std::size_t i = 0; i < 3; ++i) s.probabilities[i] = p[static_cast<Eigen::Index>(i)];
  // Reference: the experts, or the most skilled level the cohort has.
  for (int level = 2; level >= 0 && s.reference_level.empty(); --level)
    for (const auto& [name, by_level] : cohort.reference)
      if (by_level.count(kSkillLevels[static_cast<std::size_t>(level)])) {
        s.reference_level = kSkillLevels[static_cast<std::size_t>(level)];
        break;
      }
  for (const MetricInfo& info : MetricCatalog()) {
    const auto v = Find(metrics, info.name);
    const auto ref = cohort.reference.find(info.name);
    if (!v || ref == cohort.reference.end()) continue;
    const auto lvl = ref->second.find(s.reference_level);
    if (lvl == ref->second.end() || lvl->second.values.size() < 2) continue;
    const ReferenceDistribution& d = lvl->second;
    MetricScore m;
    m.name = info.name;
    m.unit = info.unit;
    m.value = *v;
    m.expert_mean = d.mean;
    // Fall back to the spread of all levels when the experts happen to agree exactly.
    double sd = d.sd;
    if (!(sd > 0)) {
      std::vector<double> all;
      for (const auto& [level, dist] : ref->second) all.insert(all.end(), dist.values.begin(), dist.values.end());
      sd = all.size() >= 2 ? StandardDeviation(all) : 0.0;
    }
    m.expert_sd = sd;
    m.z = sd > 0 ? (*v - d.mean) / sd : 0.0;
    const auto below = std::lower_bound(d.values.begin(), d.values.end(), *v) - d.values.begin();
    const auto not_above = std::upper_bound(d.values.begin(), d.values.end(), *v) - d.values.begin();
    m.percentile = 100.0 * (static_cast<double>(below) + 0.5 * static_cast<double>(not_above - below)) / static_cast<double>(d.values.size());
    s.metrics.push_back(m);
  }
  std::vector<PracticeAdvice> advice;
  for (const MetricScore& m : s.metrics) {
    const MetricInfo* info = FindMetric(m.name);
    if (!info || info->better == Better::kNeither) continue;
    const double behind = info->better == Better::kLower ? m.z : -m.z;
    std::ostringstream sentence;
    std::string label = info->label;
    label[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(label[0])));
    const std::string unit = m.unit == "1" ? "" : " " + m.unit;
    sentence << label << ": " << Format(m.value) << unit << " against an expert mean of " << Format(m.expert_mean) << unit << " (" << (behind >= 0 ? "" : "-") << Format(std::fabs(behind)) << " SD "
             << (behind >= 0 ? "behind" : "ahead") << "). " << info->advice;
    advice.push_back({m.name, behind, sentence.str()});
  }
  std::stable_sort(advice.begin(), advice.end(), [](const auto& a, const auto& b) { return a.behind_sd > b.behind_sd; });
  if (advice.size() > 3) advice.resize(3);
  s.practice = std::move(advice);
  return s;
}

}  // namespace st::analytics
