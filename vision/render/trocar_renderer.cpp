#include "vision/render/trocar_renderer.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "vision/poster/palette.h"

namespace st::vision {
namespace {

inline float Clamp01(float x) { return x < 0 ? 0 : (x > 1 ? 1 : x); }

void DrawOccluder(const Occluder& o, cv::Mat& bgr, cv::Mat& mask) {
  const cv::Point2f c(static_cast<float>(o.centre_px.x()), static_cast<float>(o.centre_px.y()));
  const cv::Size2f axes(static_cast<float>(0.5 * o.size_px), static_cast<float>(0.5 * o.size_px * o.aspect));
  const double deg = o.angle_rad * 180.0 / M_PI;
  const cv::RotatedRect box(c, cv::Size2f(2 * axes.width, 2 * axes.height), static_cast<float>(deg));
  const cv::Scalar colour(o.bgr[0], o.bgr[1], o.bgr[2]);
  switch (o.kind) {
    case Occluder::Kind::kHead: {
      cv::ellipse(bgr, box, colour, cv::FILLED, cv::LINE_AA);
      // A theatre cap: a lighter band across one side of the head.
      const cv::RotatedRect cap(c + cv::Point2f(static_cast<float>(0.2 * axes.width * std::cos(o.angle_rad)),
                                                static_cast<float>(0.2 * axes.width * std::sin(o.angle_rad))),
                                cv::Size2f(1.4f * axes.width, 1.6f * axes.height), static_cast<float>(deg));
      cv::ellipse(bgr, cap, cv::Scalar(150, 160, 90), cv::FILLED, cv::LINE_AA);
      break;
    }
    case Occluder::Kind::kArm: {
      cv::ellipse(bgr, box, colour, cv::FILLED, cv::LINE_AA);
      break;
    }
    case Occluder::Kind::kLampHousing: {
      cv::ellipse(bgr, box, colour, cv::FILLED, cv::LINE_AA);
      const cv::RotatedRect ring(c, cv::Size2f(1.3f * axes.width, 1.3f * axes.height), static_cast<float>(deg));
      cv::ellipse(bgr, ring, cv::Scalar(250, 250, 250), std::max(2, static_cast<int>(0.08 * o.size_px)), cv::LINE_AA);
      break;
    }
  }
  cv::ellipse(mask, box, cv::Scalar(255), cv::FILLED, cv::LINE_8);
}

}  // namespace

std::vector<Occluder> RandomOccluders(std::uint64_t seed, int count, double min_px, double max_px, int width, int height) {
  if (count < 0 || !(min_px > 0) || max_px < min_px) throw std::invalid_argument("occluders: need count >= 0 and 0 < min_px <= max_px");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<Occluder> out;
  const std::array<cv::Vec3b, 4> skin{{{120, 150, 200}, {90, 120, 170}, {60, 80, 120}, {140, 170, 215}}};
  const std::array<cv::Vec3b, 3> gown{{{140, 120, 60}, {120, 140, 70}, {150, 110, 80}}};
  for (int i = 0; i < count; ++i) {
    Occluder o;
    const double r = uni(rng);
    o.kind = r < 0.45 ? Occluder::Kind::kHead : (r < 0.8 ? Occluder::Kind::kArm : Occluder::Kind::kLampHousing);
    o.size_px = min_px + (max_px - min_px) * uni(rng);
    o.centre_px = {uni(rng) * (width - 1), uni(rng) * (height - 1)};
    o.angle_rad = uni(rng) * M_PI;
    switch (o.kind) {
      case Occluder::Kind::kHead:
        o.aspect = 0.75 + 0.2 * uni(rng);
        o.bgr = skin[static_cast<size_t>(uni(rng) * skin.size()) % skin.size()];
        break;
      case Occluder::Kind::kArm:
        o.aspect = 0.22 + 0.15 * uni(rng);
        o.bgr = uni(rng) < 0.5 ? skin[static_cast<size_t>(uni(rng) * skin.size()) % skin.size()] : gown[static_cast<size_t>(uni(rng) * gown.size()) % gown.size()];
        break;
      case Occluder::Kind::kLampHousing:
        o.aspect = 0.9 + 0.1 * uni(rng);
        o.bgr = {95, 98, 100};
        break;
    }
    out.push_back(o);
  }
  return out;
}

TrocarRenderer::TrocarRenderer(const PinholeCamera& camera, std::shared_ptr<const CeilingScene> scene, bool trilinear)
    : camera_(camera), trilinear_(trilinear), scene_(std::move(scene)) {
  if (auto e = camera.Check(); !e.empty()) throw std::invalid_argument("trocar renderer camera: " + e);
  if (!scene_) throw std::invalid_argument("trocar renderer needs a ceiling scene");
  const int w = camera.width, h = camera.height;
  const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
  ray_x_.resize(n);
  ray_y_.resize(n);
  ray_dn_.resize(n);
  std::vector<Eigen::Vector2d> rays(n);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) rays[static_cast<size_t>(v) * w + u] = camera.undistort_to_normalized({double(u), double(v)});
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      const size_t l = static_cast<size_t>(v) * w + std::max(u - 1, 0), r = static_cast<size_t>(v) * w + std::min(u + 1, w - 1);
      const size_t t = static_cast<size_t>(std::max(v - 1, 0)) * w + u, b = static_cast<size_t>(std::min(v + 1, h - 1)) * w + u;
      const double dnx = (rays[r] - rays[l]).norm() / (static_cast<double>(std::min(u + 1, w - 1) - std::max(u - 1, 0)));
      const double dny = (rays[b] - rays[t]).norm() / (static_cast<double>(std::min(v + 1, h - 1) - std::max(v - 1, 0)));
      ray_x_[i] = static_cast<float>(rays[i].x());
      ray_y_[i] = static_cast<float>(rays[i].y());
      ray_dn_[i] = static_cast<float>(std::sqrt(dnx * dny));
    }
  vignette_profile_ = MakeVignetteProfile(w, h);
}

