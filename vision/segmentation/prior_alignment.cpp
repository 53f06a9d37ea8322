#include "vision/segmentation/prior_alignment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "vision/segmentation/phase_correlation.h"

namespace st::vision {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The log-polar image of the high-passed, centred magnitude spectrum.
cv::Mat LogPolarSpectrum(const cv::Mat& windowed, const PriorAlignmentOptions& o, double* klog) {
  cv::Mat f;
  cv::dft(windowed, f, cv::DFT_COMPLEX_OUTPUT);
  cv::Mat planes[2];
  cv::split(f, planes);
  cv::Mat mag;
  cv::magnitude(planes[0], planes[1], mag);
  const int cx = mag.cols / 2, cy = mag.rows / 2;
  cv::Mat centred = mag;
  SwapQuadrants(centred);
  // Reddy-Chatterji emphasis: H = (1 - X)(2 - X), X = cos(pi xi) cos(pi eta), xi, eta in [-1/2, 1/2];
  // it removes the dominant low frequencies whose log-polar image carries no angle.
  for (int v = 0; v < centred.rows; ++v) {
    float* p = centred.ptr<float>(v);
    const double ce = std::cos(kPi * (v - cy) / centred.rows);
    for (int u = 0; u < centred.cols; ++u) {
      const double x = std::cos(kPi * (u - cx) / centred.cols) * ce;
      p[u] = static_cast<float>(std::log1p(p[u]) * (1 - x) * (2 - x));
    }
  }
  const double max_radius = 0.5 * std::min(centred.cols, centred.rows);
  *klog = o.log_polar_radii / std::log(max_radius);
  cv::Mat lp;
  cv::warpPolar(centred, lp, cv::Size(o.log_polar_radii, o.log_polar_angles), cv::Point2f(static_cast<float>(cx), static_cast<float>(cy)), max_radius,
                static_cast<int>(cv::INTER_LINEAR) | static_cast<int>(cv::WARP_POLAR_LOG));
  return lp;
}

cv::Matx23d Similarity(const Eigen::Vector2d& centre, double rotation_rad, double scale, const Eigen::Vector2d& shift) {
  const cv::Mat m = cv::getRotationMatrix2D(cv::Point2f(static_cast<float>(centre.x()), static_cast<float>(centre.y())), rotation_rad * 180.0 / kPi, scale);
  cv::Matx23d a;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j) a(i, j) = m.at<double>(i, j);
  a(0, 2) += shift.x();
  a(1, 2) += shift.y();
  return a;
}

double Gauss(double x, double sigma) { return std::exp(-0.5 * (x / sigma) * (x / sigma)); }

}  // namespace

std::string PriorAlignmentOptions::Check() const {
  if (!(work_scale > 0.05 && work_scale <= 1)) return "work_scale must be in (0.05, 1]";
  if (!(max_shift_px >= 0) || !(shift_sigma_px > 0)) return "max_shift_px must be >= 0 and shift_sigma_px > 0";
  if (!(max_rotation_rad >= 0 && max_rotation_rad < 1.5) || !(rotation_sigma_rad > 0)) return "max_rotation_rad must be in [0, 1.5) and rotation_sigma_rad > 0";
  if (!(max_log_scale >= 0 && max_log_scale < 1) || !(log_scale_sigma > 0)) return "max_log_scale must be in [0, 1) and log_scale_sigma > 0";
  if (crop_px < 32) return "crop_px must be >= 32";
  if (log_polar_angles < 64 || log_polar_radii < 32) return "log-polar sampling must be at least 64 angles x 32 radii";
  if (!(whitening >= 0 && whitening <= 1)) return "whitening must be in [0, 1]";
  return "";
}

cv::Matx23d PriorAlignment::image_from_prior() const { return Similarity(centre_px, rotation_rad, scale, shift_px); }

Eigen::Vector2d PriorAlignment::Apply(const Eigen::Vector2d& p) const {
  const cv::Matx23d a = image_from_prior();
  return {a(0, 0) * p.x() + a(0, 1) * p.y() + a(0, 2), a(1, 0) * p.x() + a(1, 1) * p.y() + a(1, 2)};
}

