// The 3D jaw model (vision/forceps/forceps_opening.h) with the shaft's axis from perspective, on rendered
// frames with ground truth: the opening from exact parts, and the parts' residual as a test of whether two
// tip positions are a forceps (the tracker's judge between closed and open readings).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "vision/forceps/forceps_opening.h"
#include "vision/forceps/forceps_scenes.h"
#include "vision/forceps/jaw_mirror.h"
#include "tests/vision/forceps_test_scenes.h"

using namespace st::vision;

namespace {

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 1e300 : v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

struct Sample {
  LaparoscopeFrame frame;
  ForcepsTruth truth;
};

std::vector<Sample> Frames(std::uint64_t tissue, std::uint64_t seed, int n) {
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(tissue));
  std::mt19937_64 rng(seed);
  std::vector<Sample> out;
  for (int k = 0; k < n; ++k) {
    const LaparoscopeFrameSpec spec = RandomForcepsFrame(rng, camera);
    out.push_back({renderer.Render(spec), ComputeForcepsTruth(camera, spec.scene_from_camera, spec.instruments.front())});
  }
  return out;
}

PartPoints TruthParts(const ForcepsTruth& t) { return {t.left_tip_px, t.right_tip_px, t.joint_px, t.shaft_point_px}; }

}  // namespace

TEST_CASE("forceps 3D jaw opening from exact parts, with the shaft's tilt from its edges", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  std::vector<double> errors, rms;
  int from_edges = 0;
  const auto frames = Frames(7, 41, 40);
  for (const auto& s : frames) {
    const auto fit = FitForcepsOpening(s.frame.image, camera, TruthParts(s.truth));
    REQUIRE(fit);
    from_edges += fit->axis_from_edges ? 1 : 0;
    errors.push_back(std::abs(fit->opening_rad - s.truth.opening_rad) * 180.0 / M_PI);
    rms.push_back(fit->rms_px);
  }
  WARN("3D opening from exact parts: axis from edges " << from_edges << "/" << frames.size() << ", error median " << Percentile(errors, 0.5)
                                                       << " p90 " << Percentile(errors, 0.9) << " deg, parts rms median " << Percentile(rms, 0.5)
                                                       << " p90 " << Percentile(rms, 0.9) << " px");
  CHECK(from_edges >= 0.8 * static_cast<double>(frames.size()));
  CHECK(Percentile(errors, 0.5) <= 3.0);
  CHECK(Percentile(errors, 0.9) <= 8.0);
}

// Open jaws read as closed (both tips on the longer jaw's tip), and closed jaws read as open (the second tip
// on clutter beside them, 0.7 jaw lengths from the joint and 30 degrees off): the model fits the true
// reading better in nearly every view. (A second tip on the axis' image line, halfway along closed jaws,
// is not told apart by geometry: open jaws in a plane holding the axis and the view ray project both tips
// onto that line, at any pair of distances. The image evidence and the length prior decide that case.)
TEST_CASE("forceps 3D jaw model tells a forceps' true tips from a closed reading of open jaws and from clutter beside closed jaws", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  int open_views = 0, open_told = 0, closed_views = 0, closed_told = 0;
  std::vector<double> true_rms, wrong_rms;
  for (const auto& s : Frames(8, 43, 60)) {
    const PartPoints truth = TruthParts(s.truth);
    const auto fit = FitForcepsOpening(s.frame.image, camera, truth);
    if (!fit || !fit->axis_from_edges) continue;
    PartPoints wrong = truth;
    bool open = false;
    if (s.truth.opening_rad > 0.4 && (truth.left - truth.right).norm() > 15.0) {
      open = true;
      const bool left_longer = (truth.left - truth.joint).norm() >= (truth.right - truth.joint).norm();
      wrong.left = wrong.right = left_longer ? truth.left : truth.right;
    } else if (s.truth.opening_rad < 0.1) {
      wrong.right = truth.joint + Eigen::Vector2d(Eigen::Rotation2Dd(0.52) * (0.7 * (truth.right - truth.joint)));
    } else {
      continue;
    }
    const auto wrong_fit = FitForcepsOpening(s.frame.image, camera, wrong);
    const bool told = !wrong_fit || wrong_fit->rms_px > fit->rms_px + 1.0;
    (open ? open_views : closed_views) += 1;
    (open ? open_told : closed_told) += told ? 1 : 0;
    true_rms.push_back(fit->rms_px);
    if (wrong_fit) wrong_rms.push_back(wrong_fit->rms_px);
  }
  WARN("3D jaw model: open views told from closed readings " << open_told << "/" << open_views << ", closed views told from clutter beside them "
                                                             << closed_told << "/" << closed_views << "; parts rms true median "
                                                             << Percentile(true_rms, 0.5) << ", wrong median " << Percentile(wrong_rms, 0.5) << " px");
  REQUIRE(open_views >= 10);
  REQUIRE(closed_views >= 5);
  CHECK(open_told >= 0.8 * open_views);
  CHECK(closed_told >= 0.8 * closed_views);
}

