// Sub-pixel refinement of a shaft's two borders on the full-resolution image. The Frangi filter at low
// scale answers on the bright side of an edge, about sigma (of the reduced image) away from it, and on a
// reduced grid; the 3D axis from the tangent planes needs the true silhouette to a fraction of a pixel
// (depth goes with the apparent width). Along each border, every few pixels, the colour profile across
// it is searched for the strongest rise from the shaft (low chroma) to the tissue; a parabola through
// the peak gives the sub-pixel edge; a total least-squares line through those edges, refitted once
// without points beyond 1.5 px, replaces the border. The axis becomes the new borders' bisector and the
// tip is moved onto it.
// Thread-safety: free functions on values; safe from any thread.
#pragma once
#include <string>

#include <opencv2/core.hpp>

#include "vision/endoscope/instrument_track.h"

namespace st::vision {

struct BorderRefineOptions {
  // Search half-width across a border, full-image pixels, as a multiple of the reduced-to-full scale
  // factor (the Frangi offset is about sigma = 2 reduced pixels); at least min_search_px.
  double search_factor = 3.0;
  double min_search_px = 4.0;
  // Samples along each border.
  int samples = 48;
  // A border refined from fewer valid samples than this share keeps its Frangi line.
  double min_valid_share = 0.4;
  // Also move the tip along the axis onto the step from shaft to tissue colour (the end of a plain
  // shaft). Off for tools whose tip is a head narrower than the shaft, where the step is elsewhere.
  bool refine_tip = false;
  std::string Check() const;
};

// bgr: the full-resolution frame. full_per_frangi_px: how coarse the borders are. Returns false (and
// leaves the track unchanged) when either border has too few edge samples.
bool RefineBorders(const cv::Mat& bgr, double full_per_frangi_px, const BorderRefineOptions& options,
                   InstrumentTrack& track);

}  // namespace st::vision