PriorAlignment AlignPrior(const cv::Mat& prior, const cv::Mat& likelihood, const PriorAlignmentOptions& o, const std::optional<Eigen::Vector2d>& anchor_px) {
  if (auto e = o.Check(); !e.empty()) throw std::invalid_argument("prior alignment options: " + e);
  if (prior.empty() || prior.type() != CV_8U) throw std::invalid_argument("prior alignment: the prior must be CV_8U");
  const double k = o.work_scale;
  const cv::Size work(static_cast<int>(std::lround(prior.cols * k)), static_cast<int>(std::lround(prior.rows * k)));
  if (likelihood.type() != CV_32F || (likelihood.size() != prior.size() && likelihood.size() != work))
    throw std::invalid_argument("prior alignment: the likelihood must be CV_32F of the prior's size or of the work size");
  PriorAlignment out;
  const cv::Moments m = cv::moments(prior, /*binaryImage=*/true);
  if (m.m00 < 1) return out;
  // Rotation and scale act about the anchor (the tip, when the caller knows it), so that the rotation's
  // residual error moves the tip least.
  const Eigen::Vector2d anchor = anchor_px.value_or(Eigen::Vector2d(m.m10 / m.m00, m.m01 / m.m00));
  if (!anchor.allFinite()) throw std::invalid_argument("prior alignment: the anchor must be finite");
  out.centre_px = anchor;

  cv::Mat u, q = likelihood;
  prior.convertTo(u, CV_32F, 1.0 / 255.0);
  if (work != prior.size()) cv::resize(u, u, work, 0, 0, cv::INTER_AREA);
  if (q.size() != work) cv::resize(q, q, work, 0, 0, cv::INTER_AREA);
  cv::Mat hann;
  cv::createHanningWindow(hann, u.size(), CV_32F);
  const cv::Mat qw = Windowed(q, hann);
  const Eigen::Vector2d centre_small = out.centre_px * k;
  const int max_shift = static_cast<int>(std::ceil(o.max_shift_px * k));
  const double sigma_small = o.shift_sigma_px * k;
  auto shift_penalty = [&](double dx, double dy) { return Gauss(std::hypot(dx, dy), sigma_small); };
  auto translate = [&](double rotation, double scale) {
    cv::Mat ur = u;
    if (rotation != 0 || scale != 1)
      cv::warpAffine(u, ur, cv::Mat(Similarity(centre_small, rotation, scale, Eigen::Vector2d::Zero())), u.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
    CorrelationPeak p = FindPeak(CorrelationSurface(qw, Windowed(ur, hann), o.whitening), max_shift, max_shift, shift_penalty);
    p.weighted *= Gauss(rotation, o.rotation_sigma_rad) * Gauss(std::log(scale), o.log_scale_sigma);
    return p;
  };
  auto take = [&](const CorrelationPeak& p, double rotation, double scale) {
    out.rotation_rad = rotation;
    out.scale = scale;
    out.shift_px = p.shift / k;
    out.peak = p.value;
    out.rotation_used = rotation != 0 || scale != 1;
  };

  // Candidate without rotation and scale.
  const CorrelationPeak plain = translate(0, 1);
  take(plain, 0, 1);
  if (!o.estimate_rotation_scale || (o.max_rotation_rad <= 0 && o.max_log_scale <= 0)) return out;

  // Fourier-Mellin on a square crop about the anchor (moved by the plain shift), where the instrument
  // dominates the spectrum rather than the tissue's texture; both maps padded with zeros so that a crop
  // by the border keeps its size.
  const int side = o.crop_px;
  const int pad = side / 2 + max_shift + 2;
  cv::Mat up, qp;
  cv::copyMakeBorder(u, up, pad, pad, pad, pad, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::copyMakeBorder(q, qp, pad, pad, pad, pad, cv::BORDER_CONSTANT, cv::Scalar(0));
  const Eigen::Vector2d anchor_small = anchor * k;
  auto crop_at = [&](const Eigen::Vector2d& c) {
    const int x0 = std::clamp(static_cast<int>(std::lround(c.x())) - side / 2, -pad, u.cols + pad - side);
    const int y0 = std::clamp(static_cast<int>(std::lround(c.y())) - side / 2, -pad, u.rows + pad - side);
    return cv::Rect(x0 + pad, y0 + pad, side, side);
  };
  // The same content in both crops: the prior's where the anchor was, Q's where the plain shift moved it.
  const cv::Rect ru = crop_at(anchor_small), rq = crop_at(anchor_small + plain.shift);
  cv::Mat chann;
  cv::createHanningWindow(chann, cv::Size(side, side), CV_32F);
  double klog = 1;
  const cv::Mat lq = LogPolarSpectrum(Windowed(qp(rq).clone(), chann), o, &klog), lu = LogPolarSpectrum(Windowed(up(ru).clone(), chann), o, &klog);
  const double rows_per_rad = o.log_polar_angles / (2 * kPi);
  cv::Mat lhann;
  cv::createHanningWindow(lhann, lq.size(), CV_32F);
  const CorrelationPeak rs = FindPeak(
      CorrelationSurface(Windowed(lq, lhann), Windowed(lu, lhann), o.whitening), static_cast<int>(std::ceil(o.max_log_scale * klog)),
      static_cast<int>(std::ceil(o.max_rotation_rad * rows_per_rad)),
      [&](double dr, double da) { return Gauss(da / rows_per_rad, o.rotation_sigma_rad) * Gauss(dr / klog, o.log_scale_sigma); });
  // A spectrum rotated by +theta shifts down the angle axis; warpPolar's angle grows clockwise on screen
  // (y down) while getRotationMatrix2D's grows counter-clockwise, hence the sign. The image scaled by s
  // scales the spectrum by 1 / s: a log-radius shift of -log(s) klog.
  const double rotation = -rs.shift.y() / rows_per_rad;
  const double scale = std::exp(-rs.shift.x() / klog);
  out.fourier_mellin_rotation_rad = rotation;
  out.fourier_mellin_scale = scale;
  if (std::abs(rotation) > o.max_rotation_rad || std::abs(std::log(scale)) > o.max_log_scale) return out;
  const CorrelationPeak turned = translate(rotation, scale);
  if (turned.weighted <= plain.weighted) return out;
  take(turned, rotation, scale);
  return out;
}

cv::Mat WarpPrior(const cv::Mat& prior, const PriorAlignment& alignment) {
  if (prior.empty() || prior.type() != CV_8U) throw std::invalid_argument("warp prior: the prior must be CV_8U");
  cv::Mat out;
  cv::warpAffine(prior, out, cv::Mat(alignment.image_from_prior()), prior.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::threshold(out, out, 127, 255, cv::THRESH_BINARY);
  return out;
}

}  // namespace st::vision
