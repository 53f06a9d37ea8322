// Rendered laparoscope scenes for the forceps detector, shared by its training, its evaluation command and
// its tests: the 640x480 camera, the tissue, random grasper poses for training, and smooth sequences in
// which the jaws open and close, the instrument moves, rolls, leaves the view and returns.
// Thread-safety: plain values and free functions; safe from any thread.
#pragma once
#include <cstdint>
#include <random>
#include <vector>

#include "vision/camera/camera_model.h"
#include "vision/forceps/forceps_truth.h"
#include "vision/render/laparoscope_renderer.h"

namespace st::vision {

// 640x480, 70 degrees horizontal field of view: a common laparoscope at its video resolution.
PinholeCamera ForcepsCamera();
// Tissue 130 mm from the lens: instruments work 55-100 mm in front of it.
LaparoscopeSceneOptions ForcepsTissue(std::uint64_t seed);

// One grasper in a random pose with every part inside the image by margin_px: depth 55-100 mm, the shaft
// coming from any side towards the camera, any roll, the jaws closed (a third of the time) or open up to
// 1 rad. Blur and noise of a video laparoscope. A share edge_on_share of the frames (0..1) rolls the jaws
// to within 25 degrees of edge-on (the plane of the jaws holding the optical axis), where one jaw is
// foreshortened and its tip lies over or next to the other jaw: the views the part detector finds hardest,
// a fifth of uniformly drawn rolls.
LaparoscopeFrameSpec RandomForcepsFrame(std::mt19937_64& rng, const PinholeCamera& camera, double margin_px = 30.0, double edge_on_share = 0.0);

struct ForcepsSequenceFrame {
  LaparoscopeFrameSpec spec;
  ForcepsTruth truth;
  bool away = false;  // the instrument is being withdrawn from, or is out of, the view
};

// frames at 30 Hz: the joint wanders over the image at 60-95 mm, the jaws open and close every 3 s
// (0 to 0.9 rad), the shaft yaws and rolls a full turn every 12 s (so that no sequence is seen with
// the jaws edge-on throughout); from frame leave_frame (if >= 0) it slides out of the view in
// 8 frames, stays out 12 and slides back in 8.
std::vector<ForcepsSequenceFrame> ForcepsSequence(std::uint64_t seed, const PinholeCamera& camera, int frames, int leave_frame);

}  // namespace st::vision
