// The tip-evidence diagnosis of the forceps part detector (vision/forceps/forceps_tip_evidence.h) and the
// training views it was used to judge.
#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "vision/forceps/forceps_model.h"
#include "vision/forceps/forceps_scenes.h"
#include "vision/forceps/forceps_tip_evidence.h"

using namespace st::vision;

TEST_CASE("tip evidence: nearest hypothesis per true tip, forest probability at it, groups by jaw length", "[vision][forceps]") {
  ForcepsTrainingOptions o;
  o.frames = 12;  // the priors need 3 closed and 3 open jaws; a third of the random frames are closed (as forceps_tracker_test)
  o.forest.trees = 4;
  const ForcepsModel model = TrainForcepsModel(o);
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(5));
  std::mt19937_64 rng(11);
  const LaparoscopeFrameSpec spec = RandomForcepsFrame(rng, camera);
  const ForcepsTruth truth = ComputeForcepsTruth(camera, spec.scene_from_camera, spec.instruments.front());
  const cv::Mat grey = InstrumentChannel(renderer.Render(spec).image, model.channel);
  const std::vector<Eigen::Vector2d> hypotheses = {truth.left_tip_px + Eigen::Vector2d(3, 4), truth.right_tip_px + Eigen::Vector2d(0, 12)};
  const TipEvidence e = MeasureTipEvidence(grey, truth, *model.forest, hypotheses);
  CHECK(e.nearest_hypothesis_px[0] <= 5.0 + 1e-9);
  CHECK(e.nearest_hypothesis_px[1] <= 12.0 + 1e-9);
  CHECK(e.jaw_px[0] == Approx((truth.left_tip_px - truth.joint_px).norm()));
  for (double p : e.tip_probability) CHECK((p >= 0.0 && p <= 1.0));
  TipEvidenceFigures figures;
  figures.short_jaw_px = 1e6;  // every jaw counts as short
  figures.Add(e);
  CHECK(figures.short_jaws.tips == 2);
  CHECK(figures.long_jaws.tips == 0);
  CHECK(figures.short_jaws.within_10px == (e.nearest_hypothesis_px[1] <= 10.0 ? 2 : 1));
  CHECK(figures.short_jaws.within_5px >= 1);
  // Without hypotheses nothing is near.
  const TipEvidence none = MeasureTipEvidence(grey, truth, *model.forest, {});
  CHECK(none.nearest_hypothesis_px[0] > 1e8);
  CHECK(none.tip_probability[0] == Approx(e.tip_probability[0]));
}

TEST_CASE("forceps training refuses views beyond the image's eight symmetries", "[vision][forceps]") {
  ForcepsTrainingOptions o;
  o.views_per_frame = 9;
  CHECK_FALSE(o.Check().empty());
  o.views_per_frame = 0;
  CHECK_FALSE(o.Check().empty());
  o.views_per_frame = 8;
  o.jaw_middle_per_frame = -1;
  CHECK_FALSE(o.Check().empty());
  o.jaw_middle_per_frame = 0;
  CHECK(o.Check().empty());
}
