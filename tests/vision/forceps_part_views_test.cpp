// The forceps training's part views (ForcepsTrainingOptions::tip_views_per_frame, joint_views_per_frame):
// extra tip and joint positives from crops around thin tips and clevis joints, in the image symmetries after
// the full views.
#include <catch2/catch.hpp>

#include "vision/forceps/forceps_model.h"

using namespace st::vision;

namespace {

int TrainingPatches(bool randomise, int tip_views, int joint_views) {
  ForcepsTrainingOptions o;
  o.frames = 12;  // the priors need 3 closed and 3 open jaws (as forceps_tip_evidence_test)
  o.forest.trees = 2;
  o.randomise_instrument = randomise;
  o.tip_views_per_frame = tip_views;
  o.joint_views_per_frame = joint_views;
  return TrainForcepsModel(o).training_patches;
}

}  // namespace

TEST_CASE("forceps training: part views add one to four patches per thin tip or clevis joint and nothing else", "[vision][forceps]") {
  // Part views draw no random numbers, so the frames and every other patch stay the same. A disc of the
  // positive radius (4 px) holds at least one and at most four points of the 5 px grid.
  const int none = TrainingPatches(true, 0, 0);
  const int tips = TrainingPatches(true, 6, 0) - none, joints = TrainingPatches(true, 0, 3) - none;
  CHECK(tips > 0);  // some of 12 randomised instruments taper to a thin tip
  CHECK(tips <= 4 * 6 * 2 * 12);
  CHECK(joints >= 3);  // 70 % of them have a clevis
  CHECK(joints <= 4 * 3 * 12);
  // The toy grasper has broad tips and no clevis: its training is unchanged.
  CHECK(TrainingPatches(false, 6, 3) == TrainingPatches(false, 0, 0));
}

TEST_CASE("forceps training refuses a negative or excessive number of part views", "[vision][forceps]") {
  ForcepsTrainingOptions o;
  o.tip_views_per_frame = -1;
  CHECK_FALSE(o.Check().empty());
  o.tip_views_per_frame = 65;
  CHECK_FALSE(o.Check().empty());
  o.tip_views_per_frame = 16;
  CHECK(o.Check().empty());
  o.joint_views_per_frame = -1;
  CHECK_FALSE(o.Check().empty());
  o.joint_views_per_frame = 64;
  CHECK(o.Check().empty());
  o.thin_tip_radius_px = -1;
  CHECK_FALSE(o.Check().empty());
}
