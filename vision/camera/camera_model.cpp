#include "vision/camera/camera_model.h"

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <system_error>

namespace st::vision {

PinholeCamera PinholeCamera::FromFieldOfView(int width, int height, double horizontal_fov_rad) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("camera size must be positive");
  if (!(horizontal_fov_rad > 0 && horizontal_fov_rad < M_PI))
    throw std::invalid_argument("horizontal field of view must be in (0, pi) radians, got " + std::to_string(horizontal_fov_rad));
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 0.5 * width / std::tan(0.5 * horizontal_fov_rad);
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  return c;
}

std::string PinholeCamera::Check() const {
  if (width <= 0) return "image_width must be positive, got " + std::to_string(width);
  if (height <= 0) return "image_height must be positive, got " + std::to_string(height);
  for (double v : {fx, fy, cx, cy})
    if (!std::isfinite(v)) return "camera_matrix has a non-finite entry";
  if (fx <= 0 || fy <= 0) return "camera_matrix focal lengths fx, fy must be positive";
  if (cx < -width || cx > 2.0 * width || cy < -height || cy > 2.0 * height)
    return "camera_matrix principal point (" + std::to_string(cx) + ", " + std::to_string(cy) + ") is far outside the image";
  if (distortion_count != 4 && distortion_count != 5 && distortion_count != 8)
    return "distortion_coefficients must have 4, 5 or 8 entries, got " + std::to_string(distortion_count);
  for (double d : distortion)
    if (!std::isfinite(d)) return "distortion_coefficients has a non-finite entry";
  return "";
}

cv::Matx33d PinholeCamera::camera_matrix() const { return {fx, 0, cx, 0, fy, cy, 0, 0, 1}; }

cv::Mat PinholeCamera::distortion_coefficients() const {
  cv::Mat d(1, distortion_count, CV_64F);
  for (int i = 0; i < distortion_count; ++i) d.at<double>(0, i) = distortion[i];
  return d;
}

bool PinholeCamera::has_distortion() const {
  for (double d : distortion)
    if (d != 0.0) return true;
  return false;
}

Eigen::Vector2d PinholeCamera::project(const Eigen::Vector3d& p_in_camera) const {
  Eigen::Vector2d px;
  project(p_in_camera.data(), px.data());
  return px;
}

Eigen::Vector2d PinholeCamera::undistort_to_normalized(const Eigen::Vector2d& px) const {
  const Eigen::Vector2d target((px.x() - cx) / fx, (px.y() - cy) / fy);
  if (!has_distortion()) return target;
  // Newton on f(x) = distort(x) - target with a finite-difference Jacobian; the distortion of real
  // lenses is smooth and monotone over the image, so a few steps from the target itself suffice.
  Eigen::Vector2d x = target;
  for (int iter = 0; iter < 50; ++iter) {
    auto f = [&](const Eigen::Vector2d& p) {
      Eigen::Vector2d d;
      distort(p.x(), p.y(), &d.x(), &d.y());
      return Eigen::Vector2d(d - target);
    };
    const Eigen::Vector2d r = f(x);
    if (r.norm() < 1e-14) break;
    const double h = 1e-7;
    Eigen::Matrix2d J;
    J.col(0) = (f(x + Eigen::Vector2d(h, 0)) - f(x - Eigen::Vector2d(h, 0))) / (2 * h);
    J.col(1) = (f(x + Eigen::Vector2d(0, h)) - f(x - Eigen::Vector2d(0, h))) / (2 * h);
    const Eigen::Vector2d step = J.partialPivLu().solve(r);
    x -= step;
    if (step.norm() < 1e-15) break;
  }
  return x;
}

Eigen::Vector2d PinholeCamera::undistort_px(const Eigen::Vector2d& px) const {
  const Eigen::Vector2d n = undistort_to_normalized(px);
  return {fx * n.x() + cx, fy * n.y() + cy};
}

Eigen::Vector3d PinholeCamera::ray(const Eigen::Vector2d& px) const {
  const Eigen::Vector2d n = undistort_to_normalized(px);
  return Eigen::Vector3d(n.x(), n.y(), 1.0).normalized();
}

double PinholeCamera::horizontal_fov_rad() const {
  const Eigen::Vector2d l = undistort_to_normalized({0.0, cy}), r = undistort_to_normalized({width - 1.0, cy});
  return std::atan(-l.x()) + std::atan(r.x());
}

double PinholeCamera::vertical_fov_rad() const {
  const Eigen::Vector2d t = undistort_to_normalized({cx, 0.0}), b = undistort_to_normalized({cx, height - 1.0});
  return std::atan(-t.y()) + std::atan(b.y());
}

