// Tissue indentation near the tip, from two depth maps of the tip sphere (tip_depth.h) taken frame to
// frame (a reference before contact and the current one): the depth increase dZ = Z_now - Z_ref on
// pixels valid in both, after a median filter that removes isolated matching errors. A whole-scene
// motion (breathing, the laparoscope moving along its axis) shifts every pixel alike, so the median of dZ
// in the sphere's outer ring is taken as the baseline; the indentation is an upper percentile of dZ in the
// inner disc minus that baseline. Detected when it exceeds a threshold well above the depth noise.
//
// Thread-safety: free functions on values; safe from several threads.
#pragma once
#include <string>

#include "vision/tissue/tip_depth.h"

namespace st::vision {

struct IndentationOptions {
  // Inner disc and outer ring as fractions of the sphere's image radius (the ring: [ring_from, 1]).
  double inner_fraction = 0.5;
  double ring_from = 0.75;
  // Percentile of the inner disc's dZ taken as the indentation: the dent's deeper visible part, robust
  // to the pixels whose matching failed. 75: the 90th let a heavy tail of frame-to-frame noise through
  // (a false detection in 8 rendered contacts once windows of weaker texture were admitted).
  double percentile = 75.0;
  // Median filter of dZ, px (odd), before the statistics.
  int median_px = 5;
  // Detection threshold floor, mm. A 2 mm press shows less than 2 mm: the jaws hide the dent's bottom and
  // the dent's flank lifts the ring's baseline, so what shows of a 2 mm Gaussian dent of 6 mm is
  // ~0.9-1.8 mm (90th percentile) on rendered scenes; 0.75 (3/8 of the 2 mm) stays above 3 sigma of the
  // refined frame-to-frame noise (0.07-0.24 mm at 100 mm with a 5 mm baseline).
  double threshold_mm = 0.75;
  // The threshold also rises to noise_k times the measured frame-to-frame depth noise (the ring's dZ
  // spread), so noisier frames (weaker texture, farther tissue) do not turn noise into detections: the
  // inner disc's 75th percentile of pure noise is ~0.7 sigma, 3 sigma leaves a wide margin.
  double noise_k = 3.0;
  // Fewer valid pixels in the disc or the ring and nothing is said.
  int min_pixels = 50;
  std::string Check() const;
};

struct Indentation {
  bool measured = false;       // enough pixels valid in both maps
  double indentation_mm = 0;   // > 0: the tissue moved away from the camera near the tip
  double baseline_mm = 0;      // the ring's median dZ (whole-scene motion)
  double noise_mm = 0;         // 1.4826 MAD of the ring's dZ: the frame-to-frame depth noise
  double threshold_mm = 0;     // the one applied: max(options.threshold_mm, options.noise_k x noise_mm)
  int inner_pixels = 0, ring_pixels = 0;
  bool detected = false;
};

// Both maps from TipSphereDepth on frames of one camera with the sphere at the same place (the reference
// sphere's circle is used). Throws std::invalid_argument for maps of different sizes or bad options.
Indentation MeasureIndentation(const TipDepthMap& reference, const TipDepthMap& current, const IndentationOptions& options);

}  // namespace st::vision
