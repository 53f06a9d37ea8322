// The instrument tip in the room, end to end: the trocar pose tracked from the ceiling, the disc read from
// the same frames by the port's disc tracker, and the rig's trocar_from_camera between them.
#include <catch2/catch.hpp>

#include <cstdio>
#include <memory>

#include "vision/disc_scenes.h"
#include "vision/instrument/disc_detector.h"
#include "vision/instrument/disc_tracker.h"
#include "vision/render/trocar_motion.h"
#include "vision/trocar/cross_target.h"
#include "vision/trocar/trocar_tracker.h"

using namespace st;

TEST_CASE("tip in the room end to end under standard conditions", "[disc][room]") {
  const auto& ceiling = testing::Ceiling();
  const vision::InstrumentCatalog catalog = vision::DefaultInstrumentCatalog();
  const Eigen::Isometry3d trocar_from_camera = vision::DefaultTrocarFromCamera();
  const auto detector = std::make_shared<const vision::DiscDetector>(ceiling.camera, trocar_from_camera, catalog);
  const vision::CrossTarget target(ceiling.map);
  std::mt19937 rng(77);
  std::vector<double> tip_err;
  int frames = 0, tracked = 0;
  for (int sequence = 0; sequence < 4; ++sequence) {
    const vision::CatalogInstrument& ins = catalog.instruments[static_cast<size_t>(5 * sequence + 2)];
    vision::TrocarMotionOptions motion = testing::MotionWith(ins, static_cast<std::uint64_t>(100 + sequence));
    motion.insertion_min_mm = 60;
    motion.insertion_max_mm = 200;
    vision::TrocarTracker tracker(target, ceiling.camera);
    vision::DiscTracker disc(detector);  // as the service reads a port: the tracking read after the first frame
    const auto samples = vision::GenerateTrocarMotion(motion, 45);
    for (const auto& sample : samples) {
      vision::TrocarFrameSpec spec = vision::StandardFrameSpec(sample.room_from_trocar * trocar_from_camera, rng);
      spec.imaging.colour_temperature_k = std::uniform_real_distribution<double>(3000, 6500)(rng);
      spec.trocar_from_camera = trocar_from_camera;
      spec.instrument = sample.instrument;
      const vision::TrocarFrame frame = ceiling.renderer->Render(spec);
      ++frames;
      const vision::TrackedFrame pose = tracker.Track(frame.image, static_cast<std::int64_t>(sample.t_s * 1e6));
      const vision::DiscObservation obs = disc.Read(frame.image);
      if (!pose.pose.settled() || !obs.present || frame.instrument.rim_visible_fraction < 0.7) continue;
      ++tracked;
      const Eigen::Vector3d tip = vision::TipInRoom(pose.pose.room_from_camera, trocar_from_camera, obs.tip_in_trocar);
      tip_err.push_back((tip - frame.instrument.tip_in_room).norm());
    }
  }
  std::printf("tip in room: %d/%d frames, median %.2f mm, p95 %.2f mm\n", tracked, frames, testing::Quantile(tip_err, 0.5),
              testing::Quantile(tip_err, 0.95));
  CHECK(tracked >= 0.8 * frames);
  CHECK(testing::Quantile(tip_err, 0.5) <= 2.0);
  CHECK(testing::Quantile(tip_err, 0.95) <= 5.0);
}