void TrocarRenderer::RenderCeiling(const Eigen::Isometry3d& room_from_camera, cv::Mat& bgr) const {
  const int w = camera_.width, h = camera_.height;
  bgr.create(h, w, CV_8UC3);
  const Eigen::Matrix3f R = room_from_camera.linear().cast<float>();
  const Eigen::Vector3f c = room_from_camera.translation().cast<float>();
  if (!(c.z() > 0)) throw std::invalid_argument("the camera must be below the ceiling (room z > 0), got z = " + std::to_string(c.z()));
  const PlanarTexture& poster = scene_->poster();
  const PlanarTexture& ceiling = scene_->ceiling();
  const float r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2), r10 = R(1, 0), r11 = R(1, 1), r12 = R(1, 2), r20 = R(2, 0), r21 = R(2, 1), r22 = R(2, 2);
  for (int v = 0; v < h; ++v) {
    uchar* row = bgr.ptr<uchar>(v);
    const size_t base = static_cast<size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      const float x = ray_x_[base + u], y = ray_y_[base + u];
      const float dz = r20 * x + r21 * y + r22;
      float col[3] = {60, 60, 60};  // a ray that never meets the ceiling sees the dark room
      if (dz < -1e-4f) {
        const float dx = r00 * x + r01 * y + r02, dy = r10 * x + r11 * y + r12;
        const float t = -c.z() / dz;
        const float px = c.x() + t * dx, py = c.y() + t * dy;
        const float footprint = t * ray_dn_[base + u] / std::sqrt(-dz);
        const PlanarTexture& tex = poster.Contains(px, py) ? poster : ceiling;
        if (trilinear_) tex.Sample(px, py, footprint, col);
        else tex.SampleNearestLevel(px, py, footprint, col);
      }
      row[3 * u] = static_cast<uchar>(col[0] + 0.5f);
      row[3 * u + 1] = static_cast<uchar>(col[1] + 0.5f);
      row[3 * u + 2] = static_cast<uchar>(col[2] + 0.5f);
    }
  }
}

