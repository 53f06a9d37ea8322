// The instrument's head beyond the end of its shaft, along the image axis: the steel jaws of a grasper
// continue past the black shaft, and the tip (the centre of the jaws' rounded ends, where the ground truth
// and the surgeon put it) is there, not where the shaft's border lines stop.
//
// Colour model: tissue is chromatic (pink, red, yellow), instruments are grey (black shaft, steel jaws,
// white highlights). A pixel's chroma (its BGR minus its grey level) projected on the direction from the
// shaft's chroma to the surrounding tissue's gives the tissue share of the pixel, linear in coverage under
// anti-aliasing and blur; one minus it is the instrument coverage, whatever the brightness.
// Profile: at each station s (pixels) along the axis ahead of the shaft end, the instrument coverage
// summed across a band of +-band_widths shaft widths, C(s) in pixels. The head ends where C falls below
// min_coverage_widths widths; the jaws' plateau Cp is the largest C within two jaw radii before that; the
// silhouette's end is where C crosses Cp / 2, and on a round end of radius r that is r sqrt(3) / 2 beyond
// the end's centre, which is the tip.
// Thread-safety: free functions on values; safe from any thread.
#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "vision/endoscope/instrument_track.h"

namespace st::vision {

struct HeadEndOptions {
  // Longest head searched, in shaft widths: a 5 mm grasper's jaws are 10-20 mm long (2-4 widths); the
  // search stops at the first gap anyway.
  double max_head_widths = 4.0;
  // Half-width of the band across the axis, shaft widths: open jaws spread beyond the shaft's width.
  // 0.7: the jaws' outer flanks of a grasper opened 20 degrees reach ~0.6 widths from the axis.
  double band_widths = 0.7;
  // The head ends where fewer than this many shaft widths of a cross-section are instrument: a third of
  // a jaw's width, below what a jaw's flank gives and above the noise of tissue chroma.
  double min_coverage_widths = 0.08;
  // Radius of the jaws' rounded ends as a fraction of the shaft width: 0.225 for jaws 0.45 of the shaft's
  // diameter (a 5 mm grasper's jaws are ~2.2 mm wide, the renderer's LaparoscopeInstrument likewise).
  double jaw_radius_widths = 0.225;
  // A pixel with a channel at or above this level is clipped and its chroma lost: the wet tissue's
  // highlights are white whatever lies under them, so such a pixel is no evidence of the instrument.
  double clipped_level = 250.0;
  // Least chroma contrast between tissue and shaft (BGR levels) for the colour model to be usable.
  double min_chroma_contrast = 8.0;
  std::string Check() const;
};

// Instrument coverage of a pixel, 0 (tissue or clipped) to 1 (instrument), from the chroma model above.
struct InstrumentCoverage {
  Eigen::Vector3d instrument_chroma = Eigen::Vector3d::Zero();
  Eigen::Vector3d tissue_direction = Eigen::Vector3d::Zero();  // (tissue - instrument) / |.|^2
  double clipped_level = 250.0;  // a pixel with a channel at or above it has coverage 0
  double operator()(const cv::Vec3b& bgr) const;
};

struct HeadEnd {
  Eigen::Vector2d tip_px = Eigen::Vector2d::Zero();  // centre of the head's end, on the axis
  double end_station_px = 0;  // the silhouette's end, pixels along the axis from the shaft end
  InstrumentCoverage coverage;
};

// bgr: the frame; shaft: refined borders, axis.dir from tip to handle, tip_px at the shaft's end. nullopt
// when the colours give no contrast or the axis leaves the image at once. A shaft without a head gives
// its own end.
std::optional<HeadEnd> FindHeadEnd(const cv::Mat& bgr, const InstrumentTrack& shaft, const HeadEndOptions& options);

}  // namespace st::vision
