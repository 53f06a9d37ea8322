// Small procedure models and sample builders shared by the timeline tests.
#pragma once
#include <cmath>
#include <string>

#include "analytics/samples/instrument_sample.h"
#include "analytics/timeline/procedure_model.h"

namespace st::testing {

// Three phases of known laws: "open" (grasper, ~120 s), "dissect" (grasper + hook, ~600 s),
// "close" (grasper + specimen bag, ~180 s).
inline analytics::ProcedureModel ThreePhaseModel() {
  analytics::ProcedureModel m;
  m.name = "three_phase";
  auto phase = [](const char* name, double median_s, double log_sd, std::map<std::string, double> sig) {
    analytics::PhaseModel p;
    p.name = name;
    p.duration = {std::log(median_s), log_sd};
    p.signature = std::move(sig);
    return p;
  };
  m.phases = {phase("open", 120, 0.3, {{"grasper", 0.9}, {"hook", 0.05}, {"specimen_bag", 0.02}}),
              phase("dissect", 600, 0.3, {{"grasper", 0.9}, {"hook", 0.9}, {"specimen_bag", 0.02}}),
              phase("close", 180, 0.3, {{"grasper", 0.9}, {"hook", 0.05}, {"specimen_bag", 0.9}})};
  m.total = {std::log(900.0), 0.25};
  m.mean_total_s = 930;
  return m;
}

inline analytics::InstrumentSample Sample(double t_s, const std::string& port, const std::string& code,
                                          const std::string& type = "grasper", double confidence = 0.9) {
  analytics::InstrumentSample s;
  s.t_us = static_cast<std::int64_t>(std::llround(t_s * 1e6));
  s.port = port;
  s.code = code;
  s.instrument = code.empty() ? "" : type + " " + code;
  s.type = code.empty() ? "" : type;
  s.confidence = code.empty() ? 0.0 : confidence;
  return s;
}

inline analytics::InstrumentSample TipSample(double t_s, const std::string& port, const std::string& type,
                                             const Eigen::Vector3d& tip_mm) {
  auto s = Sample(t_s, port, "red+blue", type);
  s.tip_in_room_mm = tip_mm;
  return s;
}

}  // namespace st::testing
