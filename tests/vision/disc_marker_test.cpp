// The disc marker under the standard conditions (disc_scenes.h): identification, insertion, tilt, roll.
#include <catch2/catch.hpp>

#include <cstdio>

#include "vision/disc_scenes.h"
#include "vision/instrument/disc_detector.h"

using namespace st;

namespace {

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

}  // namespace

TEST_CASE("disc marker: identification, insertion, tilt and roll under standard conditions", "[disc]") {
  const auto& ceiling = testing::Ceiling();
  const vision::InstrumentCatalog catalog = vision::DefaultInstrumentCatalog();
  REQUIRE(catalog.instruments.size() == 21);
  const vision::DiscDetector detector(ceiling.camera, vision::DefaultTrocarFromCamera(), catalog);
  std::mt19937 rng(20261213);
  constexpr int kPerCode = 14, kAbsent = 30;
  int frames = 0, eligible = 0, right_eligible = 0, wrong = 0, absent_reported = 0;
  std::vector<int> right_per_code(catalog.instruments.size(), 0);
  std::vector<double> insertion_err, tilt_err, roll_err;
  for (int i = 0; i < kPerCode * 21 + kAbsent; ++i) {
    const bool absent = i >= kPerCode * 21;
    const size_t code = static_cast<size_t>(i % 21);
    const vision::CatalogInstrument* ins = absent ? nullptr : &catalog.instruments[code];
    const vision::TrocarFrame frame = ceiling.renderer->Render(testing::RandomDiscFrame(rng, ins));
    const vision::DiscObservation obs = detector.Detect(frame.image);
    ++frames;
    if (absent) {
      absent_reported += obs.present;
      wrong += obs.present;
      continue;
    }
    const bool right = obs.present && obs.colour0 == ins->colour0 && obs.colour1 == ins->colour1;
    if (obs.present && !right) {
      ++wrong;
      std::printf("wrong code: truth %d+%d read %d+%d (rim %.2f)\n", ins->colour0, ins->colour1, obs.colour0, obs.colour1,
                  frame.instrument.rim_visible_fraction);
    }
    if (frame.instrument.rim_visible_fraction < 0.7) continue;
    ++eligible;
    if (!right) {
      std::printf("missed: %d+%d rim %.2f present %d distance %.0f mm\n", ins->colour0, ins->colour1, frame.instrument.rim_visible_fraction, obs.present,
                  frame.instrument.disc_centre_in_camera.norm());
      continue;
    }
    ++right_eligible;
    ++right_per_code[code];
    const auto& truth = frame.instrument;
    insertion_err.push_back(std::abs(obs.insertion_mm - truth.state.insertion_mm));
    tilt_err.push_back(AngleDeg(obs.axis_u_in_trocar, truth.in_trocar.axis_u));
    if (ins->colour0 != ins->colour1 && obs.roll_rad) {
      roll_err.push_back(std::abs(std::remainder(*obs.roll_rad - truth.state.roll_rad, 2 * M_PI)) * 180.0 / M_PI);
    }
  }
  const double id_rate = static_cast<double>(right_eligible) / std::max(1, eligible);
  std::printf("disc: %d frames, %d with >= 70%% rim; right %.2f%%, wrong %d (%.2f%% of all), absent reported %d/%d\n", frames,
              eligible, 100 * id_rate, wrong, 100.0 * wrong / frames, absent_reported, kAbsent);
  std::printf("disc: insertion median %.3f p95 %.3f mm; tilt median %.3f p95 %.3f deg; roll median %.2f p95 %.2f deg (n=%zu)\n",
              testing::Quantile(insertion_err, 0.5), testing::Quantile(insertion_err, 0.95), testing::Quantile(tilt_err, 0.5),
              testing::Quantile(tilt_err, 0.95), testing::Quantile(roll_err, 0.5), testing::Quantile(roll_err, 0.95), roll_err.size());
  CHECK(eligible > 200);
  CHECK(id_rate >= 0.995);
  CHECK(wrong <= 0.001 * frames);
  for (size_t c = 0; c < right_per_code.size(); ++c) CHECK(right_per_code[c] > 0);
  CHECK(testing::Quantile(insertion_err, 0.5) <= 0.5);
  CHECK(testing::Quantile(insertion_err, 0.95) <= 1.5);
  CHECK(testing::Quantile(tilt_err, 0.5) <= 0.2);
  CHECK(testing::Quantile(roll_err, 0.5) <= 2.0);
}

TEST_CASE("disc detector rejects bad frames and options", "[disc]") {
  const auto& ceiling = testing::Ceiling();
  const vision::DiscDetector detector(ceiling.camera, vision::DefaultTrocarFromCamera(), vision::DefaultInstrumentCatalog());
  CHECK_THROWS_AS(detector.Detect(cv::Mat(10, 10, CV_8UC3)), std::invalid_argument);
  vision::DiscDetectorOptions bad;
  bad.min_chroma = 0;
  CHECK_THROWS_AS(vision::DiscDetector(ceiling.camera, vision::DefaultTrocarFromCamera(), vision::DefaultInstrumentCatalog(), bad),
                  std::invalid_argument);
  CHECK_THROWS_AS(vision::DiscDetector(ceiling.camera, vision::DefaultTrocarFromCamera(), vision::InstrumentCatalog{}),
                  std::invalid_argument);
  // A blank grey frame: no instrument is a state.
  CHECK_FALSE(detector.Detect(cv::Mat(480, 640, CV_8UC3, cv::Scalar(128, 128, 128))).present);
}
