#include "vision/forceps/forceps_tip_evidence.h"

#include <algorithm>
#include <cmath>

namespace st::vision {

TipEvidence MeasureTipEvidence(const cv::Mat& grey, const ForcepsTruth& truth, const PartForest& forest,
                               const std::vector<Eigen::Vector2d>& hypotheses) {
  TipEvidence e;
  const Eigen::Vector2d tips[2] = {truth.left_tip_px, truth.right_tip_px};
  for (int k = 0; k < 2; ++k) {
    e.jaw_px[k] = (tips[k] - truth.joint_px).norm();
    for (const auto& h : hypotheses) e.nearest_hypothesis_px[k] = std::min(e.nearest_hypothesis_px[k], (h - tips[k]).norm());
    const int g = HogField::kGrid;
    const cv::Rect around(static_cast<int>(std::floor(tips[k].x())) - g, static_cast<int>(std::floor(tips[k].y())) - g, 2 * g + 2, 2 * g + 2);
    if ((around & cv::Rect(0, 0, grey.cols, grey.rows)).empty()) continue;
    const HogField field(grey, around);
    for (int j = field.j0(); j < field.j1(); ++j)
      for (int i = field.i0(); i < field.i1(); ++i) {
        if ((Eigen::Vector2d(g * i, g * j) - tips[k]).norm() > g * std::sqrt(2.0)) continue;
        e.tip_probability[k] = std::max(e.tip_probability[k], static_cast<double>(forest.Probabilities(field, i, j)[static_cast<size_t>(PartClass::kTip)]));
      }
  }
  return e;
}

void TipEvidenceFigures::Add(const TipEvidence& e) {
  for (int k = 0; k < 2; ++k) {
    Group& g = e.jaw_px[k] < short_jaw_px ? short_jaws : long_jaws;
    ++g.tips;
    g.within_10px += e.nearest_hypothesis_px[k] <= 10.0 ? 1 : 0;
    g.within_5px += e.nearest_hypothesis_px[k] <= 5.0 ? 1 : 0;
    g.probability.push_back(e.tip_probability[k]);
  }
}

void TipEvidenceFigures::Add(const TipEvidenceFigures& o) {
  for (auto [to, from] : {std::pair{&short_jaws, &o.short_jaws}, std::pair{&long_jaws, &o.long_jaws}}) {
    to->tips += from->tips, to->within_10px += from->within_10px, to->within_5px += from->within_5px;
    to->probability.insert(to->probability.end(), from->probability.begin(), from->probability.end());
  }
}

}  // namespace st::vision
