// Inference of the forceps pose in the CRF of Alsheakhali et al. (variables L, R, C, S: left tip, right tip,
// centre joint, shaft point), over the part hypotheses of one region of interest:
//
//   log p(y) = sum_i [log (K Phi_conf(y_i)) + log Phi_temp(y_i, P_i)]     (K classes: evidence vs chance)
//            + log Psi_conn(C, L) + log Psi_conn(C, R)                 (Bezier connectivity)
//            + log Psi_rlen(C, L, R)                                   (Gaussian on ln |CL|/|CR|)
//            + log Psi_cons(C, L, R)                                   (1 if both jaws < ROI side / 2, else eps)
//            + log Psi_rot(L, C, R, S)                                 (open/closed Gaussian mixture)
//            + const,
// with Phi_temp = exp(-|y_i - P_i|^2 / (2 sigma^2)) around the previous frame's parts when tracking.
//
// The paper approximates the arg max with a genetic algorithm over 1000 configurations. The state spaces
// are small (tens of hypotheses per variable) and the factors touch at most four variables, so this
// evaluates every configuration exactly: the connectivity of each (C, tip) pair is computed once, then for
// each (C, S) every unordered tip pair {a, b} (a = b allowed: closed jaws give one tip) is scored, the
// left/right labels following from the image side of d = C - S. Exact, and a few hundred microseconds.
// A single hypothesis taken for both closed tips contributes its unary and connectivity once: the unary is
// measured against chance (K Phi_conf), so a configuration gains from every credible tip it explains and
// open jaws are not read as closed just because one tip scores higher than the other.
// Thread-safety: a free function on values; safe from any thread.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "vision/forceps/bezier_connectivity.h"
#include "vision/forceps/forceps_priors.h"
#include "vision/forceps/part_candidates.h"

namespace st::vision {

struct ForcepsCrfOptions {
  // Spread of the temporal term, px: a hand-held instrument moves up to ~20 px per frame at 30 Hz.
  double temporal_sigma_px = 30.0;
  // The paper's epsilon of the consistency term.
  double consistency_epsilon = 0.05;
  // Shortest jaw and joint-to-shaft distance, px, for a configuration to be a forceps at all.
  double min_part_distance_px = 8.0;
  // Only configurations with two distinct tip hypotheses (open jaws): the tracker's alternative to a closed
  // reading, judged again with the 3D jaw model (see ForcepsTracker).
  bool require_open = false;
  std::string Check() const;
};

struct ForcepsConfiguration {
  PartPoints parts;
  double log_posterior = -1e300;
  double unary[4] = {0, 0, 0, 0};  // L, R, C, S forest probabilities
  double connectivity[2] = {0, 0};  // L, R
  double relative_length = 0, consistency = 0, rotation = 0;
  double shape = 0;                 // rotation likelihood without the outlier share (ForcepsPriors::Shape)
  double temporal_tips = 0;         // the tips' share of log_posterior from the temporal term
  bool closed = false;              // one hypothesis for both tips
  int configurations = 0;           // evaluated
};

// std::nullopt when a variable has no hypothesis or no configuration is geometrically possible. previous:
// the last frame's parts, for the temporal term. Throws std::invalid_argument when options fail Check().
std::optional<ForcepsConfiguration> InferForcepsPose(const PartCandidates& candidates, const EdgeMap& edges, const ForcepsPriors& priors,
                                                     double roi_side_px, const std::optional<PartPoints>& previous,
                                                     const ForcepsCrfOptions& options = {});
// The same with the connectivity of every (joint, tip) pair of `candidates` given, joint-major
// (connectivity[c * tips + t]): for callers that score many subsets of one frame's hypotheses and would
// otherwise compute each pair's connectivity once per subset.
std::optional<ForcepsConfiguration> InferForcepsPose(const PartCandidates& candidates, const std::vector<double>& connectivity,
                                                     const ForcepsPriors& priors, double roi_side_px, const std::optional<PartPoints>& previous,
                                                     const ForcepsCrfOptions& options = {});

}  // namespace st::vision
