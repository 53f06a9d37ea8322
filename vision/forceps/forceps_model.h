// Training of the forceps detector's learned parts on rendered laparoscope frames with known part positions:
// the HOG part forest (unary potentials) and the kinematic priors (relative jaw length, open/closed angle
// mixture). Fixed seeds make the model a deterministic function of its options.
//
// Patch labels, on the 5 px grid of patch centres: tip / joint within positive_radius_px of a true jaw tip /
// the joint; shaft within positive_radius_px of the shaft's centre line from one jaw length behind the joint
// on (the shaft looks the same along its length, so any point of it is a shaft point); background farther
// than negative_radius_px from tips, joint and the shaft's outline, half of it drawn from on and next to
// the instrument (shaft edges: the hard negatives), a third from tissue that passes the colour gate (wet
// highlights, pale fat: what the forest must reject at run time) and the rest from anywhere; besides, points
// on the jaws' centre lines far from tips and joint (the jaw middles a foreshortened tip competes with).
// Every rendered frame is seen in several views by the image's symmetries, each a new jaw pose for the HOG;
// the parts the forest misses (thin tips, clevis joints) are seen in further views of a crop around them.
// Thread-safety: a ForcepsModel is immutable after training; share it between trackers freely.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "vision/forceps/forceps_priors.h"
#include "vision/forceps/forceps_scenes.h"
#include "vision/forceps/instrument_channel.h"
#include "vision/forceps/part_candidates.h"
#include "vision/forceps/part_forest.h"

namespace st::vision {

struct ForcepsTrainingOptions {
  // Rendered training frames (random poses, see RandomForcepsFrame), ~60 ms each with the forest.
  int frames = 120;
  std::uint64_t seed = 2024;
  // Views taken of each rendered frame by the image's symmetries (flips, quarter turns; see the .cpp): the
  // rendering is most of the training time, the views multiply the jaw poses and grid alignments the
  // forest sees at the cost of one HOG field each. 1 to 8.
  int views_per_frame = 4;
  // Further views of the parts the forest misses, alone, per rendered frame: the HOG of an 81x81 px crop
  // around each part, in the image symmetries after the views_per_frame full views, and past the eighth
  // again 2 px further on the patch grid; a part's view costs a crop's HOG, not a frame's. Given to tips
  // whose jaw ends thinner than thin_tip_radius_px in the image (tapered dissector jaws leave the forest a
  // few grey pixels: the Maryland dissector's tip is 1.7-3.1 px at the sequences' depths, the toy's 5-9 px)
  // and to the joints of instruments with a clevis (the pivot lies past the shaft's end, steel on steel:
  // joint hypothesis within 10 px in 0.81 of maryland frames, 1.00 of the toy's). The toy grasper's
  // training (randomise_instrument off) has neither and is unchanged. 0 to 64 views.
  // Measured with eval forceps --seed 1 / 2 --appearance maryland, both tips within 10 px: no part views
  // 0.851 / 0.778; 4 views of every tip 0.856 / 0.836 (joint hypothesis within 10 px fell 0.81 -> 0.77
  // on seed 1; 8 views 0.791 on seed 1), 4 of every tip and joint 0.875 / 0.868, but the toy's 0.958 ->
  // 0.930 (--appearance toy --seed 1) and a toy-trained forest read a frame of tissue alone as forceps
  // (3 of 6 tissues, none without): hence the views only for thin tips and clevis joints, which gave
  // 0.881 / 0.843 (strict PCP 0.873 / 0.832 -> 0.939 / 0.909; joint hypothesis within 10 px 0.81 -> 0.96
  // on seed 1) and --appearance random --seed 1 0.882 -> 0.905 (PCP 0.967 -> 0.981); training patches 23518 -> 24382,
  // training_ms within the shared machine's spread (25-27 s, 26-35 s before). Held out: maryland seeds
  // 3 / 4 0.779 / 0.726 -> 0.848 / 0.838 (PCP 0.809 / 0.791 -> 0.885 / 0.873), random 3 / 4 0.857 / 0.813
  // -> 0.898 / 0.846 (PCP 0.897 / 0.917 -> 0.920 / 0.960). The toy's sequences lose a little: seeds 1 / 2
  // 0.958 / 0.966 -> 0.937 / 0.945 (PCP 0.988 / 0.994 -> 0.986 / 0.987).
  int tip_views_per_frame = 4;
  double thin_tip_radius_px = 4.0;  // px at the tip's depth: between the dissector's 1.7-3.1 and the toy's 5-9
  int joint_views_per_frame = 4;
  // Share of training frames with the jaws near edge-on (see RandomForcepsFrame).
  double edge_on_share = 0.0;
  // Domain randomisation: every training frame draws its instrument's jaw length, shaft radius and
  // appearance (clevis, tapered jaws, levels, tints) and the camera's blur, noise, gain and compression from
  // `randomisation` (forceps_scenes.h), so that the forest carries over to instruments other than the
  // renderer's toy grasper. Off: every frame shows the toy grasper through the standard video imaging.
  // With the tracker given the instrument's geometry (SetForcepsInstrument), on eval forceps --seed 1 it
  // lifts both tips within 10 px from 0.30 to 0.73 on a Maryland dissector's renders (--appearance
  // maryland) and from 0.42 to 0.84 on random instruments, at 0.968 -> 0.946 on the toy's; eval forceps,
  // eval forceps-real, bench forceps and track --forceps train so by default (the commands' options,
  // server/commands/forceps_training_args.h). Off here, the toy grasper alone, for the tests' small models.
  bool randomise_instrument = false;
  InstrumentRandomisation randomisation;
  double positive_radius_px = 4.0;
  double negative_radius_px = 14.0;
  // Background and shaft patches per rendered frame, spread over its views: about one background patch per
  // five positives keeps the classes balanced.
  int background_per_frame = 120;
  int shaft_per_frame = 16;
  // Background patches on the jaws' centre lines, farther than negative_radius_px from tips and joint, per
  // rendered frame: what a foreshortened jaw's tip competes with (a point half-way along the other jaw
  // makes a pair of equal image lengths, which the length prior prefers).
  int jaw_middle_per_frame = 32;
  // The grey channel of the HOG (instrument_channel.h); the model keeps it so that the tracker sees what
  // the forest was trained on.
  InstrumentChannelOptions channel;
  // Background patches on the clevis' centre line (frames of instruments with one), farther than
  // negative_radius_px from tips and joint, up to a patch cell past the shaft's end, per rendered frame:
  // where the shaft's dark silhouette ends over a clevis looks like the toy's joint (the shaft ending where
  // steel begins), but the jaws' pivot lies a clevis length further on.
  int clevis_per_frame = 16;
  PartForestOptions forest;
  ColourGateOptions colour_gate;
  ForcepsPriorsOptions priors;
  std::string Check() const;
};

struct ForcepsModel {
  std::shared_ptr<const PartForest> forest;
  ForcepsPriors priors;
  InstrumentChannelOptions channel;  // the HOG's grey channel (as trained)
  int training_patches = 0;
};

// Throws std::invalid_argument when the options fail Check().
ForcepsModel TrainForcepsModel(const ForcepsTrainingOptions& options = {});

}  // namespace st::vision
