#include "vision/rig/rig.h"

#include "vision/rig/text_file.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace st::vision {

Eigen::Isometry3d DefaultTrocarFromCamera() {
  // Columns: camera x, y, z in the trocar frame before the tilt.
  Eigen::Matrix3d r;
  r.col(0) = -Eigen::Vector3d::UnitX();
  r.col(1) = -Eigen::Vector3d::UnitY();
  r.col(2) = Eigen::Vector3d::UnitZ();
  // Tilt about camera y so that the optical axis leans towards the trocar axis (towards camera +x).
  const double tilt = 12.0 * M_PI / 180.0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r * Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(25.0, 0.0, 90.0);
  return t;
}

PinholeCamera StandardTrocarCamera() {
  PinholeCamera c = PinholeCamera::FromFieldOfView(640, 480, 70.0 * M_PI / 180.0);
  c.distortion[0] = -0.22;
  c.distortion[1] = 0.06;
  c.distortion_count = 5;
  return c;
}

Rig LoadRig(const std::filesystem::path& path) {
  return RigFromJson(ReadTextFile(path, "rig"), path.parent_path(), "rig " + path.string());
}

Rig RigFromJson(const std::string& text, const std::filesystem::path& camera_dir, const std::string& who) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(who + ": not valid JSON: " + e.what());
  }
  Rig rig;
  try {
    if (!j.contains("port") || !j["port"].is_string()) throw std::invalid_argument("field 'port' must be a string");
    if (!j.contains("camera") || !j["camera"].is_string()) throw std::invalid_argument("field 'camera' must be a file name");
    if (!j.contains("trocar_from_camera")) throw std::invalid_argument("field 'trocar_from_camera' is missing");
    const auto& t = j["trocar_from_camera"];
    if (!t.contains("position_mm") || !t["position_mm"].is_array() || t["position_mm"].size() != 3)
      throw std::invalid_argument("field 'trocar_from_camera.position_mm' must be [x, y, z]");
    if (!t.contains("quaternion_wxyz") || !t["quaternion_wxyz"].is_array() || t["quaternion_wxyz"].size() != 4)
      throw std::invalid_argument("field 'trocar_from_camera.quaternion_wxyz' must be [w, x, y, z]");
    rig.port = j["port"].get<std::string>();
    rig.camera_file = j["camera"].get<std::string>();
    const auto& p = t["position_mm"];
    const auto& q = t["quaternion_wxyz"];
    Eigen::Quaterniond quat(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>());
    if (std::abs(quat.norm() - 1.0) > 1e-3) throw std::invalid_argument("field 'trocar_from_camera.quaternion_wxyz' is not a unit quaternion");
    rig.trocar_from_camera = Eigen::Isometry3d::Identity();
    rig.trocar_from_camera.linear() = quat.normalized().toRotationMatrix();
    rig.trocar_from_camera.translation() = Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(who + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(who + ": " + e.what());
  }
  std::filesystem::path camera_path = rig.camera_file;
  if (camera_path.is_relative()) camera_path = camera_dir / camera_path;
  rig.camera = LoadCamera(camera_path);
  return rig;
}

void SaveRig(const Rig& rig, const std::filesystem::path& path) {
  const Eigen::Quaterniond q(rig.trocar_from_camera.linear());
  const Eigen::Vector3d p = rig.trocar_from_camera.translation();
  nlohmann::json j = {{"port", rig.port},
                      {"camera", rig.camera_file},
                      {"trocar_from_camera", {{"position_mm", {p.x(), p.y(), p.z()}}, {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}}}};
  WriteTextFileAtomic(path, j.dump(2) + "\n", "rig");
}

}  // namespace st::vision
