#include "vision/forceps/forceps_model.h"

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "vision/forceps/forceps_scenes.h"
#include "vision/forceps/forceps_truth.h"

namespace st::vision {
namespace {

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = ab.squaredNorm() > 1e-12 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

}  // namespace

std::string ForcepsTrainingOptions::Check() const {
  if (frames < 4) return "frames must be at least 4";
  if (!(positive_radius_px > 0 && negative_radius_px > positive_radius_px)) return "need 0 < positive_radius_px < negative_radius_px";
  if (background_per_frame < 1 || shaft_per_frame < 1) return "background_per_frame and shaft_per_frame must be positive";
  if (auto e = forest.Check(); !e.empty()) return "forest: " + e;
  if (auto e = colour_gate.Check(); !e.empty()) return "colour gate: " + e;
  if (auto e = priors.Check(); !e.empty()) return "priors: " + e;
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
    const LaparoscopeFrameSpec spec = RandomForcepsFrame(rng, camera);
    const LaparoscopeFrame frame = renderer.Render(spec);
    const auto& ins = spec.instruments.front();
    const ForcepsTruth truth = ComputeForcepsTruth(camera, spec.scene_from_camera, ins);
    shapes.push_back({truth.left_tip_px, truth.right_tip_px, truth.joint_px, truth.shaft_point_px});
    openings.push_back(truth.opening_rad);
    cv::Mat grey;
    cv::cvtColor(frame.image, grey, cv::COLOR_BGR2GRAY);
    const HogField field(grey, cv::Rect(0, 0, grey.cols, grey.rows));
    // The shaft's centre line in the image, from one jaw length behind the joint to far outside the view.
    const Eigen::Vector3d axis = (truth.shaft_point_in_camera - truth.joint_in_camera).normalized();
    const Eigen::Vector2d shaft_from = camera.project(truth.joint_in_camera + ins.jaw_length_mm * axis);
    const Eigen::Vector3d far = truth.joint_in_camera + 300.0 * axis;
    const Eigen::Vector2d shaft_to = far.z() > 1 ? camera.project(far) : camera.project(truth.joint_in_camera + 60.0 * axis);
    const double shaft_radius_px = camera.fx * ins.shaft_radius_mm / truth.joint_in_camera.z();
    const cv::Mat gate = InstrumentColourGate(frame.image, field, options.colour_gate);
    std::vector<std::pair<int, int>> shaft, near, grey_tissue, anywhere;
    for (int j = field.j0(); j < field.j1(); ++j)
      for (int i = field.i0(); i < field.i1(); ++i) {
        const Eigen::Vector2d p(HogField::kGrid * i, HogField::kGrid * j);
        const double d_tip = std::min((p - truth.left_tip_px).norm(), (p - truth.right_tip_px).norm());
        const double d_joint = (p - truth.joint_px).norm();
        const double d_line = SegmentDistance(p, truth.joint_px, shaft_to);
        if (d_tip <= options.positive_radius_px) add(field, i, j, PartClass::kTip);
        else if (d_joint <= options.positive_radius_px) add(field, i, j, PartClass::kJoint);
        else if (SegmentDistance(p, shaft_from, shaft_to) <= options.positive_radius_px) shaft.emplace_back(i, j);
        else if (d_tip > options.negative_radius_px && d_joint > options.negative_radius_px &&
                 d_line > shaft_radius_px + options.negative_radius_px) {
          const int x = std::clamp(static_cast<int>(p.x()), 0, grey.cols - 1), y = std::clamp(static_cast<int>(p.y()), 0, grey.rows - 1);
          if (frame.mask.at<uchar>(y, x) != 0 || d_line < 3 * shaft_radius_px + 30) near.emplace_back(i, j);
          else if (gate.at<uchar>(j - field.j0(), i - field.i0()) != 0) grey_tissue.emplace_back(i, j);
          else anywhere.emplace_back(i, j);
        } else if (d_tip > options.negative_radius_px && d_joint > options.negative_radius_px && d_line > 0.4 * shaft_radius_px &&
                   d_line < 1.6 * shaft_radius_px) {
          near.emplace_back(i, j);  // on the shaft's edges, where a shaft point must not be placed
        }
      }
    auto pick = [&](std::vector<std::pair<int, int>>& from, int n, PartClass c) {
      std::shuffle(from.begin(), from.end(), rng);
      for (int k = 0; k < n && k < static_cast<int>(from.size()); ++k) add(field, from[k].first, from[k].second, c);
    };
    pick(shaft, options.shaft_per_frame, PartClass::kShaft);
    const int third = options.background_per_frame / 3;
    pick(near, third, PartClass::kBackground);
    pick(grey_tissue, third, PartClass::kBackground);
    pick(anywhere, options.background_per_frame - 2 * third, PartClass::kBackground);
  }
  const int n = static_cast<int>(labels.size());
  const cv::Mat samples(n, HogField::kFeatures, CV_32F, rows.data());
  const cv::Mat label_mat(n, 1, CV_32S, labels.data());
  ForcepsModel model;
  model.forest = std::make_shared<const PartForest>(samples, label_mat, options.forest);
  model.priors = FitForcepsPriors(shapes, openings, options.priors);
  model.training_patches = n;
  return model;
}

}  // namespace st::vision
