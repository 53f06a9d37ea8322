#include "vision/forceps/part_candidates.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace st::vision {

std::string PartCandidatesOptions::Check() const {
  if (max_tips < 2 || max_joints < 1 || max_shafts < 1) return "need at least 2 tips, 1 joint and 1 shaft hypothesis";
  if (!(min_probability >= 0 && min_probability < 1)) return "min_probability must be in [0, 1)";
  if (!(nms_radius_px > 0)) return "nms_radius_px must be positive";
  if (!(min_energy >= 0)) return "min_energy must not be negative";
  return "";
}

std::string DeadBorderOptions::Check() const {
  if (max_level < 0 || max_level > 254) return "dead border max_level must be in [0, 254]";
  if (!(line_share > 0.5 && line_share <= 1)) return "dead border line_share must be in (0.5, 1]";
  if (!(max_side_share > 0 && max_side_share < 0.5)) return "dead border max_side_share must be in (0, 0.5)";
  return "";
}

std::string ColourGateOptions::Check() const {
  if (!(max_red_minus_green < 256)) return "max_red_minus_green must be below 256";
  if (auto e = dead_border.Check(); !e.empty()) return e;
  if (auto e = burnt_in_text.Check(); !e.empty()) return e;
  return "";
}

cv::Rect VideoContentRect(const cv::Mat& bgr, const DeadBorderOptions& options) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument(e);
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("video content: the image must be 8-bit BGR");
  const cv::Rect full(0, 0, bgr.cols, bgr.rows);
  if (!options.enabled) return full;
  const auto dark = [&](int x, int y) {
    const uchar* p = bgr.ptr<uchar>(y) + 3 * x;
    return p[0] <= options.max_level && p[1] <= options.max_level && p[2] <= options.max_level;
  };
  // A column (vertical) or row line is dead when line_share of its pixels are dark.
  const auto dead_column = [&](int x) {
    int n = 0;
    for (int y = 0; y < bgr.rows; ++y) n += dark(x, y) ? 1 : 0;
    return n >= options.line_share * bgr.rows;
  };
  const auto dead_row = [&](int y) {
    int n = 0;
    for (int x = 0; x < bgr.cols; ++x) n += dark(x, y) ? 1 : 0;
    return n >= options.line_share * bgr.cols;
  };
  const int max_x = static_cast<int>(options.max_side_share * bgr.cols), max_y = static_cast<int>(options.max_side_share * bgr.rows);
  int left = 0, right = 0, top = 0, bottom = 0;
  while (left < max_x && dead_column(left)) ++left;
  while (right < max_x && dead_column(bgr.cols - 1 - right)) ++right;
  while (top < max_y && dead_row(top)) ++top;
  while (bottom < max_y && dead_row(bgr.rows - 1 - bottom)) ++bottom;
  // The band's edge is blurred by the capture's filtering over a pixel or two: one more line of margin.
  const auto margin = [](int n) { return n > 0 ? n + 1 : 0; };
  left = margin(left), right = margin(right), top = margin(top), bottom = margin(bottom);
  return cv::Rect(left, top, bgr.cols - left - right, bgr.rows - top - bottom) & full;
}

FrameExclusions FindFrameExclusions(const cv::Mat& bgr, const ColourGateOptions& options) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("colour gate: " + e);
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("colour gate: the image must be 8-bit BGR");
  return FrameExclusions{VideoContentRect(bgr, options.dead_border), FindBurntInText(bgr, options.burnt_in_text)};
}

cv::Mat InstrumentColourGate(const cv::Mat& bgr, const HogField& field, const ColourGateOptions& options) {
  return InstrumentColourGate(bgr, field, options, FindFrameExclusions(bgr, options));
}

