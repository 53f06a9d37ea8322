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
