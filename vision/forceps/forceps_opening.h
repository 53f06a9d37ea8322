// The jaw opening in 3D from the 2D parts: the image angle between the jaws is foreshortened, so the
// instrument model of the renderer and the catalogue (jaw length L, shaft radius r, see forceps_truth.h) is
// fitted to the detected parts by Levenberg-Marquardt over x = (joint J in the camera, axis a as two
// angles, roll, opening t):
//   r_C = pi(J) - C,  r_k = pi(J + L u_k(a, roll, t)) - T_k  (k = both tips),
//   r_S = distance of S from the image line of the axis,
//   r_w = |pi(P + r n) - pi(P - r n)| - w   (w: the shaft's image width measured at image point Q behind
//                            the joint; P the axis point projecting nearest Q, n the unit normal of the
//                            axis and the ray to P: the silhouette; a monocular image needs it for scale),
//   r_t = k t  (a weak prior towards closed jaws that decides the edge-on case),
// from several starts (axis towards / away from the camera, four rolls); the fit of least cost wins. With
// the jaws' plane seen edge-on the opening is unobservable and the fit says so through its cost.
// Thread-safety: free functions; safe from any thread.
#pragma once
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "vision/camera/camera_model.h"
#include "vision/forceps/forceps_priors.h"

namespace st::vision {

struct ForcepsOpeningOptions {
  double jaw_length_mm = 12.0;     // from the instrument catalogue
  double shaft_radius_mm = 2.5;
  // Half-length of the profile across the shaft scanned for its edges, px: a 5 mm shaft at 40 mm is 57 px.
  double max_half_width_px = 45.0;
  int iterations = 12;
  // Weak pull towards closed jaws, px of residual per rad of opening: when the jaws' plane is seen edge-on
  // both tips project to one point whatever the opening, and closed is then the likelier reading.
  double opening_prior_px_per_rad = 0.3;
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
  double rms_px = 0.0;             // residual of the fit
  double shaft_width_px = 0.0;     // measured
  Eigen::Vector3d joint_in_camera = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_in_camera = Eigen::Vector3d::UnitZ();
};

// The shaft's image width across the line joint -> shaft point, 1-1.4 jaw lengths (|C T| max) behind the
// joint: the distance between the strongest steps on both sides, sub-pixel, of R - G on a colour image (a
// steel or black instrument is grey, tissue, blood, vessels and fat are red or yellow, and the shaft's
// specular stripe is grey too, so it makes no step), of the grey level on a grey one. The median of three
// profiles; nullopt when no step is found.
struct ShaftWidth {
  double width_px = 0.0;
  Eigen::Vector2d at_px = Eigen::Vector2d::Zero();  // the centre line point where it was measured
};
std::optional<ShaftWidth> MeasureShaftWidth(const cv::Mat& image, const PartPoints& parts, double max_half_width_px);

// image: 8-bit BGR (or grey). previous_opening_rad: the last frame's opening, to choose between equal fits.
// Throws std::invalid_argument when the options fail Check(). nullopt when the shaft width is not measurable.
std::optional<ForcepsOpening> FitForcepsOpening(const cv::Mat& image, const PinholeCamera& camera, const PartPoints& parts,
                                                const ForcepsOpeningOptions& options = {},
                                                const std::optional<double>& previous_opening_rad = std::nullopt);

}  // namespace st::vision
