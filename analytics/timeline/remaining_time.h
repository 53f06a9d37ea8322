// Remaining-time prediction from where a procedure stands: the phase (or the gap after it) it is in,
// how long it has been there, and what has been done so far.
//
//   R = R_cur + sum_{j in future} B_j (D_j + G_j B'_j)
// R_cur: residual of the current segment given it has lasted d (log-normal residual moments); future
// phases j are those not yet visited that come after the current one in the expected order (plus any
// the current one jumped over); B_j ~ Bernoulli(presence_j), D_j the phase duration, G_j its gap
// (Bernoulli(gap_presence_j)). All durations share a log pace a ~ N(a_hat, v) estimated from the
// completed phases (random-effect shrinkage with the model's procedure_effect_sd):
//   a_hat = sum_k r_k / w_k / (1/tau^2 + sum_k 1/w_k), v = 1 / (1/tau^2 + sum 1/w_k),
//   r_k = ln d_k - mu_k, w_k = s_k^2 - tau^2 (floored), durations then LogNormal(mu + a_hat, w + v).
// The sum's mean and variance (independent terms) are matched by one log-normal, whose median is the
// point prediction (it minimises absolute error) and whose quantiles give the interval.
// Thread-safety: free functions on values.
#pragma once
#include <utility>
#include <vector>

#include "analytics/timeline/procedure_model.h"

namespace st::analytics {

struct TimelinePosition {
  int phase = -1;                // index in the model; -1 before the first phase is known
  bool in_gap = false;           // in the unlabelled time after `phase`
  double elapsed_in_segment_s = 0.0;
  double elapsed_total_s = 0.0;  // since the procedure start
  std::vector<int> visited;      // phase indices entered so far, in order, the current one included
  std::vector<std::pair<int, double>> completed;  // (phase index, seconds) of finished phase visits
};

struct RemainingMoments {
  double mean_s = 0.0;
  double variance_s2 = 0.0;
  double third_s3 = 0.0;  // third central moment (cumulant), s^3; 0 = unknown, two-moment summary
};

struct RemainingTime {
  double median_s = 0.0;  // point prediction
  double low_s = 0.0;     // interval, RemainingTimeOptions::interval wide
  double high_s = 0.0;
  double mean_s = 0.0;
};

struct RemainingTimeOptions {
  // Central probability of the reported interval; 0.8 = from the 10th to the 90th percentile.
  double interval = 0.8;
  // Residual spread floor of one phase after the pace effect is taken out (log units).
  double min_within_log_sd = 0.15;
  // Empirical prediction (empirical_remaining.h, for models with empirical_remaining set): weight of the
  // parametric-residual prior, in procedures (1 = as much as one more learned procedure), and the number
  // of probabilities the parametric residual is sampled at.
  double empirical_prior_weight = 1.0;
  // Summarise the sum by a shifted log-normal matching its skewness too (true), or by the log-normal of
  // its mean and variance (false). The three-moment fit barely moves the error (POEM ratio 0.760 against
  // 0.762, Cholec80 0.688 against 0.686) and its 80 % interval covers less (0.77 / 0.62 against
  // 0.82 / 0.69), so it is off by default.
  bool match_skewness = false;
  int empirical_prior_points = 16;
  std::string Check() const;
};

// Moments of the remaining time (of the empirical mixture when the model uses it).
RemainingMoments PredictRemainingMoments(const ProcedureModel& model, const TimelinePosition& position,
                                         const RemainingTimeOptions& options = {});
// The log-normal sum of the file comment, whatever the model's empirical_remaining says.
RemainingMoments ParametricRemainingMoments(const ProcedureModel& model, const TimelinePosition& position,
                                            const RemainingTimeOptions& options = {});
RemainingTime SummariseRemaining(const RemainingMoments& moments, const RemainingTimeOptions& options = {});
// The model's prediction: empirical (empirical_remaining.h) when the model asks for it and has outcomes
// for the position, else the log-normal sum summarised by SummariseRemaining.
RemainingTime PredictRemaining(const ProcedureModel& model, const TimelinePosition& position,
                               const RemainingTimeOptions& options = {});
// Moments of a mixture (weights need not sum to one; they are normalised).
RemainingMoments MixRemaining(const std::vector<std::pair<double, RemainingMoments>>& parts);

}  // namespace st::analytics