// The tracker judges its readings with the axis measured once per frame (FitJawModelOnAxis) and proposes
// the other jaw's tip from one (MirrorTipPx): on exact parts, one of the two mirror predictions lands on
// the true other tip, and the on-axis fit tells the closed readings of open jaws as the full fit does.
TEST_CASE("forceps jaw mirror predicts the other tip, and the on-axis fit judges readings", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  std::vector<double> mirror_px;
  int open_views = 0, told = 0;
  for (const auto& s : Frames(9, 47, 40)) {
    const PartPoints truth = TruthParts(s.truth);
    const auto axis = MeasureShaftAxis(s.frame.image, camera, truth);
    if (!axis || s.truth.opening_rad < 0.3) continue;
    const Eigen::Vector3d a = (s.truth.shaft_point_in_camera - s.truth.joint_in_camera).normalized();
    double nearest = 1e9;
    for (const auto& p : MirrorTipPx(camera, s.truth.joint_in_camera, a, s.truth.jaw_length_mm, truth.left, 1.2))
      nearest = std::min(nearest, (p - truth.right).norm());
    mirror_px.push_back(nearest);
    const auto fit = FitJawModelOnAxis(camera, *axis, truth);
    PartPoints closed = truth;
    closed.right = closed.left = (truth.left - truth.joint).norm() >= (truth.right - truth.joint).norm() ? truth.left : truth.right;
    const auto closed_fit = FitJawModelOnAxis(camera, *axis, closed);
    REQUIRE(fit);
    if ((truth.left - truth.right).norm() > 15.0) {
      ++open_views;
      told += !closed_fit || closed_fit->rms_px > fit->rms_px + 1.0 ? 1 : 0;
    }
  }
  WARN("jaw mirror: worst predicted-tip error " << Percentile(mirror_px, 1.0) << " px over " << mirror_px.size() << " views; on-axis fit told "
                                                << told << "/" << open_views << " closed readings of open jaws");
  REQUIRE(mirror_px.size() >= 10);
  CHECK(Percentile(mirror_px, 1.0) <= 0.5);
  CHECK(told >= 0.8 * open_views);
}

