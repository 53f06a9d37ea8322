// The CRF's open-only mode, used by the tracker to challenge a closed reading: it never returns one
// hypothesis for both tips, and it reports the tips' temporal share of the posterior.
#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "vision/forceps/forceps_crf.h"

using namespace st::vision;

TEST_CASE("the forceps CRF in open-only mode pairs two distinct tips", "[vision][forceps]") {
  // Closed jaws drawn as one bar from the joint (200, 240) to the tip (300, 240), shaft to the left.
  cv::Mat grey(480, 640, CV_8U, cv::Scalar(120));
  cv::line(grey, {60, 240}, {300, 240}, cv::Scalar(30), 12);
  const EdgeMap edges(grey, cv::Rect(0, 0, 640, 480), ConnectivityOptions{});
  PartCandidates c;
  c.joints = {{Eigen::Vector2d(200, 240), 0.8}};
  c.shafts = {{Eigen::Vector2d(100, 240), 0.8}};
  // The strong tip at the bar's end, a weak one part-way along it.
  c.tips = {{Eigen::Vector2d(300, 240), 0.9}, {Eigen::Vector2d(260, 246), 0.3}};
  ForcepsPriors priors;
  priors.closed.mean = Eigen::Vector2d(0, 0);
  priors.open.mean = Eigen::Vector2d(-0.3, 0.3);
  priors.outlier_share = 0.15;
  const PartPoints previous{Eigen::Vector2d(300, 240), Eigen::Vector2d(300, 240), Eigen::Vector2d(200, 240), Eigen::Vector2d(100, 240)};
  const auto any = InferForcepsPose(c, edges, priors, 400, previous);
  REQUIRE(any);
  CHECK(any->closed);
  CHECK((any->parts.left - any->parts.right).norm() < 1e-9);
  CHECK(any->temporal_tips == Approx(0.0).margin(1e-9));
  ForcepsCrfOptions open_only;
  open_only.require_open = true;
  const auto open = InferForcepsPose(c, edges, priors, 400, previous, open_only);
  REQUIRE(open);
  CHECK_FALSE(open->closed);
  CHECK((open->parts.left - open->parts.right).norm() > 30.0);
  // The weak tip is 40.4 px from the previous tips, at the default sigma of 30 px.
  CHECK(open->temporal_tips == Approx(-(40.0 * 40.0 + 36.0) / (2.0 * 30.0 * 30.0)).epsilon(1e-6));
  // One tip hypothesis cannot make an open configuration.
  c.tips.pop_back();
  CHECK_FALSE(InferForcepsPose(c, edges, priors, 400, previous, open_only));
}
