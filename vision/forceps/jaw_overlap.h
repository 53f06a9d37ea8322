// The tip of a jaw that ends over the other jaw in the image, from the silhouette of the two. With the
// jaws' plane near edge-on the shorter jaw lies over (or behind) the longer one, a few pixels to one side,
// and the part forest, which knows a tip by its end on tissue, has nothing to see there. The silhouette
// does: the jaws are capsules of one radius, so along the longer jaw joint C -> tip T (u its image
// direction, n across it) the union's edge on the shorter jaw's side stands out by the offset delta(s) of
// the shorter jaw's centre line as far as that jaw reaches, then falls back onto the longer jaw's own edge
// over the shorter jaw's rounded end. With e(s) the edge offsets across the jaw (strongest step of R - G,
// as the shaft's edges, shaft_axis.h) at stations s along it, and e_ref the longer jaw's own edge (median
// over its last stations, before its own rounded end, where the shorter jaw has ended):
//   delta(s) = outward (e(s) - e_ref)      on either side,
// the shorter jaw's tip (the centre of its rounded end) is where delta peaks at the end of the last run of
// stations with delta >= min_offset_px, followed only by stations back on the longer jaw's edge:
//   tip = C + s* u + delta(s*) n_side.
// Jaws exactly edge-on (delta 0: one jaw straight behind the other) leave no trace, nor do closed jaws.
// Thread-safety: a free function on values; safe from any thread.
#pragma once
#include <optional>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace st::vision {

struct JawOverlapOptions {
  // Jaw half-width as a share of the longer jaw's image length (the renderer's 0.45 x 2.5 mm over 12 mm;
  // as TipRefinementOptions), at least 1.5 px: sets the profile's reach (the other jaw's edge lies at most
  // three half-widths out) and the reference stretch before the longer jaw's rounded end.
  double half_width_per_length = 0.094;
  // First station, in jaw lengths from the joint: past the shaft's rounded end (the shaft's radius is 0.2
  // jaw lengths) and the jaws' pivot, where the two jaws' edges part.
  double first_station_jaws = 0.35;
  // Smallest outward offset of the edge, px, for the other jaw: five times the edges' sub-pixel noise
  // (~0.2 px for the renderer's steps of 100 levels under noise of 3).
  double min_offset_px = 1.0;
  // Stations (1 px apart) in the run, and the smallest step of R - G, 8-bit levels, for an edge.
  int min_stations = 3;
  double min_step = 4.0;
  std::string Check() const;
};

// The tip of the jaw that ends over the jaw joint -> tip (image px), or nullopt when its silhouette shows
// none (or is out of the image). bgr: 8-bit BGR. Throws std::invalid_argument when the options fail Check()
// or the image is not 8-bit BGR.
std::optional<Eigen::Vector2d> FindTipOverJaw(const cv::Mat& bgr, const Eigen::Vector2d& joint, const Eigen::Vector2d& tip,
                                              const JawOverlapOptions& options = {});

}  // namespace st::vision