// Jaws near edge-on (the shorter jaw's tip over the longer jaw): a closed reading on the longer jaw's tip is
// fitted by moving the joint along the axis until that tip is a closed forceps' tip, so the mirror from the
// fit's joint falls back onto the long tip; from the joint on the axis at the joint's image point
// (AxisPointNearestRay) it lands on the short tip. The tracker proposes both.
TEST_CASE("forceps jaw mirror from the joint's image point finds the short tip of edge-on jaws a closed fit hides", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(12));
  std::mt19937_64 rng(53);
  std::vector<double> from_image_joint, from_closed_fit;
  for (int k = 0; k < 400 && from_image_joint.size() < 20; ++k) {
    const LaparoscopeFrameSpec spec = RandomForcepsFrame(rng, camera, 30.0, 1.0);
    const ForcepsTruth t = ComputeForcepsTruth(camera, spec.scene_from_camera, spec.instruments.front());
    const PartPoints truth = TruthParts(t);
    const bool left_long = (truth.left - truth.joint).norm() >= (truth.right - truth.joint).norm();
    const Eigen::Vector2d long_tip = left_long ? truth.left : truth.right, short_tip = left_long ? truth.right : truth.left;
    // Open, with the short tip within 6 px of the long jaw's image line: the views the forest misses.
    const Eigen::Vector2d u = (long_tip - truth.joint).normalized(), d = short_tip - truth.joint;
    if (t.opening_rad < 0.4 || std::abs(u.x() * d.y() - u.y() * d.x()) > 6.0 || (short_tip - long_tip).norm() < 12.0) continue;
    const LaparoscopeFrame frame = renderer.Render(spec);
    const auto axis = MeasureShaftAxis(frame.image, camera, truth);
    if (!axis) continue;
    PartPoints closed = truth;
    closed.left = closed.right = long_tip;
    const auto closed_fit = FitJawModelOnAxis(camera, *axis, closed);
    REQUIRE(closed_fit);
    const auto nearest = [&](const Eigen::Vector3d& joint) {
      double best = 1e9;
      for (const auto& p : MirrorTipPx(camera, joint, axis->axis_in_camera, t.jaw_length_mm, long_tip, 1.2)) best = std::min(best, (p - short_tip).norm());
      return best;
    };
    from_image_joint.push_back(nearest(AxisPointNearestRay(*axis, camera.ray(truth.joint))));
    from_closed_fit.push_back(nearest(closed_fit->joint_in_camera));
  }
  WARN("edge-on jaw mirror over " << from_image_joint.size() << " views: short tip error median from the joint's image point "
                                  << Percentile(from_image_joint, 0.5) << " p90 " << Percentile(from_image_joint, 0.9)
                                  << " px, from the closed fit's joint " << Percentile(from_closed_fit, 0.5) << " px");
  REQUIRE(from_image_joint.size() >= 10);
  CHECK(Percentile(from_image_joint, 0.5) <= 3.0);
  CHECK(Percentile(from_image_joint, 0.9) <= 7.0);
  CHECK(Percentile(from_closed_fit, 0.5) >= 8.0);
}

// An instrument with a clevis: where the shaft's silhouette ends looks like the toy's joint, and a reading
// with its joint there and both tips closed on the pivot (the clevis read as closed jaws) must fit the jaw
// model worse than the true parts: with the axis measured the joint's residual is the clevis' image length
// unless the jaws fold towards the camera, which the hinge's widest opening bounds (on these 30 views it is
// told apart with or without the bound).
TEST_CASE("forceps 3D jaw model on the measured axis tells a clevis read as closed jaws from the true parts", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  const InstrumentAppearance look = MarylandDissectorAppearance();
  ForcepsOpeningOptions options;
  options.shaft.clevis_jaws = look.clevis_length_mm / options.jaw_length_mm;
  ForcepsOpeningOptions unbounded = options;
  unbounded.max_opening_rad = 3.0;
  int views = 0, told = 0, told_unbounded = 0;
  for (const auto& [frame, t] : testing::RandomForcepsFrames(13, 61, 30, look)) {
    const PartPoints truth = TruthParts(t);
    const auto axis = MeasureShaftAxis(frame.image, camera, truth, options.shaft);
    if (!axis) continue;
    const Eigen::Vector3d a = (t.shaft_point_in_camera - t.joint_in_camera).normalized();
    const PartPoints clevis{t.joint_px, t.joint_px, camera.project(t.joint_in_camera + look.clevis_length_mm * a), t.shaft_point_px};
    const auto fit = FitJawModelOnAxis(camera, *axis, truth, options);
    REQUIRE(fit);
    ++views;
    const auto wrong = FitJawModelOnAxis(camera, *axis, clevis, options), wrong_unbounded = FitJawModelOnAxis(camera, *axis, clevis, unbounded);
    told += !wrong || wrong->rms_px > fit->rms_px + 1.0 ? 1 : 0;
    told_unbounded += !wrong_unbounded || wrong_unbounded->rms_px > fit->rms_px + 1.0 ? 1 : 0;
  }
  WARN("clevis read as closed jaws: told " << told << "/" << views << " with the hinge's bound, " << told_unbounded << " without");
  REQUIRE(views >= 20);
  CHECK(told >= 0.9 * views);
}
