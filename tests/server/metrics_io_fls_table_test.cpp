// The FLS reference table: the published file reads into five tasks with their rules; bad rows name the line.
#include <catch2/catch.hpp>
#include <sstream>

#include "server/io/fls_table.h"
#include "support.h"

namespace st::server {
namespace {

const std::string kHeader =
    "task,proficiency_time_s,proficiency_accuracy_criterion,proficiency_repetitions,mean_time_all_pgy5_s,"
    "sd_time_all_pgy5_s,mean_time_pass_group_s,self_study_goal_s,max_time_limit_s\n";

TEST_CASE("the shared FLS table gives the five tasks with their proficiency rules", "[metrics_io][data]") {
  ST_SKIP_WITHOUT(testing::shared_data() / "fls" / "fls_reference_values.csv");
  const auto tasks = ReadFlsTable(testing::shared_data() / "fls" / "fls_reference_values.csv");
  REQUIRE(tasks.size() == 5);
  CHECK(tasks[0].name == "peg_transfer");
  CHECK(tasks[0].proficiency_time_s == 48);
  CHECK(tasks[0].rule.nonconsecutive == 10);
  CHECK(*tasks[0].max_time_s == 300);
  CHECK(tasks[1].name == "pattern_cut");
  CHECK(tasks[1].rule.consecutive == 2);
  CHECK(tasks[1].rule.nonconsecutive == 0);
  CHECK_FALSE(tasks[1].max_time_s);
  CHECK(tasks[4].rule.nonconsecutive == 10);
}

TEST_CASE("bad FLS table rows name the line and column", "[metrics_io]") {
  std::istringstream empty("");
  CHECK_THROWS_WITH(ReadFlsTable(empty, "fls.csv"), Catch::Contains("empty"));
  std::istringstream rule(kHeader + "peg_transfer,48,x,often,84,31,80,53,300\n");
  CHECK_THROWS_WITH(ReadFlsTable(rule, "fls.csv"), Catch::Contains("fls.csv:2:") && Catch::Contains("proficiency_repetitions"));
  std::istringstream number(kHeader + "peg_transfer,fast,x,2 consecutive,84,31,80,53,300\n");
  CHECK_THROWS_WITH(ReadFlsTable(number, "fls.csv"), Catch::Contains("fls.csv:2:") && Catch::Contains("proficiency_time_s"));
  std::istringstream columns(kHeader + "peg_transfer,48,x\n");
  CHECK_THROWS_WITH(ReadFlsTable(columns, "fls.csv"), Catch::Contains("fls.csv:2:") && Catch::Contains("columns"));
}

}  // namespace
}  // namespace st::server
