#include "vision/render/laparoscope_renderer.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace st::vision {
namespace {

// Multi-octave value noise in [0, 1], CV_32F.
cv::Mat Noise(int rows, int cols, std::mt19937_64& rng, int octaves, int base_cells) {
  cv::Mat sum = cv::Mat::zeros(rows, cols, CV_32F);
  double amp = 1.0, total = 0;
  int cells = base_cells;
  for (int o = 0; o < octaves; ++o, amp *= 0.5, cells *= 2) {
    cv::Mat small(cells, cells, CV_32F);
    std::uniform_real_distribution<float> uni(0.0f, 1.0f);
    for (int i = 0; i < small.rows; ++i)
      for (int j = 0; j < small.cols; ++j) small.at<float>(i, j) = uni(rng);
    cv::Mat big;
    cv::resize(small, big, cv::Size(cols, rows), 0, 0, cv::INTER_CUBIC);
    sum += amp * big;
    total += amp;
  }
  sum /= total;
  return sum;
}

struct Hit {
  double coverage = 0, t = 1e30;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

// Ray o + t d (|d| = 1) against the capsule of segment p0-p1 whose radius runs linearly from rho0 at p0 to
// rho1 at p1; fp_per_t: the pixel's footprint per unit distance. A tapered capsule is approximated: the
// coverage compares the ray's closest approach to the segment, at S(s), with the radius there,
// rho0 + (rho1 - rho0) s, rather than with the distance to the cone's surface (which the closest point on
// a slanted surface would give); for the tapers of instrument parts (radius changing by under a third of
// the length) the silhouette moves by a small share of a pixel. Equal radii give the exact capsule.
Hit Capsule(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double rho0, double rho1,
            double fp_per_t) {
  const Eigen::Vector3d e = p1 - p0, w = o - p0;
  const double a = 1.0, b = d.dot(e), c = e.dot(e), dd = d.dot(w), ee = e.dot(w);
  const double den = a * c - b * b;
  double t, s;
  if (den < 1e-12) {
    s = 0;
    t = -dd;
  } else {
    s = std::clamp((a * ee - b * dd) / den, 0.0, 1.0);
    t = b * s - dd;  // the ray point closest to S(s)
    // Re-project s for the clamped t.
    s = std::clamp((t * b + ee) / c, 0.0, 1.0);
    t = b * s - dd;
  }
  Hit h;
  if (t <= 0) return h;
  const Eigen::Vector3d q = p0 + s * e, l = o + t * d;
  const double dist = (l - q).norm();
  const double rho = rho0 + (rho1 - rho0) * s;
  const double fp = std::max(1e-6, t * fp_per_t);
  h.coverage = std::clamp((rho - dist) / fp + 0.5, 0.0, 1.0);
  if (h.coverage <= 0) return h;
  const double chord = dist < rho ? std::sqrt(rho * rho - dist * dist) : 0.0;
  h.t = std::max(1e-3, t - chord);
  const Eigen::Vector3d n = o + h.t * d - q;
  h.normal = n.norm() > 1e-9 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d(-d);
  return h;
}

}  // namespace

std::string InstrumentAppearance::Check() const {
  const auto level = [](double v) { return v >= 0 && v <= 255; };
  const auto tint = [](const Eigen::Vector3d& t) { return t.allFinite() && t.minCoeff() >= 0 && t.maxCoeff() <= 2; };
  if (!level(shaft_level) || !level(clevis_level) || !level(jaw_level)) return "appearance levels must be in [0, 255]";
  if (!tint(shaft_tint_bgr) || !tint(steel_tint_bgr)) return "appearance tints must be in [0, 2]";
  if (!(shaft_specular >= 0 && shaft_specular <= 3 && jaw_specular >= 0 && jaw_specular <= 3)) return "appearance speculars must be in [0, 3]";
  if (!(clevis_length_mm >= 0 && clevis_length_mm < 30)) return "clevis_length_mm must be in [0, 30)";
  const auto share = [](double r) { return r > 0.02 && r <= 1.5; };
  if (!share(clevis_radius_at_shaft) || !share(clevis_radius_at_joint) || !share(jaw_radius_at_joint) || !share(jaw_radius_at_tip))
    return "appearance radius shares must be in (0.02, 1.5]";
  return "";
}

InstrumentAppearance ToyGrasperAppearance() { return InstrumentAppearance{}; }

// Read off data/lap-tool-tracking/frames/001200.png: the shaft's lit middle at B, G, R ~ 87, 79, 69 (the
// renderer shows level x 1.5 there: ~52 with a blue tint); the clevis, ~0.85 of the shaft's width where it
// leaves the shaft and ~0.55 at the pivot, about 0.7 as long as the jaws; clevis and jaws at 90-140 levels,
// duller than the toy's polished jaws, and pink with the tissue they mirror (R / G up to ~1.4).
InstrumentAppearance MarylandDissectorAppearance() {
  InstrumentAppearance a;
  a.shaft_level = 52.0;
  a.shaft_tint_bgr = Eigen::Vector3d(1.12, 1.0, 0.88);
  a.shaft_specular = 0.35;
  a.clevis_length_mm = 8.0;
  a.clevis_radius_at_shaft = 0.85;
  a.clevis_radius_at_joint = 0.55;
  a.clevis_level = 90.0;
  a.jaw_radius_at_joint = 0.45;
  a.jaw_radius_at_tip = 0.15;
  a.jaw_level = 85.0;
  a.jaw_specular = 0.7;
  a.steel_tint_bgr = Eigen::Vector3d(1.0, 1.0, 1.2);
  return a;
}

std::string LaparoscopeInstrument::Check() const {
  if (!tip_in_scene.allFinite() || !axis_in_scene.allFinite() || axis_in_scene.norm() < 1e-9) return "tip and axis must be finite, axis non-zero";
  if (!(shaft_radius_mm > 0.2 && shaft_radius_mm < 10)) return "shaft_radius_mm must be in (0.2, 10)";
  if (!(jaw_length_mm > 1 && jaw_length_mm < 40)) return "jaw_length_mm must be in (1, 40)";
  if (!(jaw_opening_rad >= 0 && jaw_opening_rad < 1.6)) return "jaw_opening_rad must be in [0, 1.6)";
  return appearance.Check();
}

std::string TissueDent::Check() const {
  if (!centre_in_scene.allFinite()) return "dent centre must be finite";
  if (!(depth_mm >= 0 && depth_mm < 30)) return "dent depth_mm must be in [0, 30)";
  if (!(radius_mm > 0.5 && radius_mm < 100)) return "dent radius_mm must be in (0.5, 100)";
  return "";
}

std::string LaparoscopeSceneOptions::Check() const {
  if (!(tissue_point.z() > 5)) return "tissue_point must lie in front of the camera (z > 5 mm)";
  if (!(tissue_normal.norm() > 1e-9) || tissue_normal.z() >= 0) return "tissue_normal must face the camera (negative z)";
  if (!(texture_mm > 20) || !(mm_per_texel > 0.02)) return "texture_mm and mm_per_texel must be positive";
  if (texture_mm / mm_per_texel > 8192) return "tissue texture over 8192 texels a side";
  return "";
}

LaparoscopeRenderer::LaparoscopeRenderer(const PinholeCamera& camera, const LaparoscopeSceneOptions& scene) : camera_(camera), scene_(scene) {
  if (auto e = camera.Check(); !e.empty()) throw std::invalid_argument("laparoscope camera: " + e);
  if (auto e = scene.Check(); !e.empty()) throw std::invalid_argument("laparoscope scene: " + e);
  normal_ = scene.tissue_normal.normalized();
  e1_ = (Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(normal_) * normal_).normalized();
  e2_ = normal_.cross(e1_);
  std::mt19937_64 rng(scene.seed);
  const int n = static_cast<int>(scene.texture_mm / scene.mm_per_texel);
  // Tissue: pink-red base modulated by noise, yellowish fat islands, branching vessels, blood pools.
  const cv::Mat base = Noise(n, n, rng, 5, 6), fat = Noise(n, n, rng, 3, 4), fine = Noise(n, n, rng, 3, 48);
  cv::Mat img(n, n, CV_8UC3);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      const float b = base.at<float>(v, u), f = std::clamp((fat.at<float>(v, u) - 0.62f) * 6.0f, 0.0f, 1.0f), g = fine.at<float>(v, u);
      const float r = 185 + 60 * b + 15 * g, gg = 80 + 50 * b + 12 * g, bb = 90 + 40 * b + 12 * g;
      img.at<cv::Vec3b>(v, u) = cv::Vec3b(cv::saturate_cast<uchar>((1 - f) * bb + f * 90), cv::saturate_cast<uchar>((1 - f) * gg + f * 190),
                                          cv::saturate_cast<uchar>((1 - f) * r + f * 235));
    }
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int k = 0; k < 14; ++k) {  // vessels: random walks with tapering width
    cv::Point2d p(uni(rng) * n, uni(rng) * n);
    double heading = uni(rng) * 2 * M_PI, width = (0.6 + 1.6 * uni(rng)) / scene.mm_per_texel;
    for (int step = 0; step < 60 && width > 1; ++step) {
      heading += (uni(rng) - 0.5) * 0.5;
      const cv::Point2d q = p + cv::Point2d(std::cos(heading), std::sin(heading)) * (4.0 / scene.mm_per_texel);
      cv::line(img, p, q, cv::Scalar(60, 40, 130), static_cast<int>(width), cv::LINE_AA);
      p = q;
      width *= 0.985;
    }
  }
  for (int k = 0; k < scene.blood_patches; ++k) {
    const cv::Point c(static_cast<int>(uni(rng) * n), static_cast<int>(uni(rng) * n));
    const cv::Size axes(static_cast<int>((4 + 12 * uni(rng)) / scene.mm_per_texel), static_cast<int>((3 + 8 * uni(rng)) / scene.mm_per_texel));
    cv::ellipse(img, c, axes, uni(rng) * 180, 0, 360, cv::Scalar(20, 15, 95), cv::FILLED, cv::LINE_AA);
  }
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.0);
  const double half = 0.5 * scene.texture_mm;
  // The box pyramid: tissue has no regular pattern for its phase error to add up over, and the laparoscope
  // evaluations' figures were measured with it.
  tissue_ = PlanarTexture(img, Eigen::Vector2d(-half + 0.5 * scene.mm_per_texel, half - 0.5 * scene.mm_per_texel), scene.mm_per_texel,
                          MipFilter::kBox);
  // Wet sheen: highlights where a bumpy height field's normal faces the coaxial light.
  cv::Mat height = Noise(n, n, rng, 3, 24);
  cv::Mat gx, gy;
  cv::Sobel(height, gx, CV_32F, 1, 0, 3);
  cv::Sobel(height, gy, CV_32F, 0, 1, 3);
  // Highlight strength: the crests of the height field (its top ~10 %), sharpened where the slope is
  // small, i.e. where a wet crest mirrors the coaxial light back into the lens.
  wet_.create(n, n, CV_32F);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      const float crest = std::clamp((height.at<float>(v, u) - 0.75f) * 12.0f, 0.0f, 1.0f);
      const float flat = 1.0f / (1.0f + 6.0f * std::hypot(gx.at<float>(v, u), gy.at<float>(v, u)));
      wet_.at<float>(v, u) = crest * crest * flat;
    }
  haze_ = Noise(2 * camera.height, 2 * camera.width, rng, 3, 3);

  const int w = camera.width, h = camera.height;
  ray_x_.resize(static_cast<size_t>(w) * h);
  ray_y_.resize(ray_x_.size());
  ray_dn_.resize(ray_x_.size());
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector2d r = camera.undistort_to_normalized({double(u), double(v)});
      const Eigen::Vector2d rx = camera.undistort_to_normalized({u + 1.0, double(v)}), ry = camera.undistort_to_normalized({double(u), v + 1.0});
      const size_t i = static_cast<size_t>(v) * w + u;
      ray_x_[i] = static_cast<float>(r.x());
      ray_y_[i] = static_cast<float>(r.y());
      ray_dn_[i] = static_cast<float>(std::sqrt((rx - r).norm() * (ry - r).norm()));
    }
}

