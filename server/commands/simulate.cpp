// smart-trocar simulate: rendered frame sequences with exact ground truth, deterministic per seed.
//   --scene trocar:    the trocar camera looking at the ceiling poster with an instrument in the port
//   --scene endoscope: laparoscope frames with one to three instruments
//   --scene stereo:    the same as left/right pairs
// Writes DIR/frames/NNNNNN.png (stereo: NNNNNN_left.png, NNNNNN_right.png), DIR/masks/..., and
// DIR/truth.json; the trocar scene also writes the poster, camera, rig and catalog files it used.
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "vision/poster/palette.h"
#include "vision/poster/poster_design.h"
#include "vision/render/laparoscope_renderer.h"
#include "vision/render/trocar_motion.h"
#include "vision/render/trocar_renderer.h"
#include "vision/rig/instrument_catalog.h"
#include "vision/rig/rig.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string FrameName(int n) {
  std::ostringstream s;
  s << std::setw(6) << std::setfill('0') << n;
  return s.str();
}

json PoseJson(const Eigen::Isometry3d& t) {
  const Eigen::Quaterniond q(t.linear());
  const Eigen::Vector3d p = t.translation();
  return {{"position_mm", {p.x(), p.y(), p.z()}}, {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
json Vec(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }

void Write(const fs::path& path, const cv::Mat& image) {
  if (!cv::imwrite(path.string(), image)) throw std::runtime_error("cannot write " + path.string());
}

void SimulateTrocar(const fs::path& out, int frames, std::uint64_t seed, const std::string& profile, double px_per_mm, double fps) {
  st::vision::PosterDesignOptions design;
  design.px_per_mm = px_per_mm;
  const auto map = st::vision::DesignPoster(design);
  const cv::Mat art = st::vision::RenderPosterArt(map);
  st::vision::SavePosterMap(map, out / "poster.json");
  Write(out / map.png, art);
  st::vision::CeilingClutterOptions clutter;
  clutter.seed = seed;
  auto scene = std::make_shared<st::vision::CeilingScene>(map, art, clutter);
  const auto camera = st::vision::StandardTrocarCamera();
  st::vision::SaveCamera(camera, out / "camera.yaml");
  st::vision::Rig rig;
  rig.camera = camera;
  rig.trocar_from_camera = st::vision::DefaultTrocarFromCamera();
  st::vision::SaveRig(rig, out / "rig.json");
  const auto catalog = st::vision::DefaultInstrumentCatalog();
  {
    json j;
    j["instruments"] = json::array();
    for (const auto& i : catalog.instruments)
      j["instruments"].push_back({{"code", {st::vision::PaletteName(i.colour0), st::vision::PaletteName(i.colour1)}}, {"name", i.name}, {"type", i.type},
                                  {"marker_radius_mm", i.marker_radius_mm}, {"marker_to_tip_mm", i.marker_to_tip_mm}, {"shaft_diameter_mm", i.shaft_diameter_mm}});
    std::ofstream(out / "instruments.json") << j.dump(2) << "\n";
  }
  const st::vision::TrocarRenderer renderer(camera, scene);

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const auto& tool = catalog.instruments[static_cast<size_t>(rng() % catalog.instruments.size())];
  st::vision::TrocarMotionOptions motion;
  motion.seed = seed;
  motion.profile = profile == "hesitant" ? st::vision::MotionProfile::kHesitant : st::vision::MotionProfile::kSmooth;
  motion.spin_deg = 360.0 * uni(rng);
  motion.fps = fps;
  motion.pivot_in_room = Eigen::Vector3d(200 * (uni(rng) - 0.5), 200 * (uni(rng) - 0.5), 1390 + 200 * uni(rng));
  motion.instrument.colour0 = tool.colour0;
  motion.instrument.colour1 = tool.colour1;
  motion.instrument.marker_radius_mm = tool.marker_radius_mm;
  motion.instrument.marker_to_tip_mm = tool.marker_to_tip_mm;
  motion.instrument.shaft_diameter_mm = tool.shaft_diameter_mm;
  // Keep the disc 40-200 mm from the lens: disc distance ~ marker_to_tip - insertion - 90 mm (rig height).
  motion.insertion_min_mm = std::max(0.0, tool.marker_to_tip_mm - 90.0 - 190.0);
  motion.insertion_max_mm = tool.marker_to_tip_mm - 90.0 - 55.0;
  const auto path = st::vision::GenerateTrocarMotion(motion, frames);
  auto occluders = st::vision::RandomOccluders(seed, 2, 30, 160, camera.width, camera.height);
  std::vector<Eigen::Vector2d> drift;
  for (size_t k = 0; k < occluders.size(); ++k) drift.push_back({4 * (uni(rng) - 0.5), 4 * (uni(rng) - 0.5)});
  const double gain = 0.6 + 0.6 * uni(rng), kelvin = 3000 + 3500 * uni(rng);

  json truth;
  truth["scene"] = "trocar";
  truth["seed"] = seed;
  truth["fps"] = fps;
  truth["profile"] = profile;
  truth["poster"] = "poster.json";
  truth["camera"] = "camera.yaml";
  truth["rig"] = "rig.json";
  truth["instrument"] = {{"code", tool.code_text()}, {"name", tool.name}};
  truth["pivot_in_room_mm"] = Vec(motion.pivot_in_room);
  truth["imaging"] = {{"gain", gain}, {"colour_temperature_k", kelvin}, {"blur_sigma_px", 0.7}, {"noise_sigma", 3}, {"jpeg_quality", 85}};
  truth["frames"] = json::array();
  fs::create_directories(out / "frames");
  fs::create_directories(out / "masks");
  Eigen::Isometry3d previous = Eigen::Isometry3d::Identity();
  for (int n = 0; n < frames; ++n) {
    const auto& sample = path[static_cast<size_t>(n)];
    st::vision::TrocarFrameSpec spec;
    spec.room_from_camera = sample.room_from_trocar * rig.trocar_from_camera;
    spec.trocar_from_camera = rig.trocar_from_camera;
    spec.instrument = sample.instrument;
    for (size_t k = 0; k < occluders.size(); ++k) occluders[k].centre_px += drift[k];
    spec.occluders = occluders;
    spec.imaging.gain = gain;
    spec.imaging.colour_temperature_k = kelvin;
    spec.imaging.blur_sigma_px = 0.7;
    spec.imaging.noise_sigma = 3;
    spec.imaging.jpeg_quality = 85;
    spec.imaging.noise_seed = seed * 100003 + static_cast<std::uint64_t>(n);
    if (n > 0) {  // half a frame of exposure: the image motion of the view centre's ceiling point
      const Eigen::Vector3d ray = spec.room_from_camera.linear().col(2);
      const Eigen::Vector3d hit = spec.room_from_camera.translation() + (-spec.room_from_camera.translation().z() / ray.z()) * ray;
      const Eigen::Vector3d in_prev = previous.inverse() * hit;
      const Eigen::Vector2d moved = camera.project(in_prev) - Eigen::Vector2d(camera.cx, camera.cy);
      spec.imaging.motion_blur_px = 0.5 * moved;
    }
    previous = spec.room_from_camera;
    const auto frame = renderer.Render(spec);
    Write(out / "frames" / (FrameName(n) + ".png"), frame.image);
    Write(out / "masks" / (FrameName(n) + "_occluders.png"), frame.occluder_mask);
    Write(out / "masks" / (FrameName(n) + "_instrument.png"), frame.instrument_mask * 127);
    json f;
    f["frame"] = n;
    f["t_s"] = sample.t_s;
    f["room_from_camera"] = PoseJson(spec.room_from_camera);
    f["room_from_trocar"] = PoseJson(sample.room_from_trocar);
    const auto& it = frame.instrument;
    f["instrument"] = {{"present", it.present},
                       {"code", tool.code_text()},
                       {"insertion_mm", it.state.insertion_mm},
                       {"tilt_x_deg", it.state.tilt_x_rad * 180 / M_PI},
                       {"tilt_y_deg", it.state.tilt_y_rad * 180 / M_PI},
                       {"tilt_deg", it.in_trocar.tilt_rad * 180 / M_PI},
                       {"roll_deg", it.state.roll_rad * 180 / M_PI},
                       {"tip_mm", Vec(it.tip_in_room)},
                       {"axis_in_room", Vec(it.axis_in_room)},
                       {"disc_centre_in_camera_mm", Vec(it.disc_centre_in_camera)},
                       {"disc_centre_px", Vec(it.disc_centre_px)},
                       {"rim_visible_fraction", it.rim_visible_fraction}};
    f["motion_blur_px"] = Vec(spec.imaging.motion_blur_px);
    json crosses = json::array();
    for (const auto& c : frame.crosses) {
      json pts = json::array();
      for (size_t k = 0; k < c.points_px.size(); ++k) pts.push_back({c.points_px[k].x(), c.points_px[k].y(), c.visible[k]});
      crosses.push_back({{"id", c.id}, {"visible_points", c.visible_points}, {"points_px_visible", pts}});
    }
    f["crosses"] = crosses;
    f["masks"] = {{"occluders", "masks/" + FrameName(n) + "_occluders.png"}, {"instrument", "masks/" + FrameName(n) + "_instrument.png"}};
    truth["frames"].push_back(f);
  }
  std::ofstream(out / "truth.json") << truth.dump(1) << "\n";
}

st::vision::PinholeCamera EndoscopeCamera() {
  auto c = st::vision::PinholeCamera::FromFieldOfView(640, 480, 80.0 * M_PI / 180.0);
  c.distortion[0] = -0.12;
  c.distortion[1] = 0.02;
  return c;
}

void SimulateEndoscope(const fs::path& out, int frames, std::uint64_t seed, bool stereo, double baseline_mm, double fps) {
  const auto camera = EndoscopeCamera();
  st::vision::SaveCamera(camera, out / "camera.yaml");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  st::vision::LaparoscopeSceneOptions scene;
  scene.seed = seed;
  scene.tissue_normal = Eigen::Vector3d(0.3 * (uni(rng) - 0.5), 0.3 * (uni(rng) - 0.5), -1.0);
  scene.tissue_point = Eigen::Vector3d(0, 0, 80 + 30 * uni(rng));
  const st::vision::LaparoscopeRenderer renderer(camera, scene);
  const int count = 1 + static_cast<int>(rng() % 3);
  struct Track {
    Eigen::Vector3d centre, amplitude, freq, phase, entry;
    double open_freq;
  };
  std::vector<Track> tracks;
  for (int k = 0; k < count; ++k) {
    Track t;
    const double side = (k % 2 == 0 ? -1.0 : 1.0);
    t.centre = Eigen::Vector3d(side * (8 + 10 * uni(rng)), 6 * (uni(rng) - 0.5), 55 + 15 * uni(rng));
    t.amplitude = Eigen::Vector3d(8, 6, 6);
    t.freq = Eigen::Vector3d(0.1 + 0.3 * uni(rng), 0.1 + 0.3 * uni(rng), 0.05 + 0.2 * uni(rng));
    t.phase = Eigen::Vector3d(6.28 * uni(rng), 6.28 * uni(rng), 6.28 * uni(rng));
    t.entry = Eigen::Vector3d(side * (90 + 40 * uni(rng)), (k == 2 ? -1 : 1) * (40 + 30 * uni(rng)), -20);  // port outside the view
    t.open_freq = 0.2 + 0.4 * uni(rng);
    tracks.push_back(t);
  }
  // Half of the sequences have surgical smoke drifting through, at 0.15-0.5 density.
  const double smoke_base = uni(rng) < 0.5 ? 0.0 : 0.15 + 0.35 * uni(rng);
  json truth;
  truth["scene"] = stereo ? "stereo" : "endoscope";
  truth["seed"] = seed;
  truth["fps"] = fps;
  truth["camera"] = "camera.yaml";
  if (stereo) truth["baseline_mm"] = baseline_mm;
  truth["frames"] = json::array();
  fs::create_directories(out / "frames");
  fs::create_directories(out / "masks");
  for (int n = 0; n < frames; ++n) {
    const double t = n / fps;
    st::vision::LaparoscopeFrameSpec spec;
    for (const auto& tr : tracks) {
      st::vision::LaparoscopeInstrument ins;
      for (int a = 0; a < 3; ++a) ins.tip_in_scene[a] = tr.centre[a] + tr.amplitude[a] * std::sin(2 * M_PI * tr.freq[a] * t + tr.phase[a]);
      ins.axis_in_scene = (tr.entry - ins.tip_in_scene).normalized();
      ins.jaw_opening_rad = 0.5 * (1 + std::sin(2 * M_PI * tr.open_freq * t));
      ins.roll_rad = 0.3 * std::sin(0.7 * t + tr.phase[0]);
      spec.instruments.push_back(ins);
    }
    spec.smoke = smoke_base > 0 ? std::clamp(smoke_base * (1.0 + 0.3 * std::sin(0.3 * t)), 0.0, 1.0) : 0.0;
    spec.haze_phase = t;
    spec.imaging.noise_sigma = 2;
    spec.imaging.vignetting = 0.4;
    spec.imaging.jpeg_quality = 90;
    spec.imaging.noise_seed = seed * 7907 + static_cast<std::uint64_t>(n);
    json f;
    f["frame"] = n;
    f["t_s"] = t;
    f["smoke"] = spec.smoke;
    auto instruments_json = [&](const st::vision::LaparoscopeFrame& fr) {
      json a = json::array();
      for (size_t k = 0; k < fr.instruments.size(); ++k) {
        const auto& it = fr.instruments[k];
        a.push_back({{"id", k + 1}, {"tip_in_camera_mm", Vec(it.tip_in_camera)}, {"tip_px", Vec(it.tip_px)}, {"tip_in_image", it.tip_in_image},
                     {"axis_in_camera", Vec(it.axis_in_camera)}, {"axis_px", {Vec(it.axis_px0), Vec(it.axis_px1)}}, {"mask_pixels", it.mask_pixels},
                     {"jaw_opening_deg", spec.instruments[k].jaw_opening_rad * 180 / M_PI}});
      }
      return a;
    };
    if (stereo) {
      const auto pair = renderer.RenderStereo(spec, baseline_mm);
      Write(out / "frames" / (FrameName(n) + "_left.png"), pair.left.image);
      Write(out / "frames" / (FrameName(n) + "_right.png"), pair.right.image);
      Write(out / "masks" / (FrameName(n) + "_left.png"), pair.left.mask * 80);
      Write(out / "masks" / (FrameName(n) + "_right.png"), pair.right.mask * 80);
      f["left"] = instruments_json(pair.left);
      f["right"] = instruments_json(pair.right);
    } else {
      const auto frame = renderer.Render(spec);
      Write(out / "frames" / (FrameName(n) + ".png"), frame.image);
      Write(out / "masks" / (FrameName(n) + ".png"), frame.mask * 80);
      f["instruments"] = instruments_json(frame);
    }
    f["mask_note"] = "mask value = 80 * instrument id (1..3), 0 tissue";
    truth["frames"].push_back(f);
  }
  std::ofstream(out / "truth.json") << truth.dump(1) << "\n";
}

int Simulate(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar simulate --scene trocar|endoscope|stereo --frames N --seed S --out DIR",
                     "Renders a frame sequence with exact ground truth (poses, instrument states, visible crosses, tips, masks) into DIR; "
                     "the same seed gives the same files.");
  args.option("scene", "KIND", "trocar, endoscope or stereo", std::nullopt, true)
      .option("frames", "N", "number of frames", "30")
      .option("seed", "S", "random seed", "1")
      .option("out", "DIR", "output folder (created)", std::nullopt, true)
      .option("profile", "P", "trocar motion: smooth or hesitant", "smooth")
      .option("fps", "HZ", "frame rate of the sequence", "30")
      .option("baseline-mm", "MM", "stereo baseline", "5")
      .option("px-per-mm", "N", "trocar scene: poster art resolution", "4");
  args.parse(argv);
  const std::string kind = args.get("scene"), profile = args.get("profile");
  const long long frames = args.get_int("frames");
  if (frames < 1 || frames > 100000) throw st::cli::UsageError("--frames must be in 1..100000");
  if (profile != "smooth" && profile != "hesitant") throw st::cli::UsageError("--profile must be smooth or hesitant, got '" + profile + "'");
  const double fps = args.get_double("fps");
  if (!(fps > 0 && fps <= 1000)) throw st::cli::UsageError("--fps must be in (0, 1000]");
  const auto seed = static_cast<std::uint64_t>(args.get_int("seed"));
  const fs::path out = args.get("out");
  fs::create_directories(out);
  if (kind == "trocar") SimulateTrocar(out, static_cast<int>(frames), seed, profile, args.get_double("px-per-mm"), fps);
  else if (kind == "endoscope") SimulateEndoscope(out, static_cast<int>(frames), seed, false, 0, fps);
  else if (kind == "stereo") SimulateEndoscope(out, static_cast<int>(frames), seed, true, args.get_double("baseline-mm"), fps);
  else throw st::cli::UsageError("--scene must be trocar, endoscope or stereo, got '" + kind + "'");
  std::cout << "{\"scene\": \"" << kind << "\", \"frames\": " << frames << ", \"out\": \"" << out.string() << "\"}\n";
  return 0;
}

const st::cli::RegisterCommand kSimulate("", "simulate", "render frames with ground truth: trocar, endoscope or stereo scenes", Simulate);

}  // namespace
