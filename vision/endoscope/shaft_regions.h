// Rough extraction of instrument regions (Agustinos and Voros, CARE 2015, section 2.1): CIELab chroma
// C = sqrt(a^2 + b^2) (instruments are grey, black or metallic, tissue is red to yellow), Otsu's
// threshold, a distance transform and a cross-kernel erosion to disconnect touching regions, and the
// outer contour of each region as an oriented box, kept when it is at least min_aspect times longer
// than wide. The same on the CIELab saturation C / L*, whose low class separates a black shaft from the
// shadow it merges with in chroma (a shadow darkens tissue without desaturating it).
// Thread-safety: free functions on values; safe from any thread.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/endoscope/chamfer_distance.h"

namespace st::vision {

struct ShaftRegionOptions {
  // Smallest box length as a fraction of the image diagonal. 0.12: a shaft entering the field of view
  // crosses a good part of it; shorter low-chroma blobs are speculars, gauze or the scope's rim.
  double min_length_fraction = 0.12;
  // Smallest box width as a fraction of the image width. 0.02: a 5 mm shaft 150 mm from a 70 degree
  // scope is ~3 % of the width; thinner boxes are wires, sutures or thresholding slivers.
  double min_width_fraction = 0.02;
  // Length / width ratio to keep a box. The paper keeps 2 (instruments are long and thin); 1.5 here,
  // because a dark shaft merged with its shadow makes a wedge under twice as long as wide (seen on the
  // real sequence), and the later border-pair test (two near-parallel Frangi borders) rejects blobs.
  double min_aspect = 1.5;
  // Distance-transform threshold as a fraction of the image width: bridges thinner than twice this are
  // cut. 0.008 (~3 px at 384, ~6 px at 720) splits a shaft from a touching shadow without thinning it
  // away.
  double split_distance_fraction = 0.008;
  // Further splitting levels: a region too blobby to pass the aspect test (a shaft merged with a dark
  // shadow or the dark rim of the view) is split again with the distance threshold multiplied by each of
  // these factors, so the elongated shaft core separates from the wide blob.
  std::vector<double> split_levels = {1.0, 2.0, 3.0};
  // The handle end of a shaft lies within this fraction of the image diagonal from the border of the
  // view: instruments enter through the abdominal wall, outside the view. Speculars, text overlays and
  // gauze inside the view are rejected.
  double max_entry_distance_fraction = 0.08;
  // Smallest share of a box covered by the low-chroma mask. A shaft fills its box; a scatter of
  // speculars or text strokes does not.
  double min_fill = 0.55;
  // Regions of the low-chroma mask larger than this share of the view are also split by Otsu's
  // threshold of their own chroma. 0.02: a shaft crossing a third of the view at 3 % width is that
  // large; a merged shaft and shadow is larger.
  double local_split_area_fraction = 0.02;
  // How many times a large region is split again by its own Otsu threshold.
  int local_split_depth = 2;
  // Mean grey level (0..255) of a box's low-chroma pixels above which they are speculars (clipped
  // highlights on wet tissue), not an instrument.
  double specular_grey_level = 190.0;
  // A whole image row or column at the border whose grey mean is under margin_grey_level and whose
  // standard deviation is under margin_grey_std is the black margin of the video (letterbox; video black
  // sits at 16-30, not 0), excluded from the field of view with one more pixel of blurred transition.
  double margin_grey_level = 48.0;
  double margin_grey_std = 8.0;
  // Largest share of the view that instruments plausibly cover. When Otsu's low-chroma class is larger,
  // the threshold fell between two tissues (pale fat or liver against red muscle) and Otsu is applied
  // again to the low class only, at most twice.
  double max_tool_fraction = 0.3;
  // Also propose boxes from Otsu's low class of the CIELab saturation s = C / L* (same splitting and
  // tests). In a shadow chroma falls with lightness but saturation keeps the tissue's value, while a
  // black or steel instrument has s near 0 at any lightness: a black shaft merged with its shadow in the
  // chroma mask stands apart in this one.
  bool saturation_boxes = true;
  // 8-bit coding of s: value = saturation_scale * s. 100: tissue s is about 0.5-1.5, so the useful range
  // keeps a hundred levels and seldom clips.
  double saturation_scale = 100.0;
  // L* (0..100) under which s is computed with this lightness instead: at sensor black the ratio is noise.
  double saturation_min_lightness = 10.0;
  std::string Check() const;
};

struct ShaftRegion {
  cv::RotatedRect box;  // in pixels of the image given to ExtractShaftRegions
  double area_px = 0;   // pixels of the (split) region
};

struct ShaftRegionResult {
  cv::Mat chroma;                // CV_32F chroma C_ab of the image
  cv::Mat tool_mask;             // CV_8U, 255 where chroma is below Otsu's threshold inside the view
  cv::Rect field_of_view;        // the image without its black margins
  double otsu_chroma = 0;        // the threshold, chroma units
  int otsu_rounds = 0;           // 1 + re-applications to the low class
  std::vector<ShaftRegion> regions;
};

// The images the region stage builds per frame, kept for the next frame. On the shared virtualised
// machine the page faults of a dozen fresh images of a few hundred kB each (the allocator returns them
// to the system between frames) cost about a third of the stage; reused, they cost nothing.
// Thread-safety: one workspace per thread (a tracker owns one).
struct ShaftRegionWorkspace {
  ShaftRegionResult result;
  cv::Mat lab, grey, chroma8, saturation8, saturation_mask;
  ChamferDistance distance;
};

// Chroma of a BGR 8-bit image (CV_32F, CIELab units).
cv::Mat ChromaImage(const cv::Mat& bgr);
// The chroma and, when saturation8 is given, the CIELab saturation C / max(L*, min_lightness) coded as
// 8-bit saturation_scale * s, from one Lab conversion.
void ChromaAndSaturation(const cv::Mat& bgr, double saturation_scale, double min_lightness, cv::Mat& chroma,
                         cv::Mat* saturation8);
// The same with the Lab image in a buffer the caller keeps.
void ChromaAndSaturation(const cv::Mat& bgr, double saturation_scale, double min_lightness, cv::Mat& lab, cv::Mat& chroma,
                         cv::Mat* saturation8);
// The image without uniform dark rows/columns at its borders.
cv::Rect FieldOfView(const cv::Mat& grey, const ShaftRegionOptions& options);

// bgr: CV_8UC3. Throws std::invalid_argument for another type or bad options.
ShaftRegionResult ExtractShaftRegions(const cv::Mat& bgr, const ShaftRegionOptions& options);
// The same into workspace.result (returned; valid until the next call with this workspace).
const ShaftRegionResult& ExtractShaftRegions(const cv::Mat& bgr, const ShaftRegionOptions& options,
                                             ShaftRegionWorkspace& workspace);

}  // namespace st::vision