void TrocarRenderer::RenderInstrument(const TrocarFrameSpec& spec, const InstrumentPoseInTrocar& pose, cv::Mat& bgr, cv::Mat& mask) const {
  const InstrumentState& st = *spec.instrument;
  const Eigen::Isometry3d camera_from_trocar = spec.trocar_from_camera.inverse();
  const Eigen::Vector3d C = camera_from_trocar * pose.disc_centre;
  const Eigen::Vector3d U = camera_from_trocar.linear() * pose.axis_u;
  const Eigen::Vector3d H = camera_from_trocar.linear() * pose.half0_dir;
  const Eigen::Vector3d A = camera_from_trocar * Eigen::Vector3d::Zero();
  const Eigen::Vector3d E1 = U.cross(H);
  const double R = st.marker_radius_mm, rim = 1.5, rs = 0.5 * st.shaft_diameter_mm;
  const double s_disc = (pose.disc_centre).dot(pose.axis_u), s_top = s_disc + 150.0;  // handle above the disc

  // Image bounding box of the disc and of the shaft's part in front of the camera.
  int u0 = camera_.width, v0 = camera_.height, u1 = -1, v1 = -1;
  auto grow = [&](const Eigen::Vector3d& p, double radius_mm) {
    if (p.z() < 1.0) return;
    const Eigen::Vector2d px = camera_.project(p);
    const double pr = radius_mm * camera_.fx / p.z() * 1.5 + 3;
    u0 = std::min(u0, static_cast<int>(std::floor(px.x() - pr)));
    u1 = std::max(u1, static_cast<int>(std::ceil(px.x() + pr)));
    v0 = std::min(v0, static_cast<int>(std::floor(px.y() - pr)));
    v1 = std::max(v1, static_cast<int>(std::ceil(px.y() + pr)));
  };
  for (int k = 0; k < 64; ++k) {
    const double a = 2 * M_PI * k / 64;
    grow(C + R * (std::cos(a) * H + std::sin(a) * E1), 1.0);
  }
  // The shaft from the pivot to the handle, clipped to the part 5 mm or more in front of the lens; the
  // clipped end projects beyond the image border, which the bounding box then reaches.
  const double near_z = 5.0;
  const Eigen::Vector3d s0 = A, s1 = A + s_top * U;
  if (s0.z() >= near_z || s1.z() >= near_z) {
    double a0 = 0, a1 = 1;
    if (s0.z() < near_z) a0 = (near_z - s0.z()) / (s1.z() - s0.z());
    if (s1.z() < near_z) a1 = (near_z - s0.z()) / (s1.z() - s0.z());
    for (int k = 0; k <= 32; ++k) grow(s0 + (a0 + (a1 - a0) * k / 32.0) * (s1 - s0), rs);
  }
  u0 = std::max(u0, 0);
  v0 = std::max(v0, 0);
  u1 = std::min(u1, camera_.width - 1);
  v1 = std::min(v1, camera_.height - 1);
  if (u0 > u1 || v0 > v1) return;

  const cv::Vec3b c0 = PaletteBgr(st.colour0), c1 = PaletteBgr(st.colour1);
  const Eigen::Vector3d glare_centre = C + R * (spec.disc_glare_at.x() * H + spec.disc_glare_at.y() * E1);
  const double glare_radius = R / 3.0;
  const double cdotU = C.dot(U);
  for (int v = v0; v <= v1; ++v) {
    uchar* row = bgr.ptr<uchar>(v);
    uchar* mrow = mask.ptr<uchar>(v);
    for (int u = u0; u <= u1; ++u) {
      const size_t i = static_cast<size_t>(v) * camera_.width + u;
      const Eigen::Vector3d r(ray_x_[i], ray_y_[i], 1.0);
      const double dn = ray_dn_[i];
      // Disc.
      double td = -1, ad = 0;
      double disc_col[3] = {0, 0, 0};
      const double denom = r.dot(U);
      if (std::abs(denom) > 1e-9) {
        const double t = cdotU / denom;
        if (t > 0) {
          const Eigen::Vector3d q = t * r - C;
          const double rho = q.norm();
          const double fp = t * dn / std::sqrt(std::abs(denom));
          ad = Clamp01(static_cast<float>((R - rho) / fp + 0.5));
          if (ad > 0) {
            td = t;
            const double w_half0 = Clamp01(static_cast<float>(q.dot(H) / fp + 0.5));
            const double w_face = Clamp01(static_cast<float>((R - rim - rho) / fp + 0.5));
            double glare = 0;
            if (spec.disc_glare > 0) {
              const double g = (t * r - glare_centre).norm() / glare_radius;
              glare = spec.disc_glare * std::exp(-g * g * 2.0);
            }
            for (int k = 0; k < 3; ++k) {
              const double face = w_half0 * c0[k] + (1 - w_half0) * c1[k];
              const double lit = w_face * face + (1 - w_face) * 20.0;
              disc_col[k] = lit + glare * (255.0 - lit);
            }
          }
        }
      }
      // Shaft: the cylinder |(p - A) x U| = rs, for axial positions 0..s_top.
      double ts = -1, as = 0;
      double shaft_col[3] = {0, 0, 0};
      const Eigen::Vector3d rxu = r.cross(U);
      const double rxu2 = rxu.squaredNorm();
      if (rxu2 > 1e-12) {
        const double dperp = std::abs(A.dot(rxu)) / std::sqrt(rxu2);
        // Ray parameter of the closest approach to the axis: minimises |t r - A - s U|.
        const double rr = r.dot(r), ru = r.dot(U), ar = A.dot(r), au = A.dot(U);
        const double tc = (ar - ru * au) / (rr - ru * ru);
        if (tc > 0) {
          const double fp = tc * dn / std::sqrt(r.norm());
          as = Clamp01(static_cast<float>((rs - dperp) / fp + 0.5));
          if (as > 0) {
            // Front hit (or the closest approach for a silhouette pixel).
            const double half_chord = dperp < rs ? std::sqrt(rs * rs - dperp * dperp) / std::sqrt(rxu2 / rr) / std::sqrt(rr) : 0.0;
            const double t = std::max(1e-6, tc - half_chord);
            const Eigen::Vector3d p = t * r;
            const double s = (p - A).dot(U);
            if (s >= 0 && s <= s_top) {
              ts = t;
              Eigen::Vector3d n = p - A - s * U;
              const double nn = n.norm();
              n = nn > 1e-9 ? Eigen::Vector3d(n / nn) : Eigen::Vector3d(-r.normalized());
              const double facing = std::abs(n.dot(r.normalized()));
              const double spec_hl = std::pow(facing, 24.0);
              const double shade = 0.35 + 0.45 * facing;
              const double base[3] = {78, 76, 74};  // dark coated steel
              for (int k = 0; k < 3; ++k) shaft_col[k] = std::min(255.0, base[k] * shade * 1.6 + 150.0 * spec_hl);
            } else {
              as = 0;
            }
          }
        }
      }
      if (ad <= 0 && as <= 0) continue;
      // Composite far first, then near.
      double out[3] = {double(row[3 * u]), double(row[3 * u + 1]), double(row[3 * u + 2])};
      auto over = [&](const double* col, double alpha) {
        for (int k = 0; k < 3; ++k) out[k] = out[k] * (1 - alpha) + col[k] * alpha;
      };
      const bool disc_nearer = ad > 0 && (as <= 0 || td < ts);
      if (disc_nearer) {
        if (as > 0) over(shaft_col, as);
        over(disc_col, ad);
      } else {
        if (ad > 0) over(disc_col, ad);
        over(shaft_col, as);
      }
      for (int k = 0; k < 3; ++k) row[3 * u + k] = cv::saturate_cast<uchar>(out[k]);
      if (disc_nearer ? ad >= 0.5 : (as < 0.5 && ad >= 0.5)) mrow[u] = 1;
      else if (as >= 0.5) mrow[u] = 2;
    }
  }
}

