#include "vision/endoscope/shaft_regions.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "vision/endoscope/chamfer_distance.h"

namespace st::vision {

std::string ShaftRegionOptions::Check() const {
  if (!(min_length_fraction > 0 && min_length_fraction < 1)) return "min_length_fraction must be in (0, 1)";
  if (!(min_width_fraction >= 0 && min_width_fraction < 1)) return "min_width_fraction must be in [0, 1)";
  if (!(min_aspect >= 1)) return "min_aspect must be at least 1";
  if (!(split_distance_fraction >= 0 && split_distance_fraction < 0.2)) return "split_distance_fraction must be in [0, 0.2)";
  if (!(margin_grey_level >= 0 && margin_grey_level < 255)) return "margin_grey_level must be in [0, 255)";
  if (!(margin_grey_std >= 0)) return "margin_grey_std must not be negative";
  if (split_levels.empty()) return "split_levels must not be empty";
  for (double l : split_levels) {
    if (!(l > 0)) return "split_levels must be positive";
  }
  if (!(max_entry_distance_fraction > 0)) return "max_entry_distance_fraction must be positive";
  if (!(min_fill >= 0 && min_fill <= 1)) return "min_fill must be in [0, 1]";
  if (!(max_tool_fraction > 0 && max_tool_fraction <= 1)) return "max_tool_fraction must be in (0, 1]";
  if (!(saturation_scale > 0)) return "saturation_scale must be positive";
  if (!(saturation_min_lightness > 0 && saturation_min_lightness < 100)) return "saturation_min_lightness must be in (0, 100)";
  return "";
}

cv::Mat ChromaImage(const cv::Mat& bgr) {
  cv::Mat chroma;
  ChromaAndSaturation(bgr, 1.0, 1.0, chroma, nullptr);
  return chroma;
}

void ChromaAndSaturation(const cv::Mat& bgr, double saturation_scale, double min_lightness, cv::Mat& chroma,
                         cv::Mat* saturation8) {
  cv::Mat lab;
  ChromaAndSaturation(bgr, saturation_scale, min_lightness, lab, chroma, saturation8);
}

void ChromaAndSaturation(const cv::Mat& bgr, double saturation_scale, double min_lightness, cv::Mat& lab, cv::Mat& chroma,
                         cv::Mat* saturation8) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("ChromaImage needs an 8-bit BGR image");
  if (!(saturation_scale > 0) || !(min_lightness > 0)) throw std::invalid_argument("ChromaAndSaturation: scale and lightness must be positive");
  cv::cvtColor(bgr, lab, cv::COLOR_BGR2Lab);  // 8-bit: L scaled by 255/100, a and b offset by 128, unit scale
  // Squared chroma per pixel, then one vectorised square root over the image (a per-pixel std::sqrt
  // does not vectorise and was half the cost of this function).
  chroma.create(bgr.size(), CV_32F);
  for (int y = 0; y < lab.rows; ++y) {
    const uchar* p = lab.ptr<uchar>(y);
    float* c = chroma.ptr<float>(y);
    for (int x = 0; x < lab.cols; ++x) {
      const float a = static_cast<float>(p[3 * x + 1]) - 128.f, b = static_cast<float>(p[3 * x + 2]) - 128.f;
      c[x] = a * a + b * b;
    }
  }
  cv::sqrt(chroma, chroma);
  if (!saturation8) return;
  saturation8->create(bgr.size(), CV_8U);
  const float l_unit = 100.f / 255.f, l_min = static_cast<float>(min_lightness), k = static_cast<float>(saturation_scale);
  for (int y = 0; y < lab.rows; ++y) {
    const uchar* p = lab.ptr<uchar>(y);
    const float* c = chroma.ptr<float>(y);
    uchar* o = saturation8->ptr<uchar>(y);
    for (int x = 0; x < lab.cols; ++x) {
      o[x] = cv::saturate_cast<uchar>(k * c[x] / std::max(l_min, l_unit * static_cast<float>(p[3 * x])));
    }
  }
}