LaparoscopeFrame LaparoscopeRenderer::Render(const LaparoscopeFrameSpec& spec) const {
  if (spec.instruments.size() > 3) throw std::invalid_argument("laparoscope frame: at most three instruments");
  for (const auto& ins : spec.instruments)
    if (auto e = ins.Check(); !e.empty()) throw std::invalid_argument("laparoscope instrument: " + e);
  if (!(spec.smoke >= 0 && spec.smoke <= 1)) throw std::invalid_argument("laparoscope frame: smoke must be in [0, 1]");
  if (auto e = spec.dent.Check(); !e.empty()) throw std::invalid_argument("laparoscope frame: " + e);
  const int w = camera_.width, h = camera_.height;
  LaparoscopeFrame frame;
  frame.image.create(h, w, CV_8UC3);
  frame.mask = cv::Mat::zeros(h, w, CV_8U);
  frame.depth_mm = cv::Mat::zeros(h, w, CV_32F);
  const Eigen::Matrix3d R = spec.scene_from_camera.linear();
  const Eigen::Vector3d o = spec.scene_from_camera.translation();
  const Eigen::Isometry3d camera_from_scene = spec.scene_from_camera.inverse();

  struct Part {
    Eigen::Vector3d p0, p1;
    double rho0, rho1;  // radius at p0 and at p1, mm
    int instrument;
    double level, specular;
    Eigen::Vector3d tint_bgr;
  };
  std::vector<Part> parts;
  for (size_t k = 0; k < spec.instruments.size(); ++k) {
    const auto& ins = spec.instruments[k];
    const InstrumentAppearance& look = ins.appearance;
    const double r = ins.shaft_radius_mm;
    const Eigen::Vector3d a = ins.axis_in_scene.normalized();
    Eigen::Vector3d side = a.cross(Eigen::Vector3d::UnitZ());
    if (side.norm() < 1e-6) side = a.cross(Eigen::Vector3d::UnitX());
    side.normalize();
    const Eigen::Vector3d jaw_dir = Eigen::AngleAxisd(ins.roll_rad, a) * side;
    const Eigen::Vector3d joint = ins.tip_in_scene + ins.jaw_length_mm * std::cos(0.5 * ins.jaw_opening_rad) * a;
    // The shaft starts behind the clevis (at the joint without one); its far end lies outside any view.
    const Eigen::Vector3d shaft_end = joint + look.clevis_length_mm * a;
    parts.push_back({shaft_end, joint + 400.0 * a, r, r, static_cast<int>(k), look.shaft_level, look.shaft_specular, look.shaft_tint_bgr});
    if (look.clevis_length_mm > 0)
      parts.push_back({joint, shaft_end, look.clevis_radius_at_joint * r, look.clevis_radius_at_shaft * r, static_cast<int>(k), look.clevis_level,
                       look.jaw_specular, look.steel_tint_bgr});
    for (int sgn : {-1, 1}) {
      const Eigen::Vector3d jaw_tip = ins.tip_in_scene + sgn * ins.jaw_length_mm * std::sin(0.5 * ins.jaw_opening_rad) * jaw_dir;
      parts.push_back({joint, jaw_tip, look.jaw_radius_at_joint * r, look.jaw_radius_at_tip * r, static_cast<int>(k), look.jaw_level,
                       look.jaw_specular, look.steel_tint_bgr});
    }
    LaparoscopeInstrumentTruth t;
    t.tip_in_camera = camera_from_scene * ins.tip_in_scene;
    t.axis_in_camera = camera_from_scene.linear() * a;
    if (t.tip_in_camera.z() > 1) {
      t.tip_px = camera_.project(t.tip_in_camera);
      t.tip_in_image = t.tip_px.x() >= 0 && t.tip_px.y() >= 0 && t.tip_px.x() <= w - 1 && t.tip_px.y() <= h - 1;
    }
    const Eigen::Vector3d q0 = t.tip_in_camera + 15.0 * t.axis_in_camera, q1 = t.tip_in_camera + 60.0 * t.axis_in_camera;
    if (q0.z() > 1) t.axis_px0 = camera_.project(q0);
    if (q1.z() > 1) t.axis_px1 = camera_.project(q1);
    frame.instruments.push_back(t);
  }
  const double hz_u = spec.haze_phase * 37.0, hz_v = spec.haze_phase * 23.0;
  const double plane_d = normal_.dot(scene_.tissue_point);
  // The light source sits at the lens; exposure is set for the tissue's distance.
  const double ref_mm = scene_.tissue_point.norm();
  // The dent in the plane's (e1, e2) coordinates; the surface is the plane moved by h = -depth g(r) along
  // its normal, and a ray meets it where n.(o + t d) = plane_d + h(x(t), y(t)), solved by fixed-point
  // iteration from the flat plane's t (the dent's slope, at most 0.61 depth / radius, keeps it contracting).
  const bool dent_on = spec.dent.depth_mm > 0;
  const Eigen::Vector3d dent_foot = spec.dent.centre_in_scene - (normal_.dot(spec.dent.centre_in_scene) - plane_d) * normal_ - scene_.tissue_point;
  const double dent_x = dent_foot.dot(e1_), dent_y = dent_foot.dot(e2_);
  const double dent_inv_2s2 = 0.5 / (spec.dent.radius_mm * spec.dent.radius_mm), dent_reach = 5.0 * spec.dent.radius_mm;
  for (int v = 0; v < h; ++v) {
    auto* row = frame.image.ptr<cv::Vec3b>(v);
    auto* mrow = frame.mask.ptr<uchar>(v);
    auto* zrow = frame.depth_mm.ptr<float>(v);
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      const Eigen::Vector3d rc(ray_x_[i], ray_y_[i], 1.0);
      const double rn = rc.norm();
      const Eigen::Vector3d d = R * (rc / rn);
      const double fp_per_t = ray_dn_[i] / std::sqrt(rn);
      // Tissue.
      double col[3] = {30, 20, 40};
      double t_tissue = 1e30;
      const double denom = d.dot(normal_);
      if (denom < -1e-6) {
        t_tissue = (plane_d - o.dot(normal_)) / denom;
        if (t_tissue > 0) {
          Eigen::Vector3d p = o + t_tissue * d - scene_.tissue_point;
          double facing = -denom;  // cosine between the ray and the surface normal
          if (dent_on && std::hypot(p.dot(e1_) - dent_x, p.dot(e2_) - dent_y) < dent_reach) {
            double hx = 0, hy = 0;
            for (int it = 0; it < 8; ++it) {
              const double dx = p.dot(e1_) - dent_x, dy = p.dot(e2_) - dent_y;
              const double height = -spec.dent.depth_mm * std::exp(-(dx * dx + dy * dy) * dent_inv_2s2);
              t_tissue = (plane_d + height - o.dot(normal_)) / denom;
              p = o + t_tissue * d - scene_.tissue_point;
              hx = -height * dx * 2.0 * dent_inv_2s2;
              hy = -height * dy * 2.0 * dent_inv_2s2;
            }
            facing = std::max(1e-3, -d.dot((normal_ - hx * e1_ - hy * e2_).normalized()));
          }
          const float x = static_cast<float>(p.dot(e1_)), y = static_cast<float>(p.dot(e2_));
          float c[3];
          tissue_.Sample(x, y, static_cast<float>(t_tissue * fp_per_t / std::sqrt(facing)), c);
          // Coaxial light: falls off with distance squared around a 70 mm working distance.
          const double light = std::min(1.5, (ref_mm * ref_mm) / (t_tissue * t_tissue) * 1.15) * (0.6 + 0.4 * facing);
          const int tu = std::clamp(static_cast<int>((x + 0.5 * scene_.texture_mm) / scene_.mm_per_texel), 0, wet_.cols - 1);
          const int tv = std::clamp(static_cast<int>((0.5 * scene_.texture_mm - y) / scene_.mm_per_texel), 0, wet_.rows - 1);
          const double sheen = std::min(1.0, spec.specular * 1.3 * wet_.at<float>(tv, tu) * std::pow(facing, 4.0));
          for (int k = 0; k < 3; ++k) col[k] = std::min(255.0, c[k] * light + 255.0 * sheen);
        }
      }
      // Instruments, nearest first over the tissue.
      int owner = -1;
      double best_t = t_tissue;
      for (const auto& part : parts) {
        const Hit hit = Capsule(o, d, part.p0, part.p1, part.rho0, part.rho1, fp_per_t);
        if (hit.coverage <= 0 || hit.t > best_t + 1e-9) continue;
        const double facing = std::abs(hit.normal.dot(d));
        const double shade = part.level * (0.35 + 0.65 * facing) + 200.0 * std::pow(facing, 30.0) * part.specular;
        const double light = std::min(1.5, (ref_mm * ref_mm) / (hit.t * hit.t));
        for (int k = 0; k < 3; ++k) col[k] = col[k] * (1 - hit.coverage) + std::min(255.0, shade * light * part.tint_bgr[k]) * hit.coverage;
        if (hit.coverage >= 0.5) {
          owner = part.instrument;
          best_t = hit.t;
        }
      }
      if (spec.smoke > 0) {
        const int hu = static_cast<int>(u + hz_u) % haze_.cols, hv = static_cast<int>(v + hz_v) % haze_.rows;
        const double a = std::clamp(spec.smoke * (0.4 + 0.9 * haze_.at<float>(hv, hu)), 0.0, 0.95);
        const double smoke_col[3] = {205, 205, 210};
        for (int k = 0; k < 3; ++k) col[k] = col[k] * (1 - a) + smoke_col[k] * a;
      }
      row[u] = cv::Vec3b(cv::saturate_cast<uchar>(col[0]), cv::saturate_cast<uchar>(col[1]), cv::saturate_cast<uchar>(col[2]));
      if (best_t > 0 && best_t < 1e29) zrow[u] = static_cast<float>(best_t / rn);
      if (owner >= 0) {
        mrow[u] = static_cast<uchar>(owner + 1);
        ++frame.instruments[static_cast<size_t>(owner)].mask_pixels;
      }
    }
  }
  ApplyImaging(frame.image, spec.imaging, cv::Mat());
  return frame;
}

StereoFrame LaparoscopeRenderer::RenderStereo(const LaparoscopeFrameSpec& spec, double baseline_mm) const {
  if (!(baseline_mm > 0 && baseline_mm < 50)) throw std::invalid_argument("stereo baseline must be in (0, 50) mm");
  StereoFrame out;
  out.baseline_mm = baseline_mm;
  out.left = Render(spec);
  LaparoscopeFrameSpec right = spec;
  Eigen::Isometry3d left_from_right = Eigen::Isometry3d::Identity();
  left_from_right.translation() = Eigen::Vector3d(baseline_mm, 0, 0);
  right.scene_from_camera = spec.scene_from_camera * left_from_right;
  right.imaging.noise_seed = spec.imaging.noise_seed + 7919;
  out.right = Render(right);
  return out;
}

}  // namespace st::vision
