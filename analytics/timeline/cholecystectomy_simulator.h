// Simulated laparoscopic cholecystectomies: phase sequences drawn from a procedure model's duration laws,
// and per-port instrument use from the known instrument-phase associations of the procedure (Cholec80,
// Twinanda et al. 2017): a grasper retracting through the left port almost throughout; the hook
// dissecting in Calot's triangle and the gallbladder bed; clip applier then scissors to clip and cut;
// specimen bag to package and retract; irrigator and bipolar to clean and coagulate. Instrument bouts
// alternate with empty spells, and each frame can flicker (a missed or misread marker) to exercise the
// event hysteresis. Seeded, so every run with one seed is identical.
// Thread-safety: free functions on values.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "analytics/samples/instrument_sample.h"
#include "analytics/timeline/procedure_model.h"

namespace st::analytics {

// The seven Cholec80 phases in their usual order.
const std::vector<std::string>& CholecystectomyPhases();

struct SimulationOptions {
  double fps = 5.0;                    // sample rate per port
  double flicker_probability = 0.02;   // per frame: the marker is missed or read as another code
  double duration_scale = 1.0;         // stretch of every phase duration
  std::string Check() const;
};

struct PortInterval {  // one instrument in one port
  std::string port, code, instrument, type;
  std::int64_t start_us = 0, end_us = 0;
};

struct SimulatedProcedure {
  std::vector<std::string> phase_of_second;  // truth, one per second from 0
  std::vector<PortInterval> intervals;       // sorted by start
  std::int64_t end_us = 0;
};

// Phases come from `model` (its names must be the seven of CholecystectomyPhases()); durations drawn
// from its laws, clipped to [20 s, 3 h]. Throws std::invalid_argument for a model of other phases.
SimulatedProcedure SimulateCholecystectomy(const ProcedureModel& model, std::uint64_t seed,
                                           const SimulationOptions& options = {});

// Frames of every port at options.fps, time-ordered, with flicker; tips follow a slow random walk.
std::vector<InstrumentSample> RenderSamples(const SimulatedProcedure& procedure, std::uint64_t seed,
                                            const SimulationOptions& options = {});

}  // namespace st::analytics
