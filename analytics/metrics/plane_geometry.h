// Plane geometry of tip paths: the convex hull area of points projected onto the room's xy plane.
// Thread-safety: free functions; safe from any thread.
#pragma once
#include <Eigen/Core>
#include <vector>

namespace st::analytics {

// Area (mm^2) of the convex hull of the points' (x, y). Andrew's monotone chain after an Akl-Toussaint
// octagon filter, which discards the interior points of long paths before sorting. 0 for < 3 points.
double ConvexHullAreaXY(const std::vector<Eigen::Vector2d>& points);

// The same for the (x, y) of the columns of several 3xN paths, without copying the interior points.
double ConvexHullAreaXY(const std::vector<const Eigen::Matrix3Xd*>& paths);

}  // namespace st::analytics
