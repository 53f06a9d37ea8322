// Rendered laparoscope scenes for the forceps detector, shared by its training, its evaluation command and
// its tests: the 640x480 camera, the tissue, random grasper poses for training, and smooth sequences in
// which the jaws open and close, the instrument moves, rolls, leaves the view and returns.
// Thread-safety: plain values and free functions; safe from any thread.
#pragma once
#include <cstdint>
#include <random>
#include <string>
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

// Domain randomisation of the instrument and the camera for training: ranges (uniform, [lo, hi]) that
// cover the renderer's toy grasper and real instruments (the Maryland dissector of the real sequence,
// graspers with a black or grey shaft, with or without a visible clevis), so that a detector trained on
// them learns the shape cues every instrument shares rather than one instrument's grey levels. Each range
// gives its unit and what it spans.
struct InstrumentRandomisation {
  double jaw_length_mm[2] = {8.0, 16.0};        // dissectors' and graspers' jaws (the toy's 12)
  double shaft_radius_mm[2] = {2.1, 2.9};       // 5 mm instruments, and the image scale's spread with them
  double shaft_level[2] = {25.0, 75.0};         // black coating (toy 45) to the real blue-grey (52) and lighter
  double shaft_blue_tint[2] = {0.95, 1.2};      // B multiplier; R gets 2 - B (a cool or neutral cast)
  double shaft_specular[2] = {0.2, 0.8};
  double clevis_share = 0.7;                    // share of frames with a steel clevis (else the toy's shaft to the joint)
  double clevis_length_jaws[2] = {0.25, 0.8};   // clevis length in jaw lengths (the real one ~0.7)
  double clevis_radius_at_shaft[2] = {0.7, 1.0};
  double clevis_radius_at_joint[2] = {0.45, 0.75};
  double jaw_radius_at_joint[2] = {0.3, 0.55};  // toy 0.45, dissector 0.45
  double jaw_taper[2] = {0.3, 1.0};             // tip radius / joint radius (toy 1, dissector 0.33)
  double steel_level[2] = {70.0, 175.0};        // dull (dissector 85) to polished steel (toy 150)
  double steel_specular[2] = {0.5, 1.2};
  double steel_red_tint[2] = {0.97, 1.3};       // R multiplier of the steel: tissue's red mirrored in it (dissector 1.2)
  // Camera: lens blur sigma, px; noise sigma, levels; exposure gain; and the share of frames put through a
  // JPEG round trip at a quality in jpeg_quality (compressed video, as the real sequence is).
  double blur_sigma_px[2] = {0.4, 3.0};  // to 3: standard-definition video scaled up to the renders' pixel size
  double noise_sigma[2] = {1.5, 6.0};
  double gain[2] = {0.5, 1.25};  // to 0.5: in-vivo tissue is darker than the renders' (real sequence Y ~80, renders ~140)
  double jpeg_share = 0.5;
  double jpeg_quality[2] = {40.0, 90.0};
  std::string Check() const;
};

// An appearance drawn from r's appearance ranges, for an instrument with jaws of jaw_length_mm (the clevis
// length is drawn in jaw lengths).
InstrumentAppearance RandomAppearance(std::mt19937_64& rng, const InstrumentRandomisation& r, double jaw_length_mm);

// By name, for the evaluation commands: "toy" (the default grasper), "maryland"
// (MarylandDissectorAppearance) or "random" (RandomAppearance of the default ranges for 12 mm jaws, drawn
// from seed: an instrument model no training frame shared exactly). Throws std::invalid_argument otherwise.
InstrumentAppearance ForcepsAppearance(const std::string& name, std::uint64_t seed);

// A random instrument of `r` applied to spec's first instrument (geometry and appearance) and its imaging.
void RandomiseInstrument(std::mt19937_64& rng, const InstrumentRandomisation& r, LaparoscopeFrameSpec& spec);

// As RandomForcepsFrame, each frame with a random instrument and camera of `r` drawn before the pose (the
// jaw length decides whether every part is in view).
LaparoscopeFrameSpec RandomForcepsFrame(std::mt19937_64& rng, const PinholeCamera& camera, double margin_px, double edge_on_share,
                                        const InstrumentRandomisation& r);

struct ForcepsSequenceFrame {
  LaparoscopeFrameSpec spec;
  ForcepsTruth truth;
  bool away = false;  // the instrument is being withdrawn from, or is out of, the view
};

// frames at 30 Hz: the joint wanders over the image at 60-95 mm, the jaws open and close every 3 s
// (0 to 0.9 rad), the shaft yaws and rolls a full turn every 12 s (so that no sequence is seen with
// the jaws edge-on throughout); from frame leave_frame (if >= 0) it slides out of the view in
// 8 frames, stays out 12 and slides back in 8.
// appearance: how the instrument looks (default the toy grasper every figure was measured on); the poses
// and truth do not depend on it.
std::vector<ForcepsSequenceFrame> ForcepsSequence(std::uint64_t seed, const PinholeCamera& camera, int frames, int leave_frame,
                                                  const InstrumentAppearance& appearance = {});

}  // namespace st::vision
