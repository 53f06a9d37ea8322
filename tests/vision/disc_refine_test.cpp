// The tracking read (DiscDetector::Refine) must read a moving disc as well as the issue asks of any
// reading: every code, insertion, tilt and roll within the targets, on sequences through the tracker.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <memory>

#include "vision/disc_scenes.h"
#include "vision/instrument/disc_detector.h"
#include "vision/instrument/disc_tracker.h"

using namespace st;

namespace {
double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}
}  // namespace

TEST_CASE("the tracking read meets the reading targets on moving discs of every code", "[disc][disc_refine]") {
  const auto& ceiling = testing::Ceiling();
  const vision::InstrumentCatalog catalog = vision::DefaultInstrumentCatalog();
  const Eigen::Isometry3d trocar_from_camera = vision::DefaultTrocarFromCamera();
  const auto detector = std::make_shared<const vision::DiscDetector>(ceiling.camera, trocar_from_camera, catalog);
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> kelvin(3000, 6500), unit(0, 1);
  constexpr int kFrames = 16;
  int frames = 0, right = 0, wrong = 0, refined = 0, refine_wrong = 0;
  std::vector<int> right_per_code(catalog.instruments.size(), 0);
  std::vector<double> insertion_err, tilt_err, roll_err;
  for (size_t code = 0; code < catalog.instruments.size(); ++code) {
    const vision::CatalogInstrument& ins = catalog.instruments[code];
    vision::TrocarMotionOptions motion = testing::MotionWith(ins, 300 + code);
    motion.insertion_min_mm = 40;
    motion.insertion_max_mm = 230;
    motion.profile = code % 2 ? vision::MotionProfile::kHesitant : vision::MotionProfile::kSmooth;
    const auto samples = vision::GenerateTrocarMotion(motion, kFrames);
    const double temperature_k = kelvin(rng);
    const double glare = unit(rng) < 0.3 ? 0.3 + 0.7 * unit(rng) : 0.0;
    vision::DiscTracker tracker(detector);
    vision::DiscObservation last;
    for (const auto& sample : samples) {
      vision::TrocarFrameSpec spec = vision::StandardFrameSpec(sample.room_from_trocar * trocar_from_camera, rng);
      spec.trocar_from_camera = trocar_from_camera;
      spec.imaging.colour_temperature_k = temperature_k;
      spec.instrument = sample.instrument;
      spec.disc_glare = glare;
      const vision::TrocarFrame frame = ceiling.renderer->Render(spec);
      if (last.present) {
        const vision::DiscObservation r = detector->Refine(frame.image, last);
        if (r.present && r.confidence >= detector->options().confident_stop) {
          ++refined;
          refine_wrong += r.colour0 != ins.colour0 || r.colour1 != ins.colour1;
        }
      }
      const vision::DiscObservation obs = tracker.Read(frame.image);
      last = obs;
      ++frames;
      const bool ok = obs.present && obs.colour0 == ins.colour0 && obs.colour1 == ins.colour1;
      wrong += obs.present && !ok;
      if (!ok) continue;
      ++right;
      ++right_per_code[code];
      const auto& truth = frame.instrument;
      insertion_err.push_back(std::abs(obs.insertion_mm - truth.state.insertion_mm));
      tilt_err.push_back(AngleDeg(obs.axis_u_in_trocar, truth.in_trocar.axis_u));
      if (ins.colour0 != ins.colour1 && obs.roll_rad)
        roll_err.push_back(std::abs(std::remainder(*obs.roll_rad - truth.state.roll_rad, 2 * M_PI)) * 180.0 / M_PI);
    }
  }
  std::printf("tracked disc: %d frames, right %d, wrong %d; refined %d of %d (wrong %d)\n", frames, right, wrong, refined,
              frames - static_cast<int>(catalog.instruments.size()), refine_wrong);
  std::printf("tracked disc: insertion median %.3f p95 %.3f mm; tilt median %.3f deg; roll median %.2f p95 %.2f deg (n=%zu)\n",
              testing::Quantile(insertion_err, 0.5), testing::Quantile(insertion_err, 0.95), testing::Quantile(tilt_err, 0.5),
              testing::Quantile(roll_err, 0.5), testing::Quantile(roll_err, 0.95), roll_err.size());
  // Issue 5: right in 99.5 % of frames with the rim in view (here all of it), wrong in at most 0.1 %.
  CHECK(right >= 0.995 * frames);
  CHECK(wrong <= 0.001 * frames);
  for (size_t c = 0; c < right_per_code.size(); ++c) CHECK(right_per_code[c] > 0);
  // The tracking read does the work after the first frame of a sequence, and never reads a wrong code.
  CHECK(refined >= 0.9 * (frames - static_cast<int>(catalog.instruments.size())));
  CHECK(refine_wrong == 0);
  CHECK(testing::Quantile(insertion_err, 0.5) <= 0.5);
  CHECK(testing::Quantile(insertion_err, 0.95) <= 1.5);
  CHECK(testing::Quantile(tilt_err, 0.5) <= 0.2);
  CHECK(testing::Quantile(roll_err, 0.5) <= 2.0);
}