namespace {

bool IsMargin(const cv::Mat& line, const ShaftRegionOptions& o) {
  cv::Scalar mean, std;
  cv::meanStdDev(line, mean, std);
  return mean[0] < o.margin_grey_level && std[0] < o.margin_grey_std;
}

// Otsu's threshold over bins [0, end) of a histogram: the bin t maximising the between-class variance of
// [0, t] and (t, end).
int OtsuOfHistogram(const std::vector<double>& hist, int end) {
  double total = 0, sum = 0;
  for (int i = 0; i < end; ++i) {
    total += hist[static_cast<size_t>(i)];
    sum += i * hist[static_cast<size_t>(i)];
  }
  double w0 = 0, sum0 = 0, best = -1;
  int best_t = 0;
  for (int t = 0; t < end - 1; ++t) {
    w0 += hist[static_cast<size_t>(t)];
    sum0 += t * hist[static_cast<size_t>(t)];
    const double w1 = total - w0;
    if (w0 <= 0 || w1 <= 0) continue;
    const double m0 = sum0 / w0, m1 = (sum - sum0) / w1;
    const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (between > best) {
      best = between;
      best_t = t;
    }
  }
  return best_t;
}

// Boxes of the shaft-like cores of one mask (see the header), appended to regions unless already there.
// mask and grey may be a window of the image at origin; image_size is the whole image's.
void AddShaftBoxes(const cv::Mat& mask, const cv::Mat& grey, cv::Point origin, cv::Size image_size, const cv::Rect& view,
                   const ShaftRegionOptions& options, ChamferDistance& dist, std::vector<ShaftRegion>& regions) {
  const cv::Rect fov(view.x - origin.x, view.y - origin.y, view.width, view.height);
  // Distance transform, then keep the cores farther than split_distance from the background, then a
  // cross erosion: thin bridges between a shaft and a shadow or another tool disappear. Each level splits
  // harder; a box found at several levels is kept once (the shallowest level, the least thinned).
  dist.compute(mask);
  const double diagonal = std::hypot(image_size.width, image_size.height);
  const cv::Mat cross = cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3));
  for (const double level : options.split_levels) {
    const double split_px = level * options.split_distance_fraction * image_size.width;
    cv::Mat cores;
    dist.farther_than(split_px, cores);
    cv::erode(cores, cores, cross);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(cores, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    for (const auto& contour : contours) {
      if (contour.size() < 5) continue;
      cv::RotatedRect box = cv::minAreaRect(contour);
      // The core is split_px thinner on each side than the region; give it back.
      box.size.width += static_cast<float>(2 * split_px);
      box.size.height += static_cast<float>(2 * split_px);
      const double length = std::max(box.size.width, box.size.height);
      const double width = std::min(box.size.width, box.size.height);
      if (length < options.min_length_fraction * diagonal) continue;
      if (width < options.min_width_fraction * image_size.width) continue;
      if (length < options.min_aspect * width) continue;
      // Entry: one end of the box near the border of the view.
      const double a = (box.size.width >= box.size.height ? box.angle : box.angle + 90.0) * CV_PI / 180.0;
      const cv::Point2f half(static_cast<float>(0.5 * length * std::cos(a)), static_cast<float>(0.5 * length * std::sin(a)));
      auto to_border = [&](const cv::Point2f& p) {
        return std::min({p.x - fov.x, fov.x + fov.width - 1 - p.x, p.y - fov.y, fov.y + fov.height - 1 - p.y});
      };
      const double entry = std::min(to_border(box.center + half), to_border(box.center - half));
      const double reach = std::max(to_border(box.center + half), to_border(box.center - half));
      if (entry > options.max_entry_distance_fraction * diagonal) continue;
      // The other end reaches into the view: a band along the rim of the view is not a shaft.
      if (reach < width) continue;
      const cv::Rect window = box.boundingRect() & cv::Rect(0, 0, mask.cols, mask.rows);
      if (window.area() == 0) continue;
      cv::Mat box_mask = cv::Mat::zeros(window.size(), CV_8U);
      cv::Point2f corners[4];
      box.points(corners);
      std::vector<cv::Point> poly;
      for (const auto& q : corners) poly.emplace_back(cvRound(q.x) - window.x, cvRound(q.y) - window.y);
      cv::fillConvexPoly(box_mask, poly, 255);
      const double box_px = cv::countNonZero(box_mask);
      cv::bitwise_and(box_mask, mask(window), box_mask);
      if (box_px <= 0 || cv::countNonZero(box_mask) < options.min_fill * box_px) continue;
      // Speculars: near-saturated pixels are grey because the sensor clipped, not because the object is.
      if (cv::mean(grey(window), box_mask)[0] > options.specular_grey_level) continue;
      box.center += cv::Point2f(static_cast<float>(origin.x), static_cast<float>(origin.y));
      bool seen = false;
      for (const ShaftRegion& r : regions) {
        const double da = std::abs(std::remainder(r.box.angle - box.angle, 90.0));
        if (cv::norm(r.box.center - box.center) < 0.5 * width && da < 10.0) seen = true;
      }
      if (!seen) regions.push_back({box, cv::contourArea(contour)});
    }
  }
}

