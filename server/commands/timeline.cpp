// smart-trocar timeline --tools tools.csv [--procedure MODEL] [--catalog instruments.json] [--safety rules.json]
//                       --out events.json
// Runs a recorded session's tool CSV through the live ProcedureMonitor (the same code the service runs
// during a session) and writes its timeline: events, alerts, the phase segments it recognised and the
// predictions it made, every minute and at every event.
#include <algorithm>
#include <cctype>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analytics/timeline/procedure_monitor.h"
#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "server/io/procedure_model_io.h"
#include "server/io/tool_csv.h"

namespace {

using nlohmann::json;
namespace an = st::analytics;

// Instrument type from a catalog name when the tool CSV carries no type: the words surgeons use.
std::string TypeFromName(std::string name) {
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
  static const std::vector<std::pair<const char*, const char*>> kWords = {
      {"clip", "clip_applier"}, {"grasp", "grasper"},   {"forceps", "grasper"},   {"hook", "hook"},
      {"sciss", "scissors"},    {"irrig", "irrigator"}, {"suction", "irrigator"}, {"bipolar", "bipolar"},
      {"bag", "specimen_bag"},  {"retract", "retractor"}, {"needle", "needle_holder"}, {"scope", "laparoscope"}};
  if (name.empty()) return "";
  for (const auto& [word, type] : kWords)
    if (name.find(word) != std::string::npos) return type;
  return "other";
}

// Code ("red+blue", colours sorted as DESIGN.md says) -> (name, type) from an instruments.json catalog.
std::map<std::string, std::pair<std::string, std::string>> ReadCatalog(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open catalog " + path);
  json j;
  try {
    in >> j;
  } catch (const json::exception& e) {
    throw std::invalid_argument(path + ": not valid JSON: " + e.what());
  }
  if (!j.contains("instruments") || !j["instruments"].is_array()) throw std::invalid_argument(path + ": no instruments array");
  static const std::vector<std::string> kPalette = {"red", "green", "blue", "yellow", "cyan", "magenta"};
  std::map<std::string, std::pair<std::string, std::string>> out;
  for (std::size_t i = 0; i < j["instruments"].size(); ++i) {
    const json& e = j["instruments"][i];
    const std::string where = path + ": instruments[" + std::to_string(i) + "]";
    if (!e.contains("code") || !e["code"].is_array() || e["code"].size() != 2 || !e["code"][0].is_string() ||
        !e["code"][1].is_string())
      throw std::invalid_argument(where + ".code must be two colour names");
    std::string a = e["code"][0], b = e["code"][1];
    const auto ia = std::find(kPalette.begin(), kPalette.end(), a), ib = std::find(kPalette.begin(), kPalette.end(), b);
    if (ia == kPalette.end() || ib == kPalette.end()) throw std::invalid_argument(where + ".code has an unknown colour");
    if (ib < ia) std::swap(a, b);
    const std::string name = e.value("name", std::string());
    std::string type = e.value("type", std::string());
    if (type.empty()) type = TypeFromName(name);
    out[a + "+" + b] = {name, type};
  }
  return out;
}

int Timeline(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar timeline --tools tools.csv [--procedure MODEL] [--catalog instruments.json] [--safety rules.json] --out events.json",
                     "Builds the procedure timeline (events, phases, predicted end, anomalies, safety alerts) of a tool CSV.");
  args.option("tools", "FILE", "tool CSV (DESIGN.md format)", std::nullopt, true)
      .option("procedure", "MODEL", "procedure model JSON (default: the embedded laparoscopic cholecystectomy)")
      .option("catalog", "FILE", "instrument catalog giving each code its name and type")
      .option("safety", "FILE", "safety rules JSON: no-fly zones, idle and speed limits (default limits, no zones)")
      .option("out", "FILE", "events JSON to write", std::nullopt, true);
  args.parse(argv);
  const an::ProcedureModel model = args.has("procedure") ? st::server::ReadProcedureModel(args.get("procedure"))
                                                         : st::server::DefaultCholecystectomyModel();
  std::map<std::string, std::pair<std::string, std::string>> catalog;
  if (args.has("catalog")) catalog = ReadCatalog(args.get("catalog"));
  auto rows = st::server::ReadToolCsv(std::filesystem::path(args.get("tools")));
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.sample.t_us < b.sample.t_us; });

  an::MonitorOptions options;
  if (args.has("safety")) options.safety = st::server::ReadSafetyRules(args.get("safety"));
  an::ProcedureMonitor monitor(model, options);
  json events = json::array(), alerts = json::array(), predictions = json::array(), phases = json::array();
  std::string current_phase;
  double phase_start_s = 0;
  auto take = [&](const an::MonitorUpdate& u) {
    for (const auto& e : u.events) events.push_back(st::server::EventToJson(e));
    for (const auto& a : u.alerts) alerts.push_back(st::server::AlertToJson(a));
    if (u.prediction) {
      predictions.push_back(st::server::PredictionToJson(*u.prediction));
      if (u.prediction->phase_name != current_phase) {
        if (!current_phase.empty()) phases.push_back({{"phase", current_phase}, {"start_t_s", phase_start_s}, {"end_t_s", u.prediction->t_us / 1e6}});
        current_phase = u.prediction->phase_name;
        phase_start_s = u.prediction->t_us / 1e6;
      }
    }
  };
  std::int64_t last_us = 0;
  for (auto& row : rows) {
    auto& s = row.sample;
    if (s.present()) {
      const auto it = catalog.find(s.code);
      if (it != catalog.end()) {
        if (s.instrument.empty()) s.instrument = it->second.first;
        if (s.type.empty()) s.type = it->second.second;
      }
      if (s.type.empty()) s.type = TypeFromName(s.instrument);
    }
    take(monitor.Push(s));
    last_us = std::max(last_us, s.t_us);
  }
  take(monitor.Finish(last_us));
  if (!current_phase.empty()) phases.push_back({{"phase", current_phase}, {"start_t_s", phase_start_s}, {"end_t_s", last_us / 1e6}});
  json out = {{"procedure", model.name}, {"samples", rows.size()}, {"events", events}, {"alerts", alerts},
              {"phases", phases}, {"predictions", predictions}};
  std::ofstream f(args.get("out"));
  if (!f) throw std::invalid_argument("cannot write " + args.get("out"));
  f << out.dump(2) << "\n";
  std::cerr << "smart-trocar timeline: " << events.size() << " events, " << alerts.size() << " alerts, "
            << predictions.size() << " predictions -> " << args.get("out") << "\n";
  return 0;
}

const st::cli::RegisterCommand kTimeline("", "timeline", "procedure timeline, phases, predicted end and alerts of a tool CSV",
                                         Timeline);

}  // namespace
