// The trocar issue's standard conditions, for tests: 640x480, 70 degrees across, k1 = -0.22, k2 = 0.06;
// the default 1500x1200 mm poster on a cluttered ceiling; camera 1100-1700 mm below it, within 300 mm of
// its centre, tilted up to 20 degrees about both axes, any yaw; noise 3, blur 0.7, gain 0.6-1.2, JPEG 85,
// two occluders of 30-160 px.
#pragma once
#include <memory>
#include <random>

#include "vision/geometry/ceiling_pose.h"
#include "vision/poster/poster_design.h"
#include "vision/render/trocar_renderer.h"

namespace st::testing {

inline vision::PinholeCamera StandardTrocarCamera() {
  vision::PinholeCamera c = vision::PinholeCamera::FromFieldOfView(640, 480, 70.0 * M_PI / 180.0);
  c.distortion[0] = -0.22;
  c.distortion[1] = 0.06;
  return c;
}

struct StandardCeiling {
  vision::PosterMap map;
  std::shared_ptr<const vision::CeilingScene> scene;
  vision::PinholeCamera camera;
  std::unique_ptr<vision::TrocarRenderer> renderer;
};

inline const StandardCeiling& Ceiling() {
  static const StandardCeiling ceiling = [] {
    StandardCeiling s;
    s.map = vision::DesignPoster(vision::PosterDesignOptions{});
    s.scene = std::make_shared<vision::CeilingScene>(s.map, vision::RenderPosterArt(s.map), vision::CeilingClutterOptions{});
    s.camera = StandardTrocarCamera();
    s.renderer = std::make_unique<vision::TrocarRenderer>(s.camera, s.scene);
    return s;
  }();
  return ceiling;
}

inline Eigen::Isometry3d RandomStandardPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> depth(1100, 1700), radius(0, 300), angle(-M_PI, M_PI), tilt(-20, 20);
  const double r = radius(rng), phi = angle(rng);
  return vision::LookingUpPose({r * std::cos(phi), r * std::sin(phi), depth(rng)}, angle(rng), tilt(rng) * M_PI / 180,
                               tilt(rng) * M_PI / 180);
}

inline vision::ImagingOptions StandardImaging(std::mt19937& rng) {
  std::uniform_real_distribution<double> gain(0.6, 1.2);
  vision::ImagingOptions o;
  o.gain = gain(rng);
  o.noise_sigma = 3.0;
  o.blur_sigma_px = 0.7;
  o.jpeg_quality = 85;
  o.noise_seed = rng();
  return o;
}

inline vision::TrocarFrameSpec StandardFrame(const Eigen::Isometry3d& room_from_camera, std::mt19937& rng) {
  vision::TrocarFrameSpec spec;
  spec.room_from_camera = room_from_camera;
  spec.imaging = StandardImaging(rng);
  spec.occluders = vision::RandomOccluders(rng(), 2, 30, 160, 640, 480);
  return spec;
}

}  // namespace st::testing
