// The jaw opening in 3D from the 2D parts: the image angle between the jaws is foreshortened, so the
// instrument model of the renderer and the catalogue (jaw length L, shaft radius r, see forceps_truth.h) is
// fitted to the detected parts by Levenberg-Marquardt over x = (joint J in the camera, axis a as two
// angles, roll, opening t):
//   r_C = pi(J) - C,  r_k = pi(J + L u_k(a, roll, t)) - T_k  (k = both tips),          [parts, px]
//   r_e = w_e * distance of edge point e of the shaft's silhouette from the image line of the plane through
//         the camera centre tangent to the cylinder (J, a, r) on e's side                  [edges, px]
//   r_t = k t + k_max max(0, t - t_max)  (a weak prior towards closed jaws that decides the edge-on
//         case, and the hinge's widest opening t_max).
// The edges (shaft_axis.h) fix the axis line, including its tilt towards or away from the camera, by
// perspective; the tips then have roll and opening left, 2 parameters for 4 coordinates, so the parts'
// residual tests whether two tip positions are a forceps at all (a point in the middle of closed jaws is
// not the tip of a jaw of length L at the shaft's depth). The edge weight w_e (their localisation is a
// fraction of a pixel, the parts' a few pixels) keeps wrong tips from bending the axis.
// Without enough edge points (shaft leaving the image, occluded) the single width w measured behind the
// joint stands in for them, as before:
//   r_S = distance of S from the image line of the axis,
//   r_w = |pi(P + r n) - pi(P - r n)| - w   (P the axis point projecting nearest the width's image point,
//                                            n the unit normal of the axis and the ray to P),
// which leaves the elevation free (elevation, roll and opening then explain nearly any two tips).
// From several starts (rolls; without edges also the axis towards / away from the camera); the fit of least
// cost wins. With the jaws' plane seen edge-on the opening is unobservable and the fit says so through its cost.
// Thread-safety: free functions; safe from any thread.
#pragma once
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "vision/camera/camera_model.h"
#include "vision/forceps/forceps_priors.h"
#include "vision/forceps/shaft_axis.h"

namespace st::vision {

struct ForcepsOpeningOptions {
  double jaw_length_mm = 12.0;     // from the instrument catalogue
  ShaftAxisOptions shaft;          // the shaft's radius and the search for its edges
  // Weight of an edge residual against a part's: the edges are sub-pixel steps, the parts' hypotheses are
  // placed to a few px.
  double edge_weight = 4.0;
  int iterations = 12;
  // Weak pull towards closed jaws, px of residual per rad of opening: when the jaws' plane is seen edge-on
  // both tips project to one point whatever the opening, and closed is then the likelier reading.
  double opening_prior_px_per_rad = 0.3;
  // The instrument's widest opening, rad (instrument_geometry.h), and the residual per rad beyond it, px:
  // jaws wider than the hinge allows are no reading; without the bound a point where the shaft's silhouette
  // ends (before a clevis) and one at the pivot could fit as jaws opened 90-100 degrees seen edge-on, both
  // tips in line with the axis at cos(t/2) of the jaw length. (Measured: no difference on eval forceps
  // --seed 1 --appearance maryland, 0.719 / 0.721 both tips within 10 px; kept as the hinge's limit.)
  double max_opening_rad = 1.2;
  double beyond_max_px_per_rad = 30.0;
  // Fits from different starts whose rms residuals differ by less than this, px, explain the parts equally
  // well (the mirror solutions of a foreshortened view: jaws tilted towards or away from the camera); among
  // them the opening nearest the previous frame's is taken, as the jaws move little between frames.
  // Off (0) by default: at 0.2 px it helped `eval forceps --seed 3` (opening median 7.85 -> 4.92 deg) but
  // locked onto the wrong mirror on the test sequences (2.2 -> 6.0 deg), since one wrong frame then
  // carries itself forward.
  double equal_fit_rms_px = 0.0;
  std::string Check() const;
};

struct ForcepsOpening {
  double opening_rad = 0.0;
  double rms_px = 0.0;             // rms residual of the parts (joint, both tips), px
  double edge_rms_px = 0.0;        // rms distance of the shaft's edge points from the fitted silhouette, px
  bool axis_from_edges = false;    // the axis' tilt came from the shaft's edges (else from one width)
  double shaft_width_px = 0.0;     // measured
  double roll_rad = 0.0;
  Eigen::Vector2d tip_px[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};  // the model's tips (k = -1, +1)
  Eigen::Vector3d joint_in_camera = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_in_camera = Eigen::Vector3d::UnitZ();
};

// The shaft's image width across the line joint -> shaft point, 1-1.4 jaw lengths (|C T| max) behind the
// joint, and clevis_jaws (ShaftAxisOptions) further: the distance between the strongest steps on both sides, sub-pixel, of R - G on a colour image (a
// steel or black instrument is grey, tissue, blood, vessels and fat are red or yellow, and the shaft's
// specular stripe is grey too, so it makes no step), of the grey level on a grey one. The median of three
// profiles; nullopt when no step is found.
struct ShaftWidth {
  double width_px = 0.0;
  Eigen::Vector2d at_px = Eigen::Vector2d::Zero();  // the centre line point where it was measured
};
std::optional<ShaftWidth> MeasureShaftWidth(const cv::Mat& image, const PartPoints& parts, double max_half_width_px, double clevis_jaws = 0.0);

// image: 8-bit BGR (or grey). previous_opening_rad: the last frame's opening, to choose between equal fits.
// Throws std::invalid_argument when the options fail Check(). nullopt when the shaft width is not measurable.
std::optional<ForcepsOpening> FitForcepsOpening(const cv::Mat& image, const PinholeCamera& camera, const PartPoints& parts,
                                                const ForcepsOpeningOptions& options = {},
                                                const std::optional<double>& previous_opening_rad = std::nullopt);

// The parts' residual under the 3D jaw model with the axis line held at the shaft's (measured once per
// frame): the joint along the axis, the roll and the opening are fitted (the r_C, r_k, r_t above). For
// judging many readings of one frame at a fraction of FitForcepsOpening's cost. nullopt when the axis
// lies behind the camera. Throws std::invalid_argument when the options fail Check().
struct JawModelFit {
  double rms_px = 0.0;  // of the joint and both tips
  Eigen::Vector3d joint_in_camera = Eigen::Vector3d::Zero();
  double opening_rad = 0.0;
};
std::optional<JawModelFit> FitJawModelOnAxis(const PinholeCamera& camera, const ShaftAxis& axis, const PartPoints& parts,
                                             const ForcepsOpeningOptions& options = {});

}  // namespace st::vision
