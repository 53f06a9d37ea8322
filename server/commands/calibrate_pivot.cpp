// smart-trocar calibrate --pivot: the incision point from a pose CSV recorded while the trocar pivots
// about it (vision/geometry/pivot_fit.h), in the room and in the camera frame, and with a rig in the trocar
// frame, where it should be the origin; --write-rig writes the rig with its translation corrected so that
// it is.
//
// The camera is rigid on the trocar, so every room_from_camera_i maps one camera-frame point q (the pivot)
// to one room point p: R_i q + t_i = p. The fit is trimmed: a frame whose pose was misread (a hand over the
// lens, a wrong cross) is dropped rather than allowed to pull the pivot.
#include "server/commands/calibrate_pivot.h"

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "server/cli/args.h"
#include "server/io/pose_csv.h"
#include "vision/geometry/pivot_fit.h"
#include "vision/rig/rig.h"
#include "vision/rig/text_file.h"

namespace st::cli {
namespace {

// Below this the pivot is barely determined: the fit's error grows as 1 / angle and a few degrees of
// pivoting is what a surgeon does in a second; the recording pivots by up to 18 degrees.
constexpr double kMinRotationRangeDeg = 5.0;

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

int CalibratePivot(const std::vector<std::string>& argv) {
  Args args("smart-trocar calibrate --pivot POSES [--rig RIG] [--write-rig FILE] [--out FILE]",
            "The incision (pivot) point from a pose CSV recorded while the trocar pivots about it: in the room, in\n"
            "the camera frame and, with --rig, in the trocar frame, with the RMS of the fit and the poses used, as\n"
            "JSON on stdout (and in --out). --write-rig writes RIG with trocar_from_camera's translation set so that\n"
            "the pivot is the trocar frame's origin (its rotation is kept).");
  args.option("pivot", "POSES", "pose CSV (DESIGN.md) of the pivoting sequence", std::nullopt, true)
      .option("rig", "RIG", "the port's rig.json")
      .option("write-rig", "FILE", "rig.json to write with the fitted translation (needs --rig)")
      .option("out", "FILE", "also write the JSON here")
      .option("outlier-sigmas", "K", "drop poses whose residual is beyond K robust sigmas", "4");
  args.parse(argv);
  if (args.has("write-rig") && !args.has("rig")) throw UsageError("--write-rig needs --rig, whose rotation and camera it keeps");
  const double outlier_sigmas = args.get_double("outlier-sigmas");
  if (!(outlier_sigmas > 0)) throw UsageError("--outlier-sigmas must be positive");

  const std::string poses_path = args.get("pivot");
  std::ifstream in(poses_path);
  if (!in) throw std::invalid_argument("cannot read pose CSV " + poses_path);
  const std::vector<server::PoseRow> rows = server::ReadPoseCsv(in, poses_path);
  std::vector<Eigen::Isometry3d> room_from_camera;
  for (const auto& row : rows)
    if (row.valid) room_from_camera.push_back(row.room_from_camera);
  if (room_from_camera.size() < 10)
    throw std::invalid_argument(poses_path + ": " + std::to_string(room_from_camera.size()) + " valid poses; a pivot fit needs at least 10");
  const double range_deg = vision::RotationRangeDeg(room_from_camera);
  if (range_deg < kMinRotationRangeDeg)
    throw std::invalid_argument(poses_path + ": the trocar turns by only " + std::to_string(range_deg) + " degrees; pivot it by at least " +
                                std::to_string(kMinRotationRangeDeg) + " degrees about the incision");
  const auto fit = vision::TrimmedPivotCalibration(room_from_camera, outlier_sigmas);
  if (!fit) throw std::invalid_argument(poses_path + ": the poses do not determine a pivot (they turn about one axis only)");

  nlohmann::json out = {{"poses", room_from_camera.size()},
                        {"poses_used", fit->used_count},
                        {"rotation_range_deg", range_deg},
                        {"pivot_in_room_mm", Vec(fit->fit.pivot_in_world)},
                        {"pivot_in_camera_mm", Vec(fit->fit.tip_in_tool)},
                        {"rms_mm", fit->fit.rms_residual}};
  if (args.has("rig")) {
    vision::Rig rig = vision::LoadRig(args.get("rig"));
    out["pivot_in_trocar_mm"] = Vec(rig.trocar_from_camera * fit->fit.tip_in_tool);
    if (args.has("write-rig")) {
      rig.trocar_from_camera.translation() = -(rig.trocar_from_camera.linear() * fit->fit.tip_in_tool);
      vision::SaveRig(rig, args.get("write-rig"));
      out["rig_written"] = args.get("write-rig");
    }
  }
  const std::string text = out.dump(2) + "\n";
  if (args.has("out")) vision::WriteTextFileAtomic(args.get("out"), text, "pivot result");
  std::cout << text;
  return 0;
}

}  // namespace st::cli
