#include "vision/forceps/forceps_model.h"

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "vision/forceps/forceps_scenes.h"
#include "vision/forceps/forceps_truth.h"
#include "vision/forceps/instrument_channel.h"

namespace st::vision {
namespace {

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = ab.squaredNorm() > 1e-12 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// One of the eight symmetries of the image rectangle (flips, quarter turns): a laparoscope looks at the
// instrument at any roll about its optical axis, and a mirrored scene is as possible as the scene, so each
// rendered frame gives up to eight views of the parts, with their own alignment to the 5 px patch grid.
struct ImageSymmetry {
  int index = 0;  // 0 identity, 1 flip x, 2 flip y, 3 half turn, 4-7 the same after a transpose
  cv::Mat Apply(const cv::Mat& m) const {
    cv::Mat t = index >= 4 ? m.t() : m, out;
    const int k = index % 4;
    if (k == 0) return t.clone();
    cv::flip(t, out, k == 1 ? 1 : k == 2 ? 0 : -1);
    return out;
  }
  Eigen::Vector2d Apply(const Eigen::Vector2d& p, int width, int height) const {
    Eigen::Vector2d q = index >= 4 ? Eigen::Vector2d(p.y(), p.x()) : p;
    const int w = index >= 4 ? height : width, h = index >= 4 ? width : height;
    const int k = index % 4;
    if (k == 1 || k == 3) q.x() = (w - 1) - q.x();
    if (k == 2 || k == 3) q.y() = (h - 1) - q.y();
    return q;
  }
};

// The order in which views are taken: identity first, then the views that change the grid alignment most.
constexpr int kSymmetryOrder[8] = {0, 3, 4, 7, 1, 2, 5, 6};

// Half the side of the crop a part view's HOG is computed on, px: a patch centred within the positive radius
// of the part (4 px) reaches 25 + 4 px from it, and the crop's replicated edge must stay outside the patch.
constexpr int kPartCropHalfPx = 40;

}  // namespace

std::string ForcepsTrainingOptions::Check() const {
  if (frames < 4) return "frames must be at least 4";
  if (!(positive_radius_px > 0 && negative_radius_px > positive_radius_px)) return "need 0 < positive_radius_px < negative_radius_px";
  if (!(edge_on_share >= 0 && edge_on_share <= 1)) return "edge_on_share must be in [0, 1]";
  if (views_per_frame < 1 || views_per_frame > 8) return "views_per_frame must be in [1, 8]";
  if (!(thin_tip_radius_px >= 0)) return "thin_tip_radius_px must not be negative";
  if (tip_views_per_frame < 0 || tip_views_per_frame > 64 || joint_views_per_frame < 0 || joint_views_per_frame > 64)
    return "tip_views_per_frame and joint_views_per_frame must be in [0, 64]";
  if (jaw_middle_per_frame < 0 || clevis_per_frame < 0) return "jaw_middle_per_frame and clevis_per_frame must not be negative";
  if (background_per_frame < 1 || shaft_per_frame < 1) return "background_per_frame and shaft_per_frame must be positive";
  if (!(channel.chroma_weight >= 0 && channel.chroma_weight <= 1)) return "channel.chroma_weight must be in [0, 1]";
  if (auto e = forest.Check(); !e.empty()) return "forest: " + e;
  if (auto e = colour_gate.Check(); !e.empty()) return "colour gate: " + e;
  if (auto e = priors.Check(); !e.empty()) return "priors: " + e;
  if (auto e = randomisation.Check(); !e.empty()) return "randomisation: " + e;
  return "";
}

ForcepsModel TrainForcepsModel(const ForcepsTrainingOptions& options) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("forceps training: " + e);
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(options.seed));
  std::mt19937_64 rng(options.seed);
  std::vector<float> rows;
  std::vector<int> labels;
  std::vector<PartPoints> shapes;
  std::vector<double> openings;
  float buffer[HogField::kFeatures];
  auto add = [&](const HogField& field, int i, int j, PartClass c) {
    field.features(i, j, buffer);
    rows.insert(rows.end(), buffer, buffer + HogField::kFeatures);
    labels.push_back(static_cast<int>(c));
  };
  for (int f = 0; f < options.frames; ++f) {
    const LaparoscopeFrameSpec spec = options.randomise_instrument
                                          ? RandomForcepsFrame(rng, camera, 30.0, options.edge_on_share, options.randomisation)
                                          : RandomForcepsFrame(rng, camera, 30.0, options.edge_on_share);
    const LaparoscopeFrame frame = renderer.Render(spec);
    const auto& ins = spec.instruments.front();
    const ForcepsTruth truth = ComputeForcepsTruth(camera, spec.scene_from_camera, ins);
    shapes.push_back({truth.left_tip_px, truth.right_tip_px, truth.joint_px, truth.shaft_point_px});
    openings.push_back(truth.opening_rad);
    // The shaft's centre line in the image, from one jaw length behind the joint to far outside the view.
    const Eigen::Vector3d axis = (truth.shaft_point_in_camera - truth.joint_in_camera).normalized();
    const Eigen::Vector2d shaft_from_px = camera.project(truth.joint_in_camera + ins.jaw_length_mm * axis);
    const Eigen::Vector3d far = truth.joint_in_camera + 300.0 * axis;
    const Eigen::Vector2d shaft_to_px = far.z() > 1 ? camera.project(far) : camera.project(truth.joint_in_camera + 60.0 * axis);
    const double shaft_radius_px = camera.fx * ins.shaft_radius_mm / truth.joint_in_camera.z();
    // The clevis' centre line, from the joint to the shaft's end and a patch cell past it.
    const double clevis_mm = ins.appearance.clevis_length_mm;
    const Eigen::Vector2d clevis_end_px = camera.project(truth.joint_in_camera + clevis_mm * axis);
    Eigen::Vector2d clevis_past_px = clevis_end_px;
    if (clevis_mm > 0) clevis_past_px += options.positive_radius_px * (clevis_end_px - truth.joint_px).normalized();
    for (int v = 0; v < options.views_per_frame; ++v) {
      const ImageSymmetry sym{kSymmetryOrder[v]};
      const auto map = [&](const Eigen::Vector2d& p) { return sym.Apply(p, frame.image.cols, frame.image.rows); };
      const cv::Mat bgr = sym.Apply(frame.image), mask = sym.Apply(frame.mask);
      const Eigen::Vector2d left_tip = map(truth.left_tip_px), right_tip = map(truth.right_tip_px), joint = map(truth.joint_px);
      const Eigen::Vector2d shaft_from = map(shaft_from_px), shaft_to = map(shaft_to_px), clevis_to = map(clevis_past_px);
      const cv::Mat grey = InstrumentChannel(bgr, options.channel);
      const HogField field(grey, cv::Rect(0, 0, grey.cols, grey.rows));
      const cv::Mat gate = InstrumentColourGate(bgr, field, options.colour_gate);
      std::vector<std::pair<int, int>> shaft, jaw_middle, clevis, near, grey_tissue, anywhere;
      for (int j = field.j0(); j < field.j1(); ++j)
        for (int i = field.i0(); i < field.i1(); ++i) {
          const Eigen::Vector2d p(HogField::kGrid * i, HogField::kGrid * j);
          const double d_tip = std::min((p - left_tip).norm(), (p - right_tip).norm());
          const double d_joint = (p - joint).norm();
          const double d_line = SegmentDistance(p, joint, shaft_to);
          const double d_jaw = std::min(SegmentDistance(p, joint, left_tip), SegmentDistance(p, joint, right_tip));
          if (d_tip <= options.positive_radius_px) add(field, i, j, PartClass::kTip);
          else if (d_joint <= options.positive_radius_px) add(field, i, j, PartClass::kJoint);
          else if (clevis_mm > 0 && SegmentDistance(p, joint, clevis_to) <= options.positive_radius_px && d_tip > options.negative_radius_px &&
                   d_joint > options.negative_radius_px)
            clevis.emplace_back(i, j);
          else if (SegmentDistance(p, shaft_from, shaft_to) <= options.positive_radius_px) shaft.emplace_back(i, j);
          else if (d_jaw <= options.positive_radius_px && d_tip > options.negative_radius_px && d_joint > options.negative_radius_px)
            jaw_middle.emplace_back(i, j);
          else if (d_tip > options.negative_radius_px && d_joint > options.negative_radius_px &&
                   d_line > shaft_radius_px + options.negative_radius_px) {
            const int x = std::clamp(static_cast<int>(p.x()), 0, grey.cols - 1), y = std::clamp(static_cast<int>(p.y()), 0, grey.rows - 1);
            if (mask.at<uchar>(y, x) != 0 || d_line < 3 * shaft_radius_px + 30) near.emplace_back(i, j);
            else if (gate.at<uchar>(j - field.j0(), i - field.i0()) != 0) grey_tissue.emplace_back(i, j);
            else anywhere.emplace_back(i, j);
          } else if (d_tip > options.negative_radius_px && d_joint > options.negative_radius_px && d_line > 0.4 * shaft_radius_px &&
                     d_line < 1.6 * shaft_radius_px) {
            near.emplace_back(i, j);  // on the shaft's edges, where a shaft point must not be placed
          }
        }
      auto pick = [&](std::vector<std::pair<int, int>>& from, int n, PartClass c) {
        if (n <= 0) return;
        std::shuffle(from.begin(), from.end(), rng);
        for (int k = 0; k < n && k < static_cast<int>(from.size()); ++k) add(field, from[k].first, from[k].second, c);
      };
      // Shaft and background patches are plentiful in every view: the frame's share is spread over its views.
      const auto share = [&](int n) { return n / options.views_per_frame + (v < n % options.views_per_frame ? 1 : 0); };
      pick(shaft, share(options.shaft_per_frame), PartClass::kShaft);
      pick(jaw_middle, share(options.jaw_middle_per_frame), PartClass::kBackground);
      pick(clevis, share(options.clevis_per_frame), PartClass::kBackground);
      const int background = share(options.background_per_frame), third = background / 3;
      pick(near, third, PartClass::kBackground);
      pick(grey_tissue, third, PartClass::kBackground);
      pick(anywhere, background - 2 * third, PartClass::kBackground);
    }
    // Part views (tip_views_per_frame, joint_views_per_frame): a crop's HOG rather than the frame's, so that
    // the rare parts get more views than the frame's full views can pay for.
    const auto part_views = [&](const std::vector<Eigen::Vector2d>& points, PartClass c, int views) {
      for (int k = 0; k < views; ++k) {
        const int view = options.views_per_frame + k;
        const ImageSymmetry sym{kSymmetryOrder[view % 8]};
        const int shift_px = 2 * (view / 8);  // each round of the eight symmetries meets the patch grid 2 px further on
        for (const Eigen::Vector2d& point : points) {
          const cv::Rect crop = cv::Rect(static_cast<int>(point.x()) - kPartCropHalfPx + shift_px, static_cast<int>(point.y()) - kPartCropHalfPx + shift_px / 2,
                                         2 * kPartCropHalfPx + 1, 2 * kPartCropHalfPx + 1) &
                                cv::Rect(0, 0, frame.image.cols, frame.image.rows);
          if (crop.width < HogField::kGrid || crop.height < HogField::kGrid) continue;
          const Eigen::Vector2d in_view = sym.Apply(Eigen::Vector2d(point - Eigen::Vector2d(crop.x, crop.y)), crop.width, crop.height);
          const cv::Mat grey = InstrumentChannel(sym.Apply(frame.image(crop)), options.channel);
          const HogField field(grey, cv::Rect(0, 0, grey.cols, grey.rows));
          for (int j = field.j0(); j < field.j1(); ++j)
            for (int i = field.i0(); i < field.i1(); ++i)
              if ((Eigen::Vector2d(HogField::kGrid * i, HogField::kGrid * j) - in_view).norm() <= options.positive_radius_px) add(field, i, j, c);
        }
      }
    };
    const double tip_radius_mm = ins.appearance.jaw_radius_at_tip * ins.shaft_radius_mm;
    std::vector<Eigen::Vector2d> thin_tips;
    if (camera.fx * tip_radius_mm / truth.left_tip_in_camera.z() < options.thin_tip_radius_px) thin_tips.push_back(truth.left_tip_px);
    if (camera.fx * tip_radius_mm / truth.right_tip_in_camera.z() < options.thin_tip_radius_px) thin_tips.push_back(truth.right_tip_px);
    part_views(thin_tips, PartClass::kTip, options.tip_views_per_frame);
    if (clevis_mm > 0) part_views({truth.joint_px}, PartClass::kJoint, options.joint_views_per_frame);
  }
  const int n = static_cast<int>(labels.size());
  const cv::Mat samples(n, HogField::kFeatures, CV_32F, rows.data());
  const cv::Mat label_mat(n, 1, CV_32S, labels.data());
  ForcepsModel model;
  model.forest = std::make_shared<const PartForest>(samples, label_mat, options.forest);
  model.priors = FitForcepsPriors(shapes, openings, options.priors);
  model.training_patches = n;
  model.channel = options.channel;
  return model;
}

}  // namespace st::vision
