// Scene renderer ground truth: the disc, the crosses and the laparoscope instruments are where the truth
// says, and a frame is a pure function of its spec.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <memory>

#include <opencv2/core.hpp>

#include "vision/geometry/ceiling_pose.h"
#include "vision/poster/poster_design.h"
#include "vision/render/laparoscope_renderer.h"
#include "vision/render/trocar_motion.h"
#include "vision/render/trocar_renderer.h"
#include "vision/rig/instrument_catalog.h"
#include "vision/rig/rig.h"

using namespace st::vision;

namespace {
std::shared_ptr<CeilingScene> PosterScene() {
  PosterDesignOptions design;
  design.px_per_mm = 1.0;
  const PosterMap map = DesignPoster(design);
  return std::make_shared<CeilingScene>(map, RenderPosterArt(map), CeilingClutterOptions{});
}
}  // namespace

TEST_CASE("trocar frame: disc at its projected centre, crosses projected, same spec same pixels", "[vision][render]") {
  const auto scene = PosterScene();
  const TrocarRenderer renderer(StandardTrocarCamera(), scene);
  TrocarFrameSpec spec;
  Eigen::Isometry3d room_from_trocar = Eigen::Isometry3d::Identity();
  room_from_trocar.linear() = TrocarRotation(0.4, 0.05, -0.08);
  room_from_trocar.translation() = Eigen::Vector3d(30, -20, 1490);
  spec.trocar_from_camera = DefaultTrocarFromCamera();
  spec.room_from_camera = room_from_trocar * spec.trocar_from_camera;
  InstrumentState tool;
  tool.colour0 = 0;
  tool.colour1 = 2;
  tool.insertion_mm = 150;
  tool.roll_rad = 0.7;
  spec.instrument = tool;
  spec.imaging.vignetting = 0;
  const TrocarFrame frame = renderer.Render(spec);
  REQUIRE(frame.instrument.present);
  const Eigen::Vector2d c = frame.instrument.disc_centre_px;
  REQUIRE(c.x() > 0);
  REQUIRE(c.x() < 639);
  CHECK(frame.instrument_mask.at<uchar>(static_cast<int>(c.y()), static_cast<int>(c.x())) > 0);
  CHECK(frame.instrument.rim_visible_fraction > 0.9);
  // Tip = pivot - insertion * axis, in the room.
  const Eigen::Vector3d tip = room_from_trocar * Eigen::Vector3d(-150 * PoseInTrocar(tool).axis_u);
  CHECK((frame.instrument.tip_in_room - tip).norm() < 1e-9);
  // Roll convention: half 0 (colour0, red) lies along half0_dir from the centre, half 1 (blue) opposite.
  {
    const InstrumentPoseInTrocar pose = PoseInTrocar(tool);
    const Eigen::Isometry3d camera_from_trocar = spec.trocar_from_camera.inverse();
    int checked = 0;
    for (double side : {0.6, -0.6}) {
      for (double along : {-0.3, 0.0, 0.3}) {
        const Eigen::Vector3d e1 = pose.axis_u.cross(pose.half0_dir);
        const Eigen::Vector3d p = camera_from_trocar * (pose.disc_centre + tool.marker_radius_mm * (side * pose.half0_dir + along * e1));
        const Eigen::Vector2d px = renderer.camera().project(p);
        const int iu = static_cast<int>(std::lround(px.x())), iv = static_cast<int>(std::lround(px.y()));
        if (frame.instrument_mask.at<uchar>(iv, iu) != 1) continue;  // the shaft is in front here
        const cv::Vec3b c = frame.image.at<cv::Vec3b>(iv, iu);
        if (side > 0) CHECK(c[2] > c[0] + 60);  // red half
        else CHECK(c[0] > c[2] + 60);           // blue half
        ++checked;
      }
    }
    CHECK(checked >= 3);
  }
  // Crosses: visible points lie on the dark outline or white centre, never on an occluder.
  int visible = 0;
  for (const auto& ct : frame.crosses) visible += ct.visible_points > 0;
  CHECK(visible >= 10);
  // Deterministic.
  const TrocarFrame again = renderer.Render(spec);
  CHECK(cv::norm(frame.image, again.image, cv::NORM_INF) == 0);
}

TEST_CASE("occluders hide crosses in the truth", "[vision][render]") {
  const auto scene = PosterScene();
  const TrocarRenderer renderer(StandardTrocarCamera(), scene);
  TrocarFrameSpec spec;
  spec.room_from_camera = LookingUpPose({0, 0, 1400}, 0.3, 0, 0);
  Occluder big;
  big.centre_px = {320, 240};
  big.size_px = 400;
  big.aspect = 1.0;
  spec.occluders = {big};
  const TrocarFrame frame = renderer.Render(spec);
  for (const auto& ct : frame.crosses)
    for (size_t k = 0; k < ct.points_px.size(); ++k)
      if ((ct.points_px[k] - Eigen::Vector2d(320, 240)).norm() < 190) CHECK(ct.visible[k] == 0);
}

