#include "vision/forceps/forceps_scenes.h"

#include <cmath>

namespace st::vision {
namespace {

constexpr double kPi = 3.14159265358979323846;

ImagingOptions VideoImaging(std::uint64_t noise_seed) {
  ImagingOptions imaging;
  imaging.blur_sigma_px = 0.7;
  imaging.noise_sigma = 3.0;
  imaging.noise_seed = noise_seed;
  return imaging;
}

}  // namespace

PinholeCamera ForcepsCamera() { return PinholeCamera::FromFieldOfView(640, 480, 70.0 * kPi / 180.0); }

LaparoscopeSceneOptions ForcepsTissue(std::uint64_t seed) {
  LaparoscopeSceneOptions scene;
  scene.tissue_point = Eigen::Vector3d(0, 0, 130);
  scene.seed = seed;
  return scene;
}

LaparoscopeFrameSpec RandomForcepsFrame(std::mt19937_64& rng, const PinholeCamera& camera, double margin_px, double edge_on_share) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  ForcepsTruthOptions truth_options;
  truth_options.margin_px = margin_px;
  for (;;) {
    LaparoscopeFrameSpec spec;
    LaparoscopeInstrument ins;
    const double z = 55.0 + 45.0 * uni(rng);
    const Eigen::Vector2d px(camera.width * uni(rng), camera.height * uni(rng));
    ins.tip_in_scene = camera.ray(px) * (z / camera.ray(px).z());
    const double yaw = 2 * kPi * uni(rng);
    ins.axis_in_scene = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), -(0.2 + 0.7 * uni(rng))).normalized();
    ins.roll_rad = 2 * kPi * uni(rng);
    // Roll 0 opens the jaws across the view (they open along axis x z); a quarter turn puts their plane
    // through the optical axis.
    if (edge_on_share > 0 && uni(rng) < edge_on_share)
      ins.roll_rad = (uni(rng) < 0.5 ? 0.5 : -0.5) * kPi + (2 * uni(rng) - 1) * 25.0 * kPi / 180.0;
    ins.jaw_opening_rad = uni(rng) < 0.33 ? 0.08 * uni(rng) : 1.0 * uni(rng);
    spec.instruments.push_back(ins);
    spec.imaging = VideoImaging(rng());
    spec.haze_phase = uni(rng);
    if (ComputeForcepsTruth(camera, spec.scene_from_camera, ins, truth_options).all_in_image) return spec;
  }
}

std::vector<ForcepsSequenceFrame> ForcepsSequence(std::uint64_t seed, const PinholeCamera& camera, int frames, int leave_frame) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double phase[5] = {2 * kPi * uni(rng), 2 * kPi * uni(rng), 2 * kPi * uni(rng), 2 * kPi * uni(rng), 2 * kPi * uni(rng)};
  const double yaw0 = 2 * kPi * uni(rng), roll0 = 2 * kPi * uni(rng);
  std::vector<ForcepsSequenceFrame> out;
  for (int f = 0; f < frames; ++f) {
    const double t = f / 30.0;
    ForcepsSequenceFrame frame;
    LaparoscopeInstrument ins;
    const double z = 77.0 + 17.0 * std::sin(2 * kPi * t / 6.0 + phase[0]);
    Eigen::Vector2d px(0.5 * camera.width + 0.28 * camera.width * std::sin(2 * kPi * t / 8.0 + phase[1]),
                       0.5 * camera.height + 0.25 * camera.height * std::sin(2 * kPi * t / 5.3 + phase[2]));
    // Withdrawal: a sideways slide of up to 1.6 image widths, so that every part leaves the view.
    double away = 0;
    if (leave_frame >= 0) {
      const int k = f - leave_frame;
      if (k >= 0 && k < 8) away = (k + 1) / 8.0;
      else if (k >= 8 && k < 20) away = 1.0;
      else if (k >= 20 && k < 28) away = 1.0 - (k - 19) / 8.0;
      frame.away = k >= 0 && k < 28;
    }
    px.x() += 1.6 * camera.width * away;
    ins.tip_in_scene = camera.ray(px) * (z / camera.ray(px).z());
    const double yaw = yaw0 + 0.6 * std::sin(2 * kPi * t / 7.0 + phase[3]);
    ins.axis_in_scene = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), -(0.55 + 0.25 * std::sin(2 * kPi * t / 4.0 + phase[4]))).normalized();
    ins.roll_rad = roll0 + 2 * kPi * t / 12.0;  // surgeons roll the jaws to face the tissue
    ins.jaw_opening_rad = 0.45 * (1.0 - std::cos(2 * kPi * t / 3.0));
    frame.spec.instruments.push_back(ins);
    frame.spec.imaging = VideoImaging(seed * 1000003u + static_cast<std::uint64_t>(f));
    frame.spec.haze_phase = t * 0.1;
    frame.truth = ComputeForcepsTruth(camera, frame.spec.scene_from_camera, ins);
    out.push_back(std::move(frame));
  }
  return out;
}

}  // namespace st::vision
