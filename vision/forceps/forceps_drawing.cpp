#include "vision/forceps/forceps_drawing.h"

#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace st::vision {
namespace {

cv::Point Px(const Eigen::Vector2d& p) { return cv::Point(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))); }

}  // namespace

void DrawForcepsPose(cv::Mat& bgr, const ForcepsPose& pose, const ForcepsTruth* truth) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  cv::rectangle(bgr, pose.roi, cv::Scalar(160, 160, 160), 1);
  if (truth && truth->in_front) {
    for (const auto& p : {truth->left_tip_px, truth->right_tip_px, truth->joint_px, truth->shaft_point_px})
      cv::drawMarker(bgr, Px(p), cv::Scalar(255, 255, 255), cv::MARKER_CROSS, 12, 1);
  }
  // The region's tip hypotheses, to see whether a miss is the forest's (no hypothesis) or the CRF's (a wrong choice).
  for (const auto& h : pose.tip_hypotheses) cv::circle(bgr, Px(h), 6, cv::Scalar(255, 0, 255), 1, cv::LINE_AA);
  for (const auto& h : pose.joint_hypotheses) cv::circle(bgr, Px(h), 4, cv::Scalar(0, 220, 255), 1, cv::LINE_AA);
  char text[160];
  if (pose.status == ForcepsStatus::kOk) {
    const PartPoints& p = pose.parts;
    cv::line(bgr, Px(p.joint), Px(p.left), cv::Scalar(0, 255, 0), 2, cv::LINE_AA);
    cv::line(bgr, Px(p.joint), Px(p.right), cv::Scalar(255, 80, 0), 2, cv::LINE_AA);
    cv::line(bgr, Px(p.joint), Px(p.shaft), cv::Scalar(0, 220, 255), 2, cv::LINE_AA);
    cv::circle(bgr, Px(p.left), 4, cv::Scalar(0, 255, 0), cv::FILLED);
    cv::circle(bgr, Px(p.right), 4, cv::Scalar(255, 80, 0), cv::FILLED);
    cv::circle(bgr, Px(p.joint), 4, cv::Scalar(0, 220, 255), cv::FILLED);
    std::snprintf(text, sizeof text, "opening %.1f deg (truth %.1f)  conf %.2f%s", pose.opening_rad * kDeg,
                  truth ? truth->opening_rad * kDeg : 0.0, pose.confidence, pose.full_frame ? "  full frame" : "");
  } else {
    std::snprintf(text, sizeof text, "lost%s", pose.full_frame ? "  (full frame searched)" : "");
  }
  cv::putText(bgr, text, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(bgr, text, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

}  // namespace st::vision
