// Session reports (issue 10) from a training session created through the service on a loopback port:
// the simulated peg transfer of training_trajectory.h streamed by the device, scored against a cohort,
// then read back as JSON, CSV, HTML and PDF from the API and from `smart-trocar report`.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "analytics/metrics/session_metrics.h"
#include "server/analysis/engine_analyzer.h"
#include "server/io/metrics_json.h"
#include "server/report/report_csv.h"
#include "tests/server/openapi_check.h"
#include "tests/server/report/training_trajectory.h"
#include "tests/server/run_cli.h"
#include "tests/server/service_fixture.h"

namespace fs = std::filesystem;
using st::testing::TestService;

namespace {

std::unique_ptr<st::server::analysis::SessionAnalyzer> AnalyzerWithPegCohort() {
  // Five experts and five novices whose pace, pauses, tremor and overshoot vary within their level.
  std::vector<st::analytics::LabelledTrial> trials;
  for (unsigned k = 0; k < 5; ++k) {
    auto expert = st::testing::ExpertPegTransfer();
    expert.stroke_s *= 0.85 + 0.08 * k, expert.pause_s *= 0.7 + 0.15 * k, expert.tremor_mm *= 0.6 + 0.2 * k;
    auto novice = st::testing::NovicePegTransfer();
    novice.stroke_s *= 0.85 + 0.08 * k, novice.pause_s *= 0.7 + 0.15 * k, novice.tremor_mm *= 0.6 + 0.2 * k;
    novice.overshoot *= 0.6 + 0.2 * k;
    trials.push_back({"E" + std::to_string(k), 2, -1,
                      st::analytics::ComputeSessionMetrics(st::testing::PegTransferSamples(expert, 100 + k)).summary});
    trials.push_back({"N" + std::to_string(k), 0, -1,
                      st::analytics::ComputeSessionMetrics(st::testing::PegTransferSamples(novice, 200 + k)).summary});
  }
  st::server::analysis::EngineAnalyzerOptions options;
  options.cohorts["peg_transfer"] = st::analytics::BuildCohort("peg_transfer", trials);
  return std::make_unique<st::server::analysis::EngineSessionAnalyzer>(options);
}

st::server::api::ServiceParts Parts() {
  st::server::api::ServiceParts parts;
  parts.analyzer = AnalyzerWithPegCohort();
  return parts;
}

struct Download {
  int status = 0;
  std::string body, content_type, disposition;
};

Download Get(const TestService& t, const std::string& path, const std::string& role = "instructor") {
  auto c = t.client();
  auto r = c.Get(path.c_str(), {{"Authorization", "Bearer " + t.tokens.at(role)}});
  Download d;
  if (!r) return d;
  d.status = r->status;
  d.body = r->body;
  d.content_type = r->get_header_value("Content-Type");
  d.disposition = r->get_header_value("Content-Disposition");
  return d;
}

// A stopped training session of the test trainee: an intermediate-like peg transfer, 1 s batches per port.
std::int64_t RecordTraining(TestService& t, const st::testing::PegTransferSkill& skill, unsigned seed) {
  const auto room = t.post("/api/v1/rooms", {{"name", "Skills lab " + std::to_string(seed)}});
  REQUIRE(room.status == 201);
  const std::int64_t room_id = room.body["id"];
  for (const char* port : {"P1", "P2"}) t.store().create_port(room_id, port, "{}");
  st::server::store::Instrument grasper{0, "red+blue", "Maryland grasper", "grasper", 20, 360, 5};
  st::server::store::Instrument needle{0, "green+green", "Needle holder", "needle_holder", 20, 360, 5};
  t.store().upsert_instrument(grasper);
  t.store().upsert_instrument(needle);
  const auto session = t.post("/api/v1/sessions", {{"kind", "training"}, {"room", room_id}, {"task", "peg_transfer"},
                                                   {"trainee", t.trainee_id}}, "instructor");
  REQUIRE(session.status == 201);
  const std::int64_t id = session.body["id"];
  const std::string base = "/api/v1/sessions/" + std::to_string(id);
  REQUIRE(t.post(base + "/start", nlohmann::json::object(), "instructor").status == 200);
  const auto samples = st::testing::PegTransferSamples(skill, seed);
  const double end_s = samples.back().t_us * 1e-6;
  std::int64_t seq = 0;
  for (double from = 0; from <= end_s; from += 1.0, ++seq)
    for (const char* port : {"P1", "P2"}) {
      const auto ack = t.post(base + "/samples", st::testing::BatchOf(samples, port, seq, from, from + 1.0), "device");
      REQUIRE(ack.status == 200);
    }
  REQUIRE(t.post(base + "/stop", nlohmann::json::object(), "instructor").status == 200);
  REQUIRE(t.store().count_samples(id) == static_cast<std::int64_t>(samples.size()));
  return id;
}

st::testing::PegTransferSkill Intermediate() { return {1.6, 0.55, 0.25, 0.1, 6}; }

int CountPdfPages(const std::string& pdf) {
  // Cairo writes each page as an uncompressed "/Type /Page" dictionary ("/Type /Pages" is the tree).
  int pages = 0;
  for (std::size_t at = pdf.find("/Type /Page"); at != std::string::npos; at = pdf.find("/Type /Page", at + 1))
    pages += pdf.compare(at, 12, "/Type /Pages") != 0;
  return pages;
}

// Runs a shell command line, capturing stdout and stderr.
st::testing::Run RunCommand(const std::string& command) {
  st::testing::Run run;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return run;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) run.out += buffer;
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

bool HaveTool(const std::string& name) { return std::system(("command -v " + name + " >/dev/null 2>&1").c_str()) == 0; }

fs::path ArtifactDir(const std::string& name) {
  const fs::path dir = st::testing::binary_dir() / "test-artifacts" / "report" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void Save(const fs::path& file, const std::string& bytes) { std::ofstream(file, std::ios::binary) << bytes; }

std::string ReadAll(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("report json: the stored results as the route answered them before, matching the spec", "[server][report]") {
  TestService t({}, Parts());
  const auto id = RecordTraining(t, Intermediate(), 7);
  const std::string path = "/api/v1/sessions/" + std::to_string(id) + "/report";
  const auto r = t.get(path + "?format=json", "instructor");
  REQUIRE(r.status == 200);
  CHECK(r.content_type.rfind("application/json", 0) == 0);
  CHECK(st::testing::ValidateResponse("GET", path, 200, r.body) == "");
  CHECK(r.body["session"]["id"] == id);
  CHECK(r.body["timeline"]["live"] == false);
  CHECK(r.body["score"]["method"] == "cohort");
  // The report's metrics are the stored metrics of GET .../metrics.
  const auto metrics = t.get("/api/v1/sessions/" + std::to_string(id) + "/metrics", "instructor");
  CHECK(r.body["metrics"] == metrics.body["metrics"]);
  CHECK(t.get(path, "instructor").body == r.body);  // json is the default format
}

TEST_CASE("report csv: the samples re-imported by the tool CSV reader give the stored metrics", "[server][report]") {
  TestService t({}, Parts());
  const auto id = RecordTraining(t, Intermediate(), 8);
  const auto d = Get(t, "/api/v1/sessions/" + std::to_string(id) + "/report?format=csv");
  REQUIRE(d.status == 200);
  CHECK(d.content_type.rfind("text/csv", 0) == 0);
  CHECK(d.disposition == "attachment; filename=\"session-" + std::to_string(id) + "-report.csv\"");
  Save(ArtifactDir("csv") / "report.csv", d.body);
  for (const char* section : {"[session]\n", "[samples]\n", "[metrics]\n", "[score]\n", "[phases]\n", "[events]\n", "[alerts]\n"})
    CHECK(d.body.find(section) != std::string::npos);

  std::istringstream in(d.body);
  const auto rows = st::server::report::ReadReportCsvSamples(in, "report.csv");
  REQUIRE(static_cast<std::int64_t>(rows.size()) == t.store().count_samples(id));
  std::vector<st::analytics::InstrumentSample> samples;
  for (const auto& row : rows) samples.push_back(row.sample);
  const auto again = st::server::ToJson(st::analytics::ComputeSessionMetrics(samples));
  const auto stored = t.get("/api/v1/sessions/" + std::to_string(id) + "/metrics", "instructor").body["metrics"]["engine"];
  REQUIRE(stored["summary"].size() >= 15);
  CHECK(again["summary"].size() == stored["summary"].size());
  // The samples are written in shortest round-trip form and t_s in whole microseconds, so the only
  // difference float formatting may leave is none: 1e-9 relative is rounding noise of the sums.
  for (const auto& [name, value] : stored["summary"].items()) {
    INFO(name);
    REQUIRE(again["summary"].contains(name));
    CHECK(again["summary"][name].get<double>() == Approx(value.get<double>()).epsilon(1e-9).margin(1e-12));
  }
  // The metric table carries the same summary values.
  CHECK(d.body.find("\nsession,path_length_mm,") != std::string::npos);
  // Bad input: a file without a [samples] section is refused with a clear message.
  std::istringstream bad("[metrics]\nscope,name,value,unit\n");
  CHECK_THROWS_WITH(st::server::report::ReadReportCsvSamples(bad, "x.csv"), Catch::Contains("no [samples] section"));
}

TEST_CASE("report html: a printable self-contained page without scripts or outside resources", "[server][report]") {
  TestService t({}, Parts());
  const auto id = RecordTraining(t, Intermediate(), 9);
  const auto d = Get(t, "/api/v1/sessions/" + std::to_string(id) + "/report?format=html", "trainee");
  REQUIRE(d.status == 200);
  CHECK(d.content_type.rfind("text/html", 0) == 0);
  CHECK(d.disposition.rfind("attachment;", 0) == 0);
  Save(ArtifactDir("html") / "report.html", d.body);
  CHECK(d.body.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(d.body.find("<script") == std::string::npos);
  CHECK(d.body.find("http://") == std::string::npos);
  CHECK(d.body.find("https://") == std::string::npos);
  CHECK(d.body.find("@media print") != std::string::npos);
  CHECK(d.body.find("Test Trainee") != std::string::npos);
  CHECK(d.body.find("What to practise") != std::string::npos);
  CHECK(d.body.find("economy of motion") != std::string::npos);
  // Both hands compared, named from the instrument catalog.
  CHECK(d.body.find("<h2>Per instrument</h2>") != std::string::npos);
  CHECK(d.body.find("P1 Maryland grasper (red+blue)") != std::string::npos);
  CHECK(d.body.find("P2 Needle holder (green+green)") != std::string::npos);
  std::size_t plots = 0;
  for (auto at = d.body.find("src=\"data:image/svg+xml;base64,"); at != std::string::npos;
       at = d.body.find("src=\"data:image/svg+xml;base64,", at + 1))
    ++plots;
  CHECK(plots == 2);
}

TEST_CASE("report pdf: valid A4 pages that poppler renders to PNG", "[server][report]") {
  TestService t({}, Parts());
  // Close to the cohort's experts, so that the score card has something to say either way.
  const auto id = RecordTraining(t, {1.2, 0.3, 0.11, 0.0, 6}, 10);
  const auto d = Get(t, "/api/v1/sessions/" + std::to_string(id) + "/report?format=pdf");
  REQUIRE(d.status == 200);
  CHECK(d.content_type == "application/pdf");
  CHECK(d.disposition == "attachment; filename=\"session-" + std::to_string(id) + "-report.pdf\"");
  REQUIRE(d.body.rfind("%PDF-", 0) == 0);
  CHECK(d.body.find("%%EOF") != std::string::npos);
  CHECK(d.body.find("/MediaBox [ 0 0 595.276 841.89 ]") != std::string::npos);  // A4 in points
  // Page 1 title, score card and metrics; page 2 the plots, then phases, events and alerts.
  const int pages = CountPdfPages(d.body);
  CHECK(pages >= 2);

  // Many events make the events table run over more pages, with its header repeated.
  std::vector<st::server::store::Event> events;
  for (int i = 0; i < 150; ++i) events.push_back({0, id, i * 100000, "P1", "regrasp", "red+blue", "{\"n\": 1}"});
  t.store().add_events(events);
  const auto longer = Get(t, "/api/v1/sessions/" + std::to_string(id) + "/report?format=pdf");
  REQUIRE(longer.status == 200);
  const int longer_pages = CountPdfPages(longer.body);
  CHECK(longer_pages >= pages + 2);  // 150 rows of 12 pt are more than two pages of 730 pt

  const fs::path dir = ArtifactDir("pdf");
  Save(dir / "report.pdf", d.body);
  if (HaveTool("pdfinfo")) {
    const auto info = RunCommand("pdfinfo " + (dir / "report.pdf").string());
    const auto at = info.out.find("Pages:");
    REQUIRE(at != std::string::npos);
    CHECK(std::stoi(info.out.substr(at + 6)) == pages);
    CHECK(info.out.find("A4") != std::string::npos);
  }
  if (!HaveTool("pdftoppm")) {
    WARN("skipped the PNG conversion: pdftoppm is absent (Debian poppler-utils)");
    return;
  }
  const auto conv = RunCommand("pdftoppm -png -r 60 " + (dir / "report.pdf").string() + " " + (dir / "page").string());
  INFO(conv.out);
  REQUIRE(conv.exit_code == 0);
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".png") {
      ++pngs;
      CHECK(fs::file_size(e.path()) > 5000);  // a drawn page, not a blank one
      CHECK(ReadAll(e.path()).rfind("\x89PNG", 0) == 0);
    }
  CHECK(pngs == pages);
}

TEST_CASE("report route: roles as for every session read, unknown formats and sessions refused", "[server][report]") {
  TestService t({}, Parts());
  const auto id = RecordTraining(t, Intermediate(), 11);
  const std::string path = "/api/v1/sessions/" + std::to_string(id) + "/report";
  for (const char* role : {"admin", "coordinator", "instructor", "trainee"}) CHECK(Get(t, path + "?format=csv", role).status == 200);
  CHECK(Get(t, path + "?format=pdf", "device").status == 403);
  // Another trainee's session is not the trainee's to read, in any format.
  const auto other = t.post("/api/v1/sessions", {{"kind", "training"}, {"room", 1}, {"task", "peg_transfer"},
                                                 {"trainee", t.other_trainee_id}}, "instructor");
  REQUIRE(other.status == 201);
  for (const char* format : {"json", "csv", "html", "pdf"})
    CHECK(Get(t, "/api/v1/sessions/" + std::to_string(other.body["id"].get<long long>()) + "/report?format=" + format, "trainee")
              .status == 403);
  const auto bad = t.get(path + "?format=docx", "instructor");
  CHECK(bad.status == 400);
  CHECK(bad.body["error"]["field"] == "format");
  CHECK(t.get("/api/v1/sessions/99999/report?format=pdf", "instructor").status == 404);
  // A session that has not run yet still has a report: its title, no score, no metrics.
  const auto fresh = Get(t, "/api/v1/sessions/" + std::to_string(other.body["id"].get<long long>()) + "/report?format=pdf");
  CHECK(fresh.status == 200);
  CHECK(fresh.body.rfind("%PDF-", 0) == 0);
  const auto fresh_json = t.get("/api/v1/sessions/" + std::to_string(other.body["id"].get<long long>()) + "/report");
  CHECK(st::testing::ValidateResponse("GET", path, 200, fresh_json.body) == "");
  CHECK(fresh_json.body["metrics"].is_null());
}

TEST_CASE("smart-trocar report writes each format from the database without modifying it", "[server][report][cli]") {
  TestService t({}, Parts());
  const auto id = RecordTraining(t, Intermediate(), 12);
  const auto api_json = t.get("/api/v1/sessions/" + std::to_string(id) + "/report", "admin").body;
  t.service().shutdown();
  const fs::path db = t.dir() / "test.db";
  const std::string before = ReadAll(db);
  const auto listing = [&] {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(t.dir())) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  };
  const auto files_before = listing();
  const fs::path out = t.dir() / "out";
  fs::create_directories(out);
  for (const char* format : {"json", "csv", "html", "pdf"}) {
    const fs::path file = out / (std::string("report.") + format);
    const auto run = st::testing::RunCli("report --db " + db.string() + " --session " + std::to_string(id) + " --format " +
                                         format + " --out " + file.string());
    INFO(run.out);
    REQUIRE(run.exit_code == 0);
    CHECK(fs::file_size(file) > 1000);
  }
  CHECK(ReadAll(out / "report.pdf").rfind("%PDF-", 0) == 0);
  // The command's JSON is the route's, but for the time it was generated at (not part of the JSON).
  const auto cli_json = nlohmann::json::parse(ReadAll(out / "report.json"));
  CHECK(cli_json == api_json);
  // Nothing left behind: no temporary output file, the database byte-identical, no new file beside it.
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(out)) ++entries;
  CHECK(entries == 4);
  CHECK(ReadAll(db) == before);
  std::vector<std::string> files_after = listing();
  files_after.erase(std::remove(files_after.begin(), files_after.end(), "out"), files_after.end());
  std::vector<std::string> expected = files_before;
  CHECK(files_after == expected);

  const std::string common = "report --db " + db.string() + " --out " + (out / "x.pdf").string();
  auto run = st::testing::RunCli(common + " --session 4242 --format pdf");
  CHECK(run.exit_code != 0);
  CHECK_THAT(run.out, Catch::Contains("no session 4242"));
  run = st::testing::RunCli(common + " --session 1 --format docx");
  CHECK(run.exit_code != 0);
  CHECK_THAT(run.out, Catch::Contains("--format must be json, csv, html or pdf"));
  run = st::testing::RunCli("report --db " + db.string() + " --session " + std::to_string(id) +
                            " --format pdf --out /nonexistent-folder/x.pdf");
  CHECK(run.exit_code != 0);
  CHECK_THAT(run.out, Catch::Contains("does not exist"));
  run = st::testing::RunCli("report --db " + (t.dir() / "missing.db").string() + " --session 1 --format pdf --out " +
                            (out / "y.pdf").string());
  CHECK(run.exit_code != 0);
  CHECK_THAT(run.out, Catch::Contains("no such database file"));
  CHECK(!fs::exists(out / "x.pdf"));
  CHECK(ReadAll(db) == before);
}

TEST_CASE("report of a procedure: its phases, events and alerts in every format", "[server][report]") {
  TestService t;
  const auto room = t.post("/api/v1/rooms", {{"name", "OR 3"}});
  const auto type = t.post("/api/v1/procedure-types", {{"name", "cholecystectomy"}, {"expected_duration_s", 3600}});
  const auto session = t.post("/api/v1/sessions", {{"kind", "procedure"}, {"room", room.body["id"]}, {"procedure_type", type.body["id"]}},
                              "coordinator");
  REQUIRE(session.status == 201);
  const std::int64_t id = session.body["id"];
  const std::string base = "/api/v1/sessions/" + std::to_string(id);
  REQUIRE(t.post(base + "/start", nlohmann::json::object(), "coordinator").status == 200);
  for (int s = 0; s < 12; ++s)
    for (const std::string port : {"P1", "P2"})
      REQUIRE(t.post(base + "/samples", st::testing::SyntheticBatch(port, s, s, 30, port == "P1" ? "red+blue" : "green+green"), "device")
                  .status == 200);
  // While running, the JSON report is the live one, with the live analysis' status.
  const auto live = t.get(base + "/report", "coordinator");
  REQUIRE(live.status == 200);
  CHECK(live.body["timeline"]["live"] == true);
  CHECK(live.body["timeline"]["status"]["in_procedure"] == true);
  REQUIRE(t.post(base + "/stop", nlohmann::json::object(), "coordinator").status == 200);
  t.store().add_alerts({{0, id, 5000000, "P1", "tip_speed", 812.5, "{\"limit_mm_s\": 500}"}});

  const auto csv = Get(t, base + "/report?format=csv", "coordinator");
  REQUIRE(csv.status == 200);
  const auto phases_at = csv.body.find("[phases]\nphase,from_s,to_s\n");
  REQUIRE(phases_at != std::string::npos);
  CHECK(csv.body.compare(phases_at + 26, 1, "[") != 0);  // at least one phase row before the next section
  CHECK(csv.body.find("\n5.000000,P1,tip_speed,812.5,") != std::string::npos);
  const auto html = Get(t, base + "/report?format=html", "coordinator");
  REQUIRE(html.status == 200);
  CHECK(html.body.find("<h2>Phases</h2>") != std::string::npos);
  CHECK(html.body.find("ALERT tip_speed = 812") != std::string::npos);
  CHECK(html.body.find("Procedure") != std::string::npos);
  const auto pdf = Get(t, base + "/report?format=pdf", "coordinator");
  REQUIRE(pdf.status == 200);
  CHECK(pdf.body.rfind("%PDF-", 0) == 0);
  CHECK(CountPdfPages(pdf.body) >= 2);
  Save(ArtifactDir("procedure") / "report.pdf", pdf.body);
}