cv::Mat InstrumentColourGate(const cv::Mat& bgr, const HogField& field, const ColourGateOptions& options, const FrameExclusions& exclusions) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("colour gate: " + e);
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("colour gate: the image must be 8-bit BGR");
  const int w = field.i1() - field.i0(), h = field.j1() - field.j0();
  cv::Mat gate(h, w, CV_8U, cv::Scalar(255));
  const cv::Rect& content = exclusions.content;
  if (content.width < bgr.cols || content.height < bgr.rows) {
    // A patch covers [x - 25, x + 25) x [y - 25, y + 25); a side of the image without a band keeps the HOG
    // field's replicated edge and all its centres.
    const int half = HogField::kPatch / 2;
    const int x0 = content.x > 0 ? content.x + half : 0, y0 = content.y > 0 ? content.y + half : 0;
    const int x1 = content.br().x < bgr.cols ? content.br().x - half : bgr.cols, y1 = content.br().y < bgr.rows ? content.br().y - half : bgr.rows;
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        const int x = HogField::kGrid * (i + field.i0()), y = HogField::kGrid * (j + field.j0());
        if (x < x0 || x > x1 || y < y0 || y > y1) gate.at<uchar>(j, i) = 0;
      }
  }
  for (const cv::Rect& text : exclusions.text_lines)
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i)
        if (text.contains(cv::Point(HogField::kGrid * (i + field.i0()), HogField::kGrid * (j + field.j0())))) gate.at<uchar>(j, i) = 0;
  if (options.max_red_minus_green <= 0) return gate;
  const int limit = static_cast<int>(std::floor(options.max_red_minus_green));
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      if (gate.at<uchar>(j, i) == 0) continue;
      const int x = HogField::kGrid * (i + field.i0()), y = HogField::kGrid * (j + field.j0());
      int least = 1 << 20;
      for (int dy = -2; dy <= 2; ++dy) {
        const uchar* row = bgr.ptr<uchar>(std::clamp(y + dy, 0, bgr.rows - 1));
        for (int dx = -2; dx <= 2; ++dx) {
          const int u = std::clamp(x + dx, 0, bgr.cols - 1);
          least = std::min(least, static_cast<int>(row[3 * u + 2]) - static_cast<int>(row[3 * u + 1]));
        }
      }
      gate.at<uchar>(j, i) = least <= limit ? 255 : 0;
    }
  return gate;
}

PartCandidates FindPartCandidates(const HogField& field, const PartForest& forest, const cv::Mat& gate, const PartCandidatesOptions& options) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("part candidates: " + e);
  const int w = field.i1() - field.i0(), h = field.j1() - field.j0();
  if (!gate.empty() && (gate.type() != CV_8U || gate.cols != w || gate.rows != h))
    throw std::invalid_argument("part candidates: the colour gate does not match the HOG field");
  std::vector<float> maps[3];
  for (auto& m : maps) m.assign(static_cast<size_t>(w) * h, 0.0f);
  PartCandidates out;
  for (int j = field.j0(); j < field.j1(); ++j)
    for (int i = field.i0(); i < field.i1(); ++i) {
      if (!gate.empty() && gate.at<uchar>(j - field.j0(), i - field.i0()) == 0) continue;
      if (field.energy(i, j) < options.min_energy) continue;
      const PartProbabilities p = forest.Probabilities(field, i, j);
      ++out.patches_evaluated;
      const size_t k = static_cast<size_t>(j - field.j0()) * w + (i - field.i0());
      for (int c = 0; c < 3; ++c) maps[c][k] = p[static_cast<size_t>(c + 1)];
    }
  const int limits[3] = {options.max_tips, options.max_joints, options.max_shafts};
  std::vector<PartCandidate>* outs[3] = {&out.tips, &out.joints, &out.shafts};
  std::vector<int> order(static_cast<size_t>(w) * h);
  for (int c = 0; c < 3; ++c) {
    const auto& m = maps[c];
    std::iota(order.begin(), order.end(), 0);
    const auto end = std::partition(order.begin(), order.end(), [&](int k) { return m[static_cast<size_t>(k)] >= options.min_probability; });
    std::sort(order.begin(), end, [&](int a, int b) { return m[static_cast<size_t>(a)] > m[static_cast<size_t>(b)]; });
    for (auto it = order.begin(); it != end && static_cast<int>(outs[c]->size()) < limits[c]; ++it) {
      const int gi = *it % w, gj = *it / w;
      const Eigen::Vector2d grid_px(HogField::kGrid * (gi + field.i0()), HogField::kGrid * (gj + field.j0()));
      bool suppressed = false;
      for (const auto& kept : *outs[c])
        if ((kept.px - grid_px).norm() < options.nms_radius_px) suppressed = true;
      if (suppressed) continue;
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      double weight = 0;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int x = gi + di, y = gj + dj;
          if (x < 0 || y < 0 || x >= w || y >= h) continue;
          const double v = m[static_cast<size_t>(y) * w + x];
          sum += v * Eigen::Vector2d(HogField::kGrid * (x + field.i0()), HogField::kGrid * (y + field.j0()));
          weight += v;
        }
      outs[c]->push_back({sum / weight, m[static_cast<size_t>(*it)]});
    }
  }
  return out;
}

}  // namespace st::vision
