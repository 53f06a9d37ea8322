#include "vision/forceps/forceps_crf.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace st::vision {
namespace {

// A hypothesis' unary as evidence against a chance vote over the classes: a configuration that explains a
// hypothesis the forest believes in gains, one that leaves it out does not.
double Evidence(double probability) { return std::log(probability * kPartClasses); }

}  // namespace

std::string ForcepsCrfOptions::Check() const {
  if (!(temporal_sigma_px > 0)) return "temporal_sigma_px must be positive";
  if (!(consistency_epsilon > 0 && consistency_epsilon <= 1)) return "consistency_epsilon must be in (0, 1]";
  if (!(min_part_distance_px >= 0)) return "min_part_distance_px must not be negative";
  return "";
}

std::optional<ForcepsConfiguration> InferForcepsPose(const PartCandidates& candidates, const EdgeMap& edges, const ForcepsPriors& priors,
                                                     double roi_side_px, const std::optional<PartPoints>& previous,
                                                     const ForcepsCrfOptions& options) {
  const size_t nt = candidates.tips.size();
  std::vector<double> conn(candidates.joints.size() * nt);
  for (size_t c = 0; c < candidates.joints.size(); ++c)
    for (size_t t = 0; t < nt; ++t) conn[c * nt + t] = edges.Connectivity(candidates.joints[c].px, candidates.tips[t].px);
  return InferForcepsPose(candidates, conn, priors, roi_side_px, previous, options);
}

std::optional<ForcepsConfiguration> InferForcepsPose(const PartCandidates& candidates, const std::vector<double>& conn, const ForcepsPriors& priors,
                                                     double roi_side_px, const std::optional<PartPoints>& previous,
                                                     const ForcepsCrfOptions& options) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("forceps CRF: " + e);
  const auto& tips = candidates.tips;
  const auto& joints = candidates.joints;
  const auto& shafts = candidates.shafts;
  if (conn.size() != joints.size() * tips.size()) throw std::invalid_argument("forceps CRF: the connectivity does not match the hypotheses");
  if (tips.empty() || joints.empty() || shafts.empty()) return std::nullopt;
  const double inv2s2 = 1.0 / (2.0 * options.temporal_sigma_px * options.temporal_sigma_px);
  auto temporal = [&](const Eigen::Vector2d& y, const Eigen::Vector2d& p) { return previous ? -(y - p).squaredNorm() * inv2s2 : 0.0; };
  const size_t nt = tips.size();
  std::optional<ForcepsConfiguration> best;
  int evaluated = 0;
  for (size_t c = 0; c < joints.size(); ++c) {
    const Eigen::Vector2d C = joints[c].px;
    const double base_c = Evidence(joints[c].probability) + (previous ? temporal(C, previous->joint) : 0.0);
    for (const auto& s : shafts) {
      if ((s.px - C).norm() < options.min_part_distance_px) continue;
      const Eigen::Vector2d d = C - s.px;
      const double base_cs = base_c + Evidence(s.probability) + (previous ? temporal(s.px, previous->shaft) : 0.0);
      for (size_t a = 0; a < nt; ++a)
        for (size_t b = options.require_open ? a + 1 : a; b < nt; ++b) {
          const Eigen::Vector2d& A = tips[a].px;
          const Eigen::Vector2d& B = tips[b].px;
          const double la = (A - C).norm(), lb = (B - C).norm();
          if (la < options.min_part_distance_px || lb < options.min_part_distance_px) continue;
          const double cross_a = d.x() * (A.y() - C.y()) - d.y() * (A.x() - C.x());
          const double cross_b = d.x() * (B.y() - C.y()) - d.y() * (B.x() - C.x());
          const bool a_left = cross_a <= cross_b;
          const size_t l = a_left ? a : b, r = a_left ? b : a;
          PartPoints parts{tips[l].px, tips[r].px, C, s.px};
          ++evaluated;
          const double rlen = priors.RelativeLength(parts);
          const double cons = (la < 0.5 * roi_side_px && lb < 0.5 * roi_side_px) ? 1.0 : options.consistency_epsilon;
          const double rot = std::max(1e-12, priors.Rotation(parts));
          double lp = base_cs + Evidence(tips[l].probability) + std::log(conn[c * nt + l]) + std::log(rlen) + std::log(cons) + std::log(rot);
          // When a = b one hypothesis explains both closed jaws: its evidence and its jaw count once.
          if (a != b) lp += Evidence(tips[r].probability) + std::log(conn[c * nt + r]);
          const double temporal_tips = previous ? temporal(parts.left, previous->left) + temporal(parts.right, previous->right) : 0.0;
          lp += temporal_tips;
          if (best && lp <= best->log_posterior) continue;
          best = ForcepsConfiguration{};
          best->parts = parts;
          best->log_posterior = lp;
          best->unary[0] = tips[l].probability, best->unary[1] = tips[r].probability;
          best->unary[2] = joints[c].probability, best->unary[3] = s.probability;
          best->connectivity[0] = conn[c * nt + l], best->connectivity[1] = conn[c * nt + r];
          best->relative_length = rlen, best->consistency = cons, best->rotation = rot, best->shape = priors.Shape(parts);
          best->temporal_tips = temporal_tips, best->closed = a == b;
        }
    }
  }
  if (best) best->configurations = evaluated;
  return best;
}

}  // namespace st::vision