// A large region mixing a dark shaft with a shadow or the dark rim of the view: its own chroma
// histogram separates them (the shaft is the greyer part), so Otsu again inside it, recursively.
void SplitLocally(const cv::Mat& mask, const cv::Mat& chroma8, const cv::Mat& grey, const cv::Rect& fov, int t,
                  const ShaftRegionOptions& options, int depth, ChamferDistance& dist, std::vector<ShaftRegion>& regions) {
  if (depth <= 0) return;
  std::vector<std::vector<cv::Point>> components;
  cv::findContours(mask.clone(), components, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  for (size_t i = 0; i < components.size(); ++i) {
    if (cv::contourArea(components[i]) < options.local_split_area_fraction * fov.area()) continue;
    const cv::Rect bounds = cv::boundingRect(components[i]);
    cv::Mat region = cv::Mat::zeros(bounds.size(), CV_8U);
    cv::drawContours(region, components, static_cast<int>(i), 255, cv::FILLED, cv::LINE_8, cv::noArray(), 0,
                     cv::Point(-bounds.x, -bounds.y));
    cv::bitwise_and(region, mask(bounds), region);
    const cv::Mat chroma_w = chroma8(bounds), grey_w = grey(bounds);
    std::vector<double> local(256, 0.0), local_grey(256, 0.0);
    for (int y = 0; y < bounds.height; ++y) {
      const uchar* m = region.ptr<uchar>(y);
      const uchar* p = chroma_w.ptr<uchar>(y);
      const uchar* g = grey_w.ptr<uchar>(y);
      for (int x = 0; x < bounds.width; ++x) {
        if (m[x]) {
          local[p[x]] += 1.0;
          local_grey[g[x]] += 1.0;
        }
      }
    }
    // Dark shafts (black plastic) merge with shadows whose chroma is also low for want of light; the
    // shadow is still lighter than the black shaft, so the region's darker Otsu class is a candidate too.
    const int gt = OtsuOfHistogram(local_grey, 256);
    if (gt > 0) {
      cv::Mat dark = grey_w <= gt;
      cv::bitwise_and(dark, region, dark);
      AddShaftBoxes(dark, grey_w, bounds.tl(), mask.size(), fov, options, dist, regions);
    }
    const int lt = OtsuOfHistogram(local, t + 1);
    if (lt <= 0 || lt >= t) continue;
    cv::Mat sub = cv::Mat::zeros(mask.size(), CV_8U);
    cv::Mat sub_w = sub(bounds);
    cv::bitwise_and(chroma_w <= lt, region, sub_w);
    AddShaftBoxes(sub_w, grey_w, bounds.tl(), mask.size(), fov, options, dist, regions);
    SplitLocally(sub, chroma8, grey, fov, lt, options, depth - 1, dist, regions);
  }
}

// Otsu's low class of an 8-bit feature inside the view, re-applied to the low class (at most twice) while
// it covers more than max_tool_fraction of the view. Returns the mask (CV_8U, image size).
void LowClassMask(const cv::Mat& feature8, const cv::Rect& fov, const ShaftRegionOptions& options, int& rounds,
                  double& threshold, cv::Mat& mask) {
  std::vector<double> hist(256, 0.0);
  for (int y = fov.y; y < fov.y + fov.height; ++y) {
    const uchar* p = feature8.ptr<uchar>(y);
    for (int x = fov.x; x < fov.x + fov.width; ++x) hist[p[x]] += 1.0;
  }
  const double total = static_cast<double>(fov.area());
  int end = 256, t = 0;
  for (rounds = 1; rounds <= 3; ++rounds) {
    t = OtsuOfHistogram(hist, end);
    double below = 0;
    for (int i = 0; i <= t; ++i) below += hist[static_cast<size_t>(i)];
    if (below <= options.max_tool_fraction * total || rounds == 3) break;
    end = t + 1;
  }
  threshold = t;
  mask.create(feature8.size(), CV_8U);
  mask.setTo(0);
  cv::Mat inside = mask(fov);
  cv::threshold(feature8(fov), inside, t, 255, cv::THRESH_BINARY_INV);
}

}  // namespace

