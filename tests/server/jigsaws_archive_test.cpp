// The metrics and skill cohorts on the real JIGSAWS archive (../shared/data/jigsaws.tar.xz), unpacked into
// a temporary folder. Skips when the shared data is absent. The full per-task figures come from
// `smart-trocar eval jigsaws`; this test checks the archive's import and the findings that hold on it.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <unistd.h>

#include "analytics/scoring/cohort.h"
#include "analytics/stats/summary.h"
#include "server/io/jigsaws.h"
#include "server/io/labelled_trials.h"
#include "support.h"

namespace st::server {
namespace {

namespace fs = std::filesystem;

struct UnpackedJigsaws {
  fs::path root;
  UnpackedJigsaws() {
    root = fs::temp_directory_path() / ("st_jigsaws_test_" + std::to_string(::getpid()));
    fs::create_directories(root);
    const std::string cmd = "tar -xJf '" + (testing::shared_data() / "jigsaws.tar.xz").string() + "' -C '" + root.string() + "'";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("cannot unpack " + cmd);
    root /= "jigsaws";
  }
  ~UnpackedJigsaws() { fs::remove_all(root.parent_path()); }
};

double LevelMean(const std::vector<analytics::LabelledTrial>& trials, int level, const std::string& metric) {
  std::vector<double> v;
  for (const auto& t : trials)
    if (t.level == level)
      for (const auto& m : t.metrics)
        if (m.name == metric) v.push_back(m.value);
  return analytics::Mean(v);
}

TEST_CASE("JIGSAWS: 52 trials import, novices take longer than experts, and a cohort scores held-out supertrials", "[jigsaws][data]") {
  ST_SKIP_WITHOUT(testing::shared_data() / "jigsaws.tar.xz");
  const UnpackedJigsaws data;
  int files = 0;
  for (const auto& e : fs::directory_iterator(data.root / "kinematics")) {
    (void)e;
    ++files;
  }
  CHECK(files == 52);
  // One file in detail: two arms, 30 Hz, tips within the da Vinci's reach in millimetres.
  const auto tracks = ReadJigsawsKinematics(data.root / "kinematics" / "Needle_Passing_D002.txt");
  REQUIRE(tracks.size() == 2);
  CHECK(tracks[0].t_us[30] == 1'000'000);
  for (const auto& t : tracks)
    for (const auto& p : t.tip_mm) CHECK(p.norm() < 500);

  for (const std::string task : {"Suturing", "Knot_Tying", "Needle_Passing"}) {
    INFO(task);
    const auto set = LoadLabelledTrials(data.root / "meta" / ("meta_file_" + task + ".txt"), data.root / "kinematics", task);
    CHECK(set.trials.size() >= 10);
    CHECK(LevelMean(set.trials, 0, "completion_time_s") > LevelMean(set.trials, 2, "completion_time_s"));
    if (task != "Needle_Passing")  // the archive keeps only files under 4 MiB: its novice needle passes are the short ones
      CHECK(LevelMean(set.trials, 0, "path_length_mm") > LevelMean(set.trials, 2, "path_length_mm"));
    if (task != "Needle_Passing") continue;
    // Leave-one-supertrial-out on the smallest task: train on supertrials != k, score supertrial k.
    int correct = 0, total = 0;
    for (int k = 1; k <= 3; ++k) {
      std::vector<analytics::LabelledTrial> train, test;
      for (const auto& t : set.trials) (t.group == k ? test : train).push_back(t);
      const auto cohort = analytics::BuildCohort(task, train);
      for (const auto& t : test) correct += analytics::ScoreTrial(cohort, t.metrics).level == analytics::kSkillLevels[static_cast<std::size_t>(t.level)], ++total;
    }
    CHECK(static_cast<double>(correct) / total >= 0.9);
  }
}

}  // namespace
}  // namespace st::server