TrocarFrame TrocarRenderer::Render(const TrocarFrameSpec& spec) const {
  TrocarFrame frame;
  frame.room_from_camera = spec.room_from_camera;
  RenderCeiling(spec.room_from_camera, frame.image);
  frame.occluder_mask = cv::Mat::zeros(camera_.height, camera_.width, CV_8U);
  frame.instrument_mask = cv::Mat::zeros(camera_.height, camera_.width, CV_8U);
  for (const auto& o : spec.occluders)
    if (!o.in_front_of_instrument) DrawOccluder(o, frame.image, frame.occluder_mask);

  InstrumentTruth& it = frame.instrument;
  if (spec.instrument && spec.instrument->present) {
    it.present = true;
    it.state = *spec.instrument;
    it.in_trocar = PoseInTrocar(*spec.instrument);
    RenderInstrument(spec, it.in_trocar, frame.image, frame.instrument_mask);
    frame.occluder_mask.setTo(0, frame.instrument_mask > 0);
    const Eigen::Isometry3d camera_from_trocar = spec.trocar_from_camera.inverse();
    const Eigen::Isometry3d room_from_trocar = spec.room_from_camera * camera_from_trocar;
    it.disc_centre_in_camera = camera_from_trocar * it.in_trocar.disc_centre;
    it.disc_centre_px = camera_.project(it.disc_centre_in_camera);
    it.tip_in_room = room_from_trocar * it.in_trocar.tip;
    it.axis_in_room = room_from_trocar.linear() * it.in_trocar.axis_u;
  }
  for (const auto& o : spec.occluders)
    if (o.in_front_of_instrument) DrawOccluder(o, frame.image, frame.occluder_mask);

  if (it.present) {
    const Eigen::Isometry3d camera_from_trocar = spec.trocar_from_camera.inverse();
    const Eigen::Vector3d U = camera_from_trocar.linear() * it.in_trocar.axis_u;
    const Eigen::Vector3d H = camera_from_trocar.linear() * it.in_trocar.half0_dir, E1 = U.cross(H);
    int seen = 0;
    const int samples = 90;
    for (int k = 0; k < samples; ++k) {
      const double a = 2 * M_PI * k / samples;
      const Eigen::Vector3d p = it.disc_centre_in_camera + (it.state.marker_radius_mm - 0.75) * (std::cos(a) * H + std::sin(a) * E1);
      if (p.z() <= 0) continue;
      const Eigen::Vector2d px = camera_.project(p);
      const int iu = static_cast<int>(std::lround(px.x())), iv = static_cast<int>(std::lround(px.y()));
      if (iu < 0 || iv < 0 || iu >= camera_.width || iv >= camera_.height) continue;
      if (frame.occluder_mask.at<uchar>(iv, iu) == 0) ++seen;
    }
    it.rim_visible_fraction = static_cast<double>(seen) / samples;
  }

  if (scene_->has_map()) {
    const Eigen::Isometry3d camera_from_room = spec.room_from_camera.inverse();
    for (const auto& cross : scene_->map().crosses) {
      CrossTruth ct;
      ct.id = cross.id;
      bool any = false;
      for (const auto& f : cross.features) {
        const Eigen::Vector3d p = camera_from_room * f.p_in_room;
        Eigen::Vector2d px(-1, -1);
        bool vis = false;
        if (p.z() > 1.0) {
          px = camera_.project(p);
          const int iu = static_cast<int>(std::lround(px.x())), iv = static_cast<int>(std::lround(px.y()));
          if (px.x() >= 0 && px.y() >= 0 && px.x() <= camera_.width - 1 && px.y() <= camera_.height - 1) {
            any = true;
            vis = frame.occluder_mask.at<uchar>(iv, iu) == 0 && frame.instrument_mask.at<uchar>(iv, iu) == 0;
          }
        }
        ct.points_px.push_back(px);
        ct.visible.push_back(vis ? 1 : 0);
        ct.visible_points += vis ? 1 : 0;
      }
      if (any) frame.crosses.push_back(std::move(ct));
    }
  }
  ApplyImaging(frame.image, spec.imaging, vignette_profile_);
  return frame;
}

}  // namespace st::vision