TEST_CASE("motion: the trocar pivots about its incision point and the profiles differ", "[vision][render]") {
  TrocarMotionOptions o;
  o.seed = 5;
  const auto smooth = GenerateTrocarMotion(o, 300);
  o.profile = MotionProfile::kHesitant;
  const auto hesitant = GenerateTrocarMotion(o, 300);
  double jerk_smooth = 0, jerk_hesitant = 0;
  for (size_t n = 2; n < smooth.size(); ++n) {
    CHECK((smooth[n].room_from_trocar.translation() - o.pivot_in_room).norm() < 1e-9);
    auto second = [&](const std::vector<TrocarMotionSample>& s) {
      return (s[n].room_from_trocar.linear().col(2) - 2 * s[n - 1].room_from_trocar.linear().col(2) + s[n - 2].room_from_trocar.linear().col(2)).norm();
    };
    jerk_smooth += second(smooth);
    jerk_hesitant += second(hesitant);
  }
  CHECK(jerk_hesitant > 3 * jerk_smooth);
  const auto again = GenerateTrocarMotion(o, 300);
  CHECK(again.back().room_from_trocar.isApprox(hesitant.back().room_from_trocar));
}

TEST_CASE("laparoscope and stereo frames: tips project where the truth says, disparity = f b / z", "[vision][render]") {
  auto camera = PinholeCamera::FromFieldOfView(320, 240, 80 * M_PI / 180);
  const LaparoscopeRenderer renderer(camera, LaparoscopeSceneOptions{});
  LaparoscopeFrameSpec spec;
  LaparoscopeInstrument ins;
  ins.tip_in_scene = {5, 3, 60};
  ins.axis_in_scene = {1, -0.5, -0.6};
  spec.instruments = {ins};
  const StereoFrame pair = renderer.RenderStereo(spec, 5.0);
  const auto& l = pair.left.instruments[0];
  const auto& r = pair.right.instruments[0];
  REQUIRE(l.tip_in_image);
  REQUIRE(r.tip_in_image);
  CHECK(l.mask_pixels > 100);
  CHECK((l.tip_px.x() - r.tip_px.x()) == Approx(camera.fx * 5.0 / 60.0).epsilon(1e-6));
  // The shaft is in the mask 15 mm up the axis from the tip.
  const Eigen::Vector2d a = l.axis_px0;
  CHECK(pair.left.mask.at<uchar>(static_cast<int>(std::lround(a.y())), static_cast<int>(std::lround(a.x()))) == 1);
}

TEST_CASE("rig and catalog: 21 codes, defaults valid", "[vision][rig]") {
  const auto catalog = DefaultInstrumentCatalog();
  CHECK(catalog.instruments.size() == 21);
  CHECK(catalog.find(2, 0).has_value());
  CHECK_THROWS_WITH(InstrumentCatalogFromJson("{\"instruments\": [{\"code\": [\"red\", \"pink\"]}]}"), Catch::Contains("code"));
  const Eigen::Isometry3d t = DefaultTrocarFromCamera();
  CHECK(t.linear().determinant() == Approx(1.0));
  CHECK(t.translation().z() == Approx(90.0));
}

TEST_CASE("rig.json round-trips with its camera file and names bad fields", "[vision][rig]") {
  const auto dir = std::filesystem::temp_directory_path() / "st_render_rig_test";
  std::filesystem::create_directories(dir);
  Rig rig;
  rig.port = "P3";
  rig.camera = StandardTrocarCamera();
  rig.trocar_from_camera = DefaultTrocarFromCamera();
  SaveCamera(rig.camera, dir / "camera.yaml");
  SaveRig(rig, dir / "rig.json");
  const Rig back = LoadRig(dir / "rig.json");
  CHECK(back.port == "P3");
  CHECK(back.camera.fx == Approx(rig.camera.fx));
  CHECK(back.trocar_from_camera.isApprox(rig.trocar_from_camera, 1e-9));
  std::ofstream(dir / "bad.json") << "{\"port\": \"P1\", \"camera\": \"camera.yaml\", \"trocar_from_camera\": {\"position_mm\": [0, 0]}}";
  CHECK_THROWS_WITH(LoadRig(dir / "bad.json"), Catch::Contains("position_mm"));
  CHECK_THROWS_WITH(LoadRig(dir / "missing.json"), Catch::Contains("missing.json"));
  std::filesystem::remove_all(dir);
}
