#include "vision/forceps/forceps_scenes.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace st::vision {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Uniform in [range[0], range[1]].
double Draw(std::mt19937_64& rng, const double* range) { return range[0] + (range[1] - range[0]) * std::uniform_real_distribution<double>(0.0, 1.0)(rng); }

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

std::string InstrumentRandomisation::Check() const {
  const auto range = [](const double* r, double lo, double hi) { return r[0] >= lo && r[1] >= r[0] && r[1] <= hi; };
  if (!range(jaw_length_mm, 1.5, 39) || !range(shaft_radius_mm, 0.3, 9)) return "jaw_length_mm and shaft_radius_mm out of the renderer's limits";
  if (!range(shaft_level, 0, 255) || !range(steel_level, 0, 255)) return "levels must lie in [0, 255]";
  if (!range(shaft_blue_tint, 0.5, 1.5) || !range(steel_red_tint, 0.5, 1.5)) return "tints must lie in [0.5, 1.5]";
  if (!range(shaft_specular, 0, 3) || !range(steel_specular, 0, 3)) return "speculars must lie in [0, 3]";
  if (!(clevis_share >= 0 && clevis_share <= 1 && jpeg_share >= 0 && jpeg_share <= 1)) return "shares must lie in [0, 1]";
  if (!range(clevis_length_jaws, 0, 1.5)) return "clevis_length_jaws must lie in [0, 1.5]";
  if (!range(clevis_radius_at_shaft, 0.05, 1.5) || !range(clevis_radius_at_joint, 0.05, 1.5) || !range(jaw_radius_at_joint, 0.05, 1.5))
    return "radius shares must lie in [0.05, 1.5]";
  if (!range(jaw_taper, 0.1, 1)) return "jaw_taper must lie in [0.1, 1]";
  if (!range(blur_sigma_px, 0, 5) || !range(noise_sigma, 0, 30) || !range(gain, 0.2, 3) || !range(jpeg_quality, 1, 100))
    return "camera ranges out of their limits";
  return "";
}

InstrumentAppearance RandomAppearance(std::mt19937_64& rng, const InstrumentRandomisation& r, double jaw_length_mm) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  InstrumentAppearance a;
  a.shaft_level = Draw(rng, r.shaft_level);
  const double blue = Draw(rng, r.shaft_blue_tint);
  a.shaft_tint_bgr = Eigen::Vector3d(blue, 1.0, 2.0 - blue);
  a.shaft_specular = Draw(rng, r.shaft_specular);
  const bool clevis = uni(rng) < r.clevis_share;
  const double clevis_jaws = Draw(rng, r.clevis_length_jaws), at_shaft = Draw(rng, r.clevis_radius_at_shaft), at_joint = Draw(rng, r.clevis_radius_at_joint);
  a.clevis_length_mm = clevis ? clevis_jaws * jaw_length_mm : 0.0;
  a.clevis_radius_at_shaft = at_shaft;
  a.clevis_radius_at_joint = std::min(at_joint, at_shaft);
  a.jaw_radius_at_joint = Draw(rng, r.jaw_radius_at_joint);
  a.jaw_radius_at_tip = a.jaw_radius_at_joint * Draw(rng, r.jaw_taper);
  a.jaw_level = Draw(rng, r.steel_level);
  a.clevis_level = std::clamp(a.jaw_level * (0.9 + 0.2 * uni(rng)), 0.0, 255.0);
  a.jaw_specular = Draw(rng, r.steel_specular);
  a.steel_tint_bgr = Eigen::Vector3d(1.0, 1.0, Draw(rng, r.steel_red_tint));
  return a;
}

void RandomiseInstrument(std::mt19937_64& rng, const InstrumentRandomisation& r, LaparoscopeFrameSpec& spec) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  LaparoscopeInstrument& ins = spec.instruments.front();
  ins.jaw_length_mm = Draw(rng, r.jaw_length_mm);
  ins.shaft_radius_mm = Draw(rng, r.shaft_radius_mm);
  ins.appearance = RandomAppearance(rng, r, ins.jaw_length_mm);
  spec.imaging.blur_sigma_px = Draw(rng, r.blur_sigma_px);
  spec.imaging.noise_sigma = Draw(rng, r.noise_sigma);
  spec.imaging.gain = Draw(rng, r.gain);
  const bool jpeg = uni(rng) < r.jpeg_share;
  const double quality = Draw(rng, r.jpeg_quality);
  spec.imaging.jpeg_quality = jpeg ? static_cast<int>(std::lround(quality)) : 0;
}

InstrumentAppearance ForcepsAppearance(const std::string& name, std::uint64_t seed) {
  if (name == "toy") return ToyGrasperAppearance();
  if (name == "maryland") return MarylandDissectorAppearance();
  if (name == "random") {
    std::mt19937_64 rng(seed * 7919u + 17u);
    return RandomAppearance(rng, InstrumentRandomisation{}, 12.0);
  }
  throw std::invalid_argument("instrument appearance must be toy, maryland or random, not '" + name + "'");
}

namespace {

LaparoscopeFrameSpec DrawForcepsFrame(std::mt19937_64& rng, const PinholeCamera& camera, double margin_px, double edge_on_share,
                                      const InstrumentRandomisation* randomisation) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  ForcepsTruthOptions truth_options;
  truth_options.margin_px = margin_px;
  for (;;) {
    LaparoscopeFrameSpec spec;
    spec.instruments.emplace_back();
    if (randomisation) RandomiseInstrument(rng, *randomisation, spec);
    LaparoscopeInstrument& ins = spec.instruments.front();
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
    if (randomisation) {
      spec.imaging.noise_seed = rng();
    } else {
      spec.imaging = VideoImaging(rng());
    }
    spec.haze_phase = uni(rng);
    if (ComputeForcepsTruth(camera, spec.scene_from_camera, ins, truth_options).all_in_image) return spec;
  }
}

}  // namespace

LaparoscopeFrameSpec RandomForcepsFrame(std::mt19937_64& rng, const PinholeCamera& camera, double margin_px, double edge_on_share) {
  return DrawForcepsFrame(rng, camera, margin_px, edge_on_share, nullptr);
}

LaparoscopeFrameSpec RandomForcepsFrame(std::mt19937_64& rng, const PinholeCamera& camera, double margin_px, double edge_on_share,
                                        const InstrumentRandomisation& r) {
  if (auto e = r.Check(); !e.empty()) throw std::invalid_argument("instrument randomisation: " + e);
  return DrawForcepsFrame(rng, camera, margin_px, edge_on_share, &r);
}

std::vector<ForcepsSequenceFrame> ForcepsSequence(std::uint64_t seed, const PinholeCamera& camera, int frames, int leave_frame,
                                                  const InstrumentAppearance& appearance) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double phase[5] = {2 * kPi * uni(rng), 2 * kPi * uni(rng), 2 * kPi * uni(rng), 2 * kPi * uni(rng), 2 * kPi * uni(rng)};
  const double yaw0 = 2 * kPi * uni(rng), roll0 = 2 * kPi * uni(rng);
  std::vector<ForcepsSequenceFrame> out;
  for (int f = 0; f < frames; ++f) {
    const double t = f / 30.0;
    ForcepsSequenceFrame frame;
    LaparoscopeInstrument ins;
    ins.appearance = appearance;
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
