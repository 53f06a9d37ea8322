// One port's rig (DESIGN.md "File formats", rig.json): the port name, its camera file and where the
// camera sits on the trocar head.
//   {"port": "P1", "camera": "camera.yaml",
//    "trocar_from_camera": {"position_mm": [x, y, z], "quaternion_wxyz": [w, x, y, z]}}
// The camera path is relative to the rig file's folder unless absolute.
// Thread-safety: plain values; const use from several threads is safe.
#pragma once
#include <Eigen/Geometry>
#include <filesystem>
#include <string>

#include "vision/camera/camera_model.h"

namespace st::vision {

struct Rig {
  std::string port = "P1";
  std::string camera_file = "camera.yaml";
  PinholeCamera camera;
  Eigen::Isometry3d trocar_from_camera = Eigen::Isometry3d::Identity();
};

// The rig used by the renderer's defaults: a camera 25 mm off the trocar axis (on trocar +x) and 90 mm
// above the pivot, looking up the trocar axis tilted 12 degrees towards it, with image +x pointing at the
// axis, so the disc marker appears in the right half of the image where the wider field of view is.
Eigen::Isometry3d DefaultTrocarFromCamera();

// The standard camera of the project's conditions: 640x480, 70 degrees horizontal, k1 = -0.22, k2 = 0.06.
PinholeCamera StandardTrocarCamera();

// Reads rig.json and its camera file; throws std::invalid_argument naming the file and field.
Rig LoadRig(const std::filesystem::path& path);
// The same from rig.json's text (a port's rig as a service stores it): a relative camera path is taken
// from camera_dir; `what` names the rig in error messages.
Rig RigFromJson(const std::string& text, const std::filesystem::path& camera_dir, const std::string& what);
// Writes rig.json (not the camera file), atomically.
void SaveRig(const Rig& rig, const std::filesystem::path& path);

}  // namespace st::vision