namespace {

// A camera file is text: OpenCV writes ASCII, people may add UTF-8 comments. Anything else (NUL, control
// bytes, invalid UTF-8) is refused before OpenCV's parser sees it, which on such bytes has thrown
// std::length_error and looped without end (both found by fuzz_camera). Files over 1 MB are refused too:
// a camera file with per-view errors of thousands of views is a few hundred kB.
void check_camera_text(const std::filesystem::path& path, const std::string& where) {
  constexpr std::uintmax_t kMaxBytes = 1 << 20;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw std::invalid_argument(where + ": cannot be read (" + ec.message() + ")");
  if (size > kMaxBytes) throw std::invalid_argument(where + ": " + std::to_string(size) + " bytes is too large for a camera file");
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw std::invalid_argument(where + ": cannot be read");
  std::size_t line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') ++line;
    if (c < 0x80) {
      if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f)
        throw std::invalid_argument(where + ": line " + std::to_string(line) + ": control byte " + std::to_string(c) + " in a text file");
      continue;
    }
    // UTF-8: a lead byte 110xxxxx, 1110xxxx or 11110xxx, then that many 10xxxxxx continuation bytes.
    const int more = (c & 0xe0) == 0xc0 ? 1 : (c & 0xf0) == 0xe0 ? 2 : (c & 0xf8) == 0xf0 ? 3 : -1;
    bool ok = more > 0 && i + static_cast<std::size_t>(more) < text.size();
    for (int k = 1; ok && k <= more; ++k) ok = (static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]) & 0xc0) == 0x80;
    if (!ok) throw std::invalid_argument(where + ": line " + std::to_string(line) + ": bytes that are not UTF-8 text");
    i += static_cast<std::size_t>(more);
  }
}

std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  for (auto& ch : e) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return e;
}

// OpenCV allocates rows x cols before it reads the data: a file claiming a huge matrix would take
// gigabytes (found by fuzz/fuzz_camera). Refuse sizes that the data in the file cannot fill.
void check_matrix_node(const cv::FileNode& node, const std::string& key, const std::string& where) {
  if (!node.isMap()) return;  // not a matrix at all: the read below refuses it
  const cv::FileNode rows = node["rows"], cols = node["cols"], data = node["data"];
  const bool sized = rows.isInt() && cols.isInt() && static_cast<int>(rows) > 0 && static_cast<int>(cols) > 0;
  const double cells = sized ? static_cast<double>(static_cast<int>(rows)) * static_cast<int>(cols) : 0.0;
  if (!sized || data.empty() || cells > static_cast<double>(data.size()) || cells > 1e6)
    throw std::invalid_argument(where + ": key '" + key + "' is not an OpenCV matrix whose rows x cols match its data");
}

cv::Mat read_matrix(const cv::FileStorage& fs, const std::string& key, const std::string& where) {
  const cv::FileNode node = fs[key];
  if (node.empty()) throw std::invalid_argument(where + ": missing key '" + key + "'");
  check_matrix_node(node, key, where);
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception&) {
    throw std::invalid_argument(where + ": key '" + key + "' is not an OpenCV matrix");
  }
  if (m.empty()) throw std::invalid_argument(where + ": key '" + key + "' is not an OpenCV matrix");
  m.convertTo(m, CV_64F);
  return m;
}

int read_size(const cv::FileStorage& fs, const std::string& key, const std::string& where) {
  const cv::FileNode node = fs[key];
  if (node.empty()) throw std::invalid_argument(where + ": missing key '" + key + "'");
  if (!node.isInt()) throw std::invalid_argument(where + ": key '" + key + "' must be an integer");
  const int v = static_cast<int>(node);
  if (v <= 0 || v > 100000) throw std::invalid_argument(where + ": key '" + key + "' must be a positive size, got " + std::to_string(v));
  return v;
}

