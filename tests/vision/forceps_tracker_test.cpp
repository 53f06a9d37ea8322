// The CRF forceps tracker (vision/forceps) on rendered 640x480 laparoscope sequences with ground truth, with
// the tolerances: strict PCP at alpha 0.5 at least 90 %, jaw opening error median at most 5
// degrees, re-acquisition within 5 frames after the instrument leaves the view and returns, both tips within
// 10 px in at least 90 % of frames. Speed is measured by `smart-trocar bench forceps`, not here.
#include <catch2/catch.hpp>

#include <algorithm>
#include <memory>

#include <opencv2/imgproc.hpp>

#include "forceps_test_model.h"
#include "vision/forceps/forceps_evaluation.h"

using namespace st::vision;

namespace {

std::shared_ptr<const ForcepsModel> Model() { return st::testing::ForcepsTestModel(); }

// For the cases that need a forest but not a good one (exact votes, refused input): trains in a fraction of a second.
std::shared_ptr<const ForcepsModel> SmallModel() {
  static const auto model = [] {
    ForcepsTrainingOptions o;
    o.frames = 12;  // 6 held the priors' 3 closed and 3 open jaws by the draws' luck, which the gate's patch sampling moved
    o.forest.trees = 4;
    return std::make_shared<const ForcepsModel>(TrainForcepsModel(o));
  }();
  return model;
}

double MedianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 1e300 : v[v.size() / 2];
}

}  // namespace

TEST_CASE("the flat part forest votes exactly as OpenCV's RTrees", "[vision][forceps]") {
  const auto model = SmallModel();
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(9));
  std::mt19937_64 rng(3);
  const LaparoscopeFrame frame = renderer.Render(RandomForcepsFrame(rng, camera));
  const cv::Mat grey = InstrumentChannel(frame.image, model->channel);
  const HogField field(grey, cv::Rect(100, 100, 300, 200));
  float f[HogField::kFeatures];
  int compared = 0;
  for (int j = field.j0(); j < field.j1(); j += 3)
    for (int i = field.i0(); i < field.i1(); i += 3) {
      field.features(i, j, f);
      const PartProbabilities ours = model->forest->Probabilities(field, i, j), opencv = model->forest->OpenCvProbabilities(f);
      for (int c = 0; c < kPartClasses; ++c) REQUIRE(ours[static_cast<size_t>(c)] == Approx(opencv[static_cast<size_t>(c)]).margin(1e-6));
      ++compared;
    }
  CHECK(compared > 100);
}

TEST_CASE("the HOG field is the same whatever region it was computed for", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(9));
  std::mt19937_64 rng(4);
  cv::Mat grey;
  cv::cvtColor(renderer.Render(RandomForcepsFrame(rng, camera)).image, grey, cv::COLOR_BGR2GRAY);
  const HogField full(grey, cv::Rect(0, 0, grey.cols, grey.rows)), part(grey, cv::Rect(203, 151, 90, 70));
  for (int j = part.j0(); j < part.j1(); ++j)
    for (int i = part.i0(); i < part.i1(); ++i)
      for (int k = 0; k < HogField::kFeatures; k += 7) REQUIRE(part.feature(i, j, k) == Approx(full.feature(i, j, k)).margin(1e-5));
  CHECK_THROWS_AS(HogField(cv::Mat(), cv::Rect(0, 0, 10, 10)), std::invalid_argument);
  CHECK_THROWS_AS(HogField(grey, cv::Rect(-50, -50, 10, 10)), std::invalid_argument);
}

// Two 96-frame sequences (jaws opening and closing, motion, part of a roll, a withdrawal from the view in
// frames 40 to 67 and the return), tracked once per process for the tests below.
namespace {

constexpr int kSequenceFrames = 96, kLeaveFrame = 40;

const ForcepsSequenceFigures& SequenceFigures() {
  static const ForcepsSequenceFigures figures = [] {
    const PinholeCamera camera = ForcepsCamera();
    ForcepsTrackerOptions options;
    options.camera = camera;
    ForcepsTracker tracker(Model(), options);
    ForcepsSequenceFigures all;
    for (std::uint64_t seed : {21u, 22u}) {
      const LaparoscopeRenderer renderer(camera, ForcepsTissue(seed + 50));
      all.Add(RunForcepsSequence(renderer, ForcepsSequence(seed, camera, kSequenceFrames, kLeaveFrame), tracker));
    }
    return all;
  }();
  return figures;
}

}  // namespace

TEST_CASE("forceps pose on rendered sequences: strict PCP, re-detection after a withdrawal, lost while away", "[vision][forceps]") {
  const ForcepsSequenceFigures& all = SequenceFigures();
  REQUIRE(all.scored > 60);
  const double pcp = static_cast<double>(all.pcp_correct) / (2.0 * all.scored);
  WARN("forceps: strict PCP (alpha 0.5) " << pcp << " over " << all.scored << " frames");
  CHECK(pcp >= 0.90);
  // Found again, joint within half a jaw, within 5 frames of the instrument's return, without re-initialisation.
  REQUIRE(all.reacquisition_joint_frames.size() == 2);
  for (int frames : all.reacquisition_joint_frames) {
    CHECK(frames >= 0);
    CHECK(frames <= 5);
  }
  // The figures on these two sequences: with this 50-frame model, trained in this case's own process
  // as CTest runs it, both tips are within 10 px in 0.98-0.99 of the frames (figures differ when another case
  // trained a forest first: OpenCV's forest draws on a global random generator), the opening error median
  // is about 2 degrees, and the tips' re-acquisition (counted over frames with every part in view) meets the
  // issue. Over more sequences `smart-trocar eval forceps --seed S` gives 0.94-0.99 on seeds 1-8 (was
  // 0.84-0.97 before the tracker proposed and judged the tips of jaws seen edge-on, one lying over the other).
  const double tips = static_cast<double>(all.both_tips_within) / all.scored;
  WARN("forceps: both tips within 10 px " << tips << ", opening error median " << MedianOf(all.opening_error_deg) << " deg");
  CHECK(tips >= 0.90);
  CHECK(MedianOf(all.opening_error_deg) <= 5.0);
  REQUIRE(all.reacquisition_frames.size() == 2);
  for (int frames : all.reacquisition_frames) CHECK((frames >= 0 && frames <= 5));
  // While the instrument is out of view the tracker says so.
  CHECK(all.withdrawn_reported_lost >= 0.8 * all.withdrawn_frames);
  // A frame of tissue alone gives no forceps.
  ForcepsTrackerOptions options;
  options.camera = ForcepsCamera();
  ForcepsTracker tracker(Model(), options);
  const LaparoscopeRenderer renderer(options.camera, ForcepsTissue(31));
  CHECK(tracker.track(renderer.Render(LaparoscopeFrameSpec{}).image).status == ForcepsStatus::kLost);
}

TEST_CASE("forceps tracker refuses bad options and bad frames", "[vision][forceps]") {
  ForcepsTrackerOptions options;
  options.camera = ForcepsCamera();
  CHECK_THROWS_AS(ForcepsTracker(nullptr, options), std::invalid_argument);
  ForcepsTrackerOptions bad = options;
  bad.roi_jaw_lengths = 0.5;
  CHECK_THROWS_AS(ForcepsTracker(SmallModel(), bad), std::invalid_argument);
  ForcepsTracker tracker(SmallModel(), options);
  CHECK_THROWS_AS(tracker.track(cv::Mat(100, 100, CV_8UC3)), std::invalid_argument);
  CHECK_THROWS_AS(tracker.track(cv::Mat(480, 640, CV_32F)), std::invalid_argument);
}
