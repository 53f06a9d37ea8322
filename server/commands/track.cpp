// smart-trocar track: per-frame tracking of a video or a folder of frames: the trocar camera's pose from the
// ceiling (and the disc marker into the tool CSV), markerless instruments in laparoscope video
// (--endoscope), or the articulated forceps and its jaw opening in laparoscope video (--forceps).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "server/commands/forceps_training_args.h"
#include "server/io/forceps_csv.h"
#include "server/io/frame_source.h"
#include "server/track/forceps_tracking.h"
#include "server/track/trocar_tracking.h"
#include "vision/endoscope/frangi_tracker.h"
#include "vision/endoscope/insertion_points.h"
#include "vision/endoscope/stereo_tip_tracker.h"

namespace {

namespace fs = std::filesystem;

constexpr const char* kEndoColumns =
    "frame,t_s,track_id,tip_x_px,tip_y_px,axis_dx,axis_dy,"
    "border0_x_px,border0_y_px,border0_dx,border0_dy,border1_x_px,border1_y_px,border1_dx,border1_dy,confidence,"
    "tip_x_mm,tip_y_mm,tip_z_mm,axis_dx_cam,axis_dy_cam,axis_dz_cam,right_tip_x_px,right_tip_y_px,head_x_px,head_y_px,insertion_id";
// Fields after t_s, all empty on a row for a frame without instruments.
constexpr int kEndoFieldsAfterTime = 25;

std::string Num(double v, int precision) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

// insertion_id: the instrument's insertion point (vision/endoscope/insertion_points.h), -1 while undetermined.
void WriteRow(std::ostream& out, long long frame, double t_s, const st::vision::InstrumentTrack* t, int insertion_id = -1) {
  out << frame << "," << Num(t_s, 4) << ",";
  if (!t) {
    out << std::string(kEndoFieldsAfterTime - 1, ',') << "\n";
    return;
  }
  out << t->track_id << "," << Num(t->tip_px.x(), 2) << "," << Num(t->tip_px.y(), 2) << "," << Num(t->axis.dir.x(), 5) << ","
      << Num(t->axis.dir.y(), 5);
  for (const auto& b : t->borders) {
    out << "," << Num(b.point_px.x(), 2) << "," << Num(b.point_px.y(), 2) << "," << Num(b.dir.x(), 5) << "," << Num(b.dir.y(), 5);
  }
  out << "," << Num(t->confidence, 3);
  if (t->tip_in_camera_mm) {
    out << "," << Num(t->tip_in_camera_mm->x(), 2) << "," << Num(t->tip_in_camera_mm->y(), 2) << "," << Num(t->tip_in_camera_mm->z(), 2);
  } else {
    out << ",,,";
  }
  if (t->axis_dir_in_camera) {
    out << "," << Num(t->axis_dir_in_camera->x(), 5) << "," << Num(t->axis_dir_in_camera->y(), 5) << ","
        << Num(t->axis_dir_in_camera->z(), 5);
  } else {
    out << ",,,";
  }
  if (t->right_tip_px) {
    out << "," << Num(t->right_tip_px->x(), 2) << "," << Num(t->right_tip_px->y(), 2);
  } else {
    out << ",,";
  }
  if (t->head_px) {  // the instrument's head (the clevis behind the jaws), which the tip is ahead of
    out << "," << Num(t->head_px->x(), 2) << "," << Num(t->head_px->y(), 2);
  } else {
    out << ",,";
  }
  out << "," << insertion_id << "\n";
}

int TrackEndoscope(const st::cli::Args& args) {
  const auto video = args.get_optional("video");
  const auto frames = args.get_optional("frames");
  if (video.has_value() == frames.has_value()) throw st::cli::UsageError("give exactly one of --video FILE and --frames DIR");
  const double fps = args.get_double("fps");
  if (!(fps > 0)) throw st::cli::UsageError("--fps must be positive");
  const double diameter = args.get_double("shaft-diameter-mm");
  if (!(diameter > 0)) throw st::cli::UsageError("--shaft-diameter-mm must be positive");
  const st::vision::PinholeCamera camera = st::vision::LoadCamera(args.get("camera"));
  std::unique_ptr<st::vision::EndoscopeTracker> tracker;
  const bool stereo = args.has("stereo");
  if (stereo) {
    tracker = std::make_unique<st::vision::StereoTipTracker>(st::vision::LoadStereoCamera(camera, args.get("stereo")),
                                                             st::vision::StereoTipTrackerOptions{});
  } else {
    st::vision::FrangiTrackerOptions options;
    options.camera = camera;
    options.shaft_radius_mm = 0.5 * diameter;
    tracker = std::make_unique<st::vision::FrangiTracker>(options);
  }
  auto source = video ? st::server::FrameSource::Video(*video, fps) : st::server::FrameSource::Folder(*frames, fps);
  const fs::path out_path = args.get("out");
  const fs::path tmp = out_path.string() + ".tmp";
  std::ofstream out(tmp);
  if (!out) throw std::invalid_argument("cannot write " + tmp.string());
  out << kEndoColumns << "\n";
  // Instruments told apart by their ports, in the camera frame: the laparoscope is taken to be held still.
  st::vision::InsertionPoints insertions;
  long long frame = 0;
  for (; auto next = source->Next(); ++frame) {
    const cv::Mat& image = next->image;
    cv::Mat left = image, right;
    if (stereo) {
      if (image.cols != 2 * camera.width || image.rows != camera.height) {
        throw std::invalid_argument("frame " + std::to_string(frame) + " is " + std::to_string(image.cols) + "x" +
                                    std::to_string(image.rows) + "; stereo frames are side by side, " +
                                    std::to_string(2 * camera.width) + "x" + std::to_string(camera.height));
      }
      left = image(cv::Rect(0, 0, camera.width, camera.height));
      right = image(cv::Rect(camera.width, 0, camera.width, camera.height));
    } else if (image.cols != camera.width || image.rows != camera.height) {
      throw std::invalid_argument("frame " + std::to_string(frame) + " is " + std::to_string(image.cols) + "x" +
                                  std::to_string(image.rows) + " but the camera is " + std::to_string(camera.width) + "x" +
                                  std::to_string(camera.height));
    }
    const st::vision::TrackedFrame result = tracker->track(left, right);
    const double t_s = frame / fps;
    if (result.instruments.empty()) WriteRow(out, frame, t_s, nullptr);
    for (const auto& inst : result.instruments) {
      int insertion_id = -1;
      if (inst.axis_point_in_camera_mm && inst.axis_dir_in_camera && inst.axis_dir_in_camera->norm() > 0 &&
          inst.axis_dir_in_camera->allFinite() && inst.axis_point_in_camera_mm->allFinite())
        insertion_id = insertions.Assign(inst.track_id, st::vision::Line3d{*inst.axis_point_in_camera_mm, *inst.axis_dir_in_camera});
      WriteRow(out, frame, t_s, &inst, insertion_id);
    }
  }
  out.close();
  if (!out) throw std::runtime_error("failed writing " + tmp.string());
  fs::rename(tmp, out_path);
  std::cerr << "smart-trocar track: " << frame << " frames -> " << out_path.string() << "\n";
  return 0;
}

int TrackTrocar(const st::cli::Args& args) {
  st::server::TrocarTrackingJob job;
  if (!args.has("camera") || !args.has("out")) throw st::cli::UsageError("trocar tracking needs --camera CAM and --out FILE");
  job.camera = args.get("camera");
  job.out = args.get("out");
  if (const auto p = args.get_optional("poster")) job.poster = *p;
  if (const auto a = args.get_optional("aruco-area")) job.aruco_area = *a;
  if (const auto m = args.get_optional("markerless")) job.markerless_roi = *m;
  if (const auto v = args.get_optional("video")) job.video = *v;
  if (const auto f = args.get_optional("frames")) job.frames = *f;
  if (const auto r = args.get_optional("rig")) job.rig = *r;
  if (const auto c = args.get_optional("catalog")) job.catalog = *c;
  if (const auto t = args.get_optional("tools")) job.tools = *t;
  job.fps = args.get_double("fps");
  if (!(job.fps > 0)) throw st::cli::UsageError("--fps must be positive");
  job.tracking_mode = !args.is_set("full-detection");
  const st::server::TrocarTrackingSummary s = st::server::RunTrocarTracking(job);
  std::cerr << "smart-trocar track: " << s.frames << " frames, " << s.valid << " with a pose -> " << job.out.string();
  if (job.tools) std::cerr << "; " << s.instrument_frames << " with an instrument -> " << job.tools->string();
  std::cerr << "\n";
  return 0;
}

int TrackForceps(const st::cli::Args& args) {
  if (!args.has("camera") || !args.has("out")) throw st::cli::UsageError("--forceps needs --camera CAM and --out FILE");
  st::server::ForcepsTrackingJob job;
  job.camera = args.get("camera");
  job.out = args.get("out");
  if (const auto v = args.get_optional("video")) job.video = *v;
  if (const auto f = args.get_optional("frames")) job.frames = *f;
  job.fps = args.get_double("fps");
  job.training = st::cli::ForcepsTrainingFromArgs(args);
  job.training.frames = static_cast<int>(args.get_int("training-frames"));
  job.instrument.jaw_length_mm = args.get_double("jaw-length-mm");
  job.instrument.shaft_radius_mm = 0.5 * args.get_double("shaft-diameter-mm");
  job.instrument.clevis_length_mm = args.get_double("clevis-mm");
  job.instrument.jaw_radius_at_joint_mm = args.get_double("jaw-joint-radius-mm");
  job.instrument.jaw_radius_at_tip_mm = args.get_double("jaw-tip-radius-mm");
  job.log = &std::cerr;
  const st::server::ForcepsTrackingSummary s = st::server::RunForcepsTracking(job);
  std::cerr << "smart-trocar track: " << s.frames << " frames, " << s.found << " with the forceps -> " << job.out.string() << "\n";
  return 0;
}

int Track(const std::vector<std::string>& argv) {
  st::cli::Args args(
      "smart-trocar track --endoscope --camera CAM [--stereo STEREO_CAM] (--video FILE | --frames DIR) --out endo.csv\n"
      "       smart-trocar track --camera CAM (--poster MAP | --aruco-area WxH) (--video FILE | --frames DIR) --out poses.csv "
      "[--rig RIG --catalog CATALOG --tools tools.csv]\n"
      "       smart-trocar track --camera CAM --markerless X,Y,W,H --rig RIG (--video FILE | --frames DIR) --out poses.csv\n"
      "       smart-trocar track --forceps --camera CAM (--video FILE | --frames DIR) --out forceps.csv",
      std::string("Tracks instruments frame by frame. --endoscope: markerless instruments in laparoscope video, "
                  "monocular (Frangi shaft edges, 3D from the shaft radius) or with --stereo (Hough line pairs, "
                  "tip triangulated). STEREO_CAM holds the right camera (camera-file keys) and R, T of "
                  "stereoCalibrate (x_right = R x_left + T, mm); stereo frames are the two channels side by "
                  "side, left first. --frames reads DIR's images in name order, frame numbers from 0, t_s from "
                  "--fps. The endo CSV has one row per instrument per frame (one row with empty fields when a "
                  "frame has none), columns:\n  ") +
          kEndoColumns +
          "\ntip/border/axis in pixels of the (left) image, axis_d* the unit image direction from tip to handle; "
          "tip_*_mm and axis_d*_cam in the left camera frame (mm, x right, y down, z forward), empty when "
          "not determined; right_tip_* for stereo.\n"
          "Without --endoscope: trocar mode, the camera's pose in the room from the ceiling poster (--poster) or an "
          "ArUco board (--aruco-area), written as the pose CSV frame,t_s,valid,x_mm,y_mm,z_mm,qw,qx,qy,qz,rms_px,points "
          "(room_from_camera; valid=0 where no pose was found); with --rig/--catalog/--tools also the disc marker "
          "into the tool CSV of DESIGN.md. --markerless: no poster; the rotation relative to the first frame from ceiling "
          "features (KLT) in the region X,Y,W,H (px), the camera turning about the rig's pivot; the pose CSV then holds "
          "the camera in the first frame's camera frame (mm), not in the room.\n"
          "--forceps: the articulated forceps (CRF over part-forest hypotheses; its detector is trained at start-up on "
          "rendered frames, ~25 s, of randomised instruments unless --train-appearance toy; give the instrument's geometry: "
          "--jaw-length-mm, --shaft-diameter-mm, --clevis-mm, --jaw-joint-radius-mm, --jaw-tip-radius-mm) and its 3D jaw opening, one row per frame:\n  " +
          std::string(st::server::kForcepsCsvHeader) +
          "\nfound=0 rows leave the rest empty; `analyze --gripper` reads the opening as the gripper signal.");
  args.flag("endoscope", "track instruments in laparoscope video")
      .flag("forceps", "track the articulated forceps and its jaw opening in laparoscope video")
      .option("training-frames", "N", "forceps: rendered frames the part detector is trained on", "120")
      .option("jaw-length-mm", "MM", "forceps: jaw length, pivot to tip (the 3D jaw model)", "12")
      .option("clevis-mm", "MM", "forceps: clevis length between the shaft's end and the pivot (0: none)", "0")
      .option("jaw-joint-radius-mm", "MM", "forceps: jaw radius at the pivot", "1.125")
      .option("jaw-tip-radius-mm", "MM", "forceps: jaw radius at the tip (a dissector's tapers to a third)", "1.125")
      .option("poster", "MAP", "trocar mode: the poster map")
      .option("aruco-area", "WxH", "trocar mode: an ArUco grid board for that area (mm) instead of a poster")
      .option("markerless", "X,Y,W,H", "trocar mode without a poster: rotation from ceiling features in that region")
      .option("rig", "RIG", "trocar mode: rig.json (port, trocar_from_camera) for instruments and the markerless pivot")
      .option("catalog", "CATALOG", "trocar mode: instruments.json")
      .option("tools", "FILE", "trocar mode: the tool CSV (DESIGN.md), with --rig and --catalog")
      .flag("full-detection", "trocar mode: detect over the whole image every frame (no tracking mode)")
      .option("camera", "CAM", "camera file (the left camera for stereo)")
      .option("stereo", "STEREO_CAM", "right camera and extrinsics: stereo tracking")
      .option("video", "FILE", "input video")
      .option("frames", "DIR", "input frames folder")
      .option("fps", "HZ", "frame rate for t_s with --frames", "30")
      .option("shaft-diameter-mm", "MM", "instrument shaft diameter (monocular 3D, forceps jaw model)", "5")
      .option("out", "FILE", "output CSV");
  st::cli::AddForcepsTrainingOptions(args);
  args.parse(argv);
  if (args.is_set("endoscope") && args.is_set("forceps")) throw st::cli::UsageError("give at most one of --endoscope and --forceps");
  if (args.is_set("forceps")) return TrackForceps(args);
  if (!args.is_set("endoscope")) return TrackTrocar(args);
  if (!args.has("camera")) throw st::cli::UsageError("--endoscope needs --camera CAM");
  if (!args.has("out")) throw st::cli::UsageError("--endoscope needs --out FILE");
  return TrackEndoscope(args);
}

const st::cli::RegisterCommand kTrack("", "track", "trocar pose from the ceiling, or instruments in laparoscope video (--endoscope, --forceps)", Track);

}  // namespace