// LoadCamera's body; it turns any other exception into the file's fault.
PinholeCamera LoadCameraFile(const std::filesystem::path& path) {
  const std::string where = path.string();
  const std::string ext = lower_extension(path);
  if (ext != ".yaml" && ext != ".yml" && ext != ".json" && ext != ".xml")
    throw std::invalid_argument(where + ": camera file must end in .yaml, .yml, .json or .xml");
  if (!std::filesystem::is_regular_file(path)) throw std::invalid_argument(where + ": no such camera file");
  check_camera_text(path, where);
  cv::FileStorage fs;
  try {
    if (!fs.open(path.string(), cv::FileStorage::READ)) throw std::invalid_argument(where + ": cannot be read as a camera file");
  } catch (const cv::Exception& e) {
    throw std::invalid_argument(where + ": not a valid " + ext.substr(1) + " camera file (" + e.err + ")");
  }
  PinholeCamera c;
  c.width = read_size(fs, "image_width", where);
  c.height = read_size(fs, "image_height", where);
  const cv::Mat K = read_matrix(fs, "camera_matrix", where);
  if (K.rows != 3 || K.cols != 3) throw std::invalid_argument(where + ": key 'camera_matrix' must be 3x3");
  if (K.at<double>(0, 1) != 0 || K.at<double>(1, 0) != 0 || K.at<double>(2, 0) != 0 || K.at<double>(2, 1) != 0 ||
      K.at<double>(2, 2) != 1)
    throw std::invalid_argument(where + ": key 'camera_matrix' must be [fx 0 cx; 0 fy cy; 0 0 1]");
  c.fx = K.at<double>(0, 0);
  c.fy = K.at<double>(1, 1);
  c.cx = K.at<double>(0, 2);
  c.cy = K.at<double>(1, 2);
  const cv::Mat D = read_matrix(fs, "distortion_coefficients", where);
  if (D.rows != 1 && D.cols != 1) throw std::invalid_argument(where + ": key 'distortion_coefficients' must be a vector");
  c.distortion_count = static_cast<int>(D.total());
  if (c.distortion_count != 4 && c.distortion_count != 5 && c.distortion_count != 8)
    throw std::invalid_argument(where + ": key 'distortion_coefficients' must have 4, 5 or 8 entries, got " +
                                std::to_string(c.distortion_count));
  for (int i = 0; i < c.distortion_count; ++i) c.distortion[i] = D.at<double>(i);
  if (const cv::FileNode e = fs["avg_reprojection_error"]; !e.empty()) {
    if (!e.isReal() && !e.isInt()) throw std::invalid_argument(where + ": key 'avg_reprojection_error' must be a number");
    c.avg_reprojection_error = static_cast<double>(e);
  }
  if (const cv::FileNode e = fs["per_view_reprojection_errors"]; !e.empty()) {
    check_matrix_node(e, "per_view_reprojection_errors", where);
    cv::Mat m;
    try {
      e >> m;
    } catch (const cv::Exception&) {
      throw std::invalid_argument(where + ": key 'per_view_reprojection_errors' is not an OpenCV matrix");
    }
    m.convertTo(m, CV_64F);
    for (std::size_t i = 0; i < m.total(); ++i) c.per_view_errors.push_back(m.at<double>(static_cast<int>(i)));
  }
  if (const std::string problem = c.Check(); !problem.empty()) throw std::invalid_argument(where + ": " + problem);
  return c;
}

}  // namespace

PinholeCamera LoadCamera(const std::filesystem::path& path) {
  // OpenCV's parsers throw more than cv::Exception on some malformed files (std::length_error from a
  // string sized by garbage, found by fuzz_camera): every such failure is the file's, and said so.
  try {
    return LoadCameraFile(path);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    throw std::invalid_argument(path.string() + ": not a valid camera file (" + e.what() + ")");
  }
}

cv::Mat NormalizedCoordinateMap(const PinholeCamera& camera) {
  cv::Mat map(camera.height, camera.width, CV_32FC2);
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector2d n = camera.undistort_to_normalized(Eigen::Vector2d(u, v));
      map.at<cv::Vec2f>(v, u) = cv::Vec2f(static_cast<float>(n.x()), static_cast<float>(n.y()));
    }
  return map;
}

void SaveCamera(const PinholeCamera& camera, const std::filesystem::path& path) {
  if (const std::string problem = camera.Check(); !problem.empty())
    throw std::invalid_argument("camera to save is invalid: " + problem);
  const std::string ext = lower_extension(path);
  if (ext != ".yaml" && ext != ".yml" && ext != ".json" && ext != ".xml")
    throw std::invalid_argument(path.string() + ": camera file must end in .yaml, .yml, .json or .xml");
  // cv::FileStorage picks the format from the name, so the temporary keeps the extension.
  const std::filesystem::path tmp = path.parent_path() / (path.stem().string() + ".tmp" + path.extension().string());
  {
    cv::FileStorage fs(tmp.string(), cv::FileStorage::WRITE);
    if (!fs.isOpened()) throw std::invalid_argument(path.string() + ": cannot be written");
    fs << "image_width" << camera.width << "image_height" << camera.height;
    fs << "camera_matrix" << cv::Mat(camera.camera_matrix());
    fs << "distortion_coefficients" << camera.distortion_coefficients();
    if (camera.avg_reprojection_error) fs << "avg_reprojection_error" << *camera.avg_reprojection_error;
    if (!camera.per_view_errors.empty()) fs << "per_view_reprojection_errors" << cv::Mat(camera.per_view_errors).t();
    fs.release();
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::invalid_argument(path.string() + ": cannot be written (" + ec.message() + ")");
  }
}

}  // namespace st::vision