cv::Rect FieldOfView(const cv::Mat& grey, const ShaftRegionOptions& o) {
  int x0 = 0, x1 = grey.cols, y0 = 0, y1 = grey.rows;
  // At most a quarter from each side: a dark scene is not a margin.
  while (x0 < grey.cols / 4 && IsMargin(grey.col(x0), o)) ++x0;
  while (x1 > grey.cols * 3 / 4 && IsMargin(grey.col(x1 - 1), o)) --x1;
  while (y0 < grey.rows / 4 && IsMargin(grey.row(y0), o)) ++y0;
  while (y1 > grey.rows * 3 / 4 && IsMargin(grey.row(y1 - 1), o)) --y1;
  // The compressed edge of a margin is a pixel of blend.
  if (x0 > 0) ++x0;
  if (x1 < grey.cols) --x1;
  if (y0 > 0) ++y0;
  if (y1 < grey.rows) --y1;
  return cv::Rect(x0, y0, x1 - x0, y1 - y0);
}

ShaftRegionResult ExtractShaftRegions(const cv::Mat& bgr, const ShaftRegionOptions& options) {
  ShaftRegionWorkspace workspace;
  return ExtractShaftRegions(bgr, options, workspace);
}

const ShaftRegionResult& ExtractShaftRegions(const cv::Mat& bgr, const ShaftRegionOptions& options,
                                             ShaftRegionWorkspace& ws) {
  if (const std::string err = options.Check(); !err.empty()) throw std::invalid_argument("ShaftRegionOptions: " + err);
  ShaftRegionResult& out = ws.result;
  out.regions.clear();
  ChromaAndSaturation(bgr, options.saturation_scale, options.saturation_min_lightness, ws.lab, out.chroma,
                      options.saturation_boxes ? &ws.saturation8 : nullptr);
  cv::cvtColor(bgr, ws.grey, cv::COLOR_BGR2GRAY);
  const cv::Mat& grey = ws.grey;
  out.field_of_view = FieldOfView(grey, options);
  const cv::Rect fov = out.field_of_view;

  // Otsu inside the field of view on an 8-bit chroma (x2 keeps the resolution: chroma rarely exceeds 127).
  out.chroma.convertTo(ws.chroma8, CV_8U, 2.0);
  LowClassMask(ws.chroma8, fov, options, out.otsu_rounds, out.otsu_chroma, out.tool_mask);
  out.otsu_chroma /= 2.0;
  AddShaftBoxes(out.tool_mask, grey, cv::Point(0, 0), bgr.size(), fov, options, ws.distance, out.regions);
  SplitLocally(out.tool_mask, ws.chroma8, grey, fov, static_cast<int>(2 * out.otsu_chroma), options, options.local_split_depth,
               ws.distance, out.regions);
  if (options.saturation_boxes) {
    // Boxes of the low-saturation class too: a shadow keeps the tissue's hue and saturation while its
    // chroma falls with its lightness, so a black shaft in shadow separates from it here and not in
    // chroma. The fit (shaft_lines.h) still reads the chroma mask, whose extent of the metal head is the
    // steadier one.
    double t_sat = 0;
    int rounds = 0;
    LowClassMask(ws.saturation8, fov, options, rounds, t_sat, ws.saturation_mask);
    AddShaftBoxes(ws.saturation_mask, grey, cv::Point(0, 0), bgr.size(), fov, options, ws.distance, out.regions);
    SplitLocally(ws.saturation_mask, ws.saturation8, grey, fov, static_cast<int>(t_sat), options, options.local_split_depth,
                 ws.distance, out.regions);
  }
  std::sort(out.regions.begin(), out.regions.end(),
            [](const ShaftRegion& a, const ShaftRegion& b) { return a.area_px > b.area_px; });
  return out;
}

}  // namespace st::vision
