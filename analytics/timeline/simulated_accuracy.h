// Causal phase accuracy of the live monitor on a simulated cholecystectomy: the samples are fed in time
// order and the phase estimate is read at each whole second from what came before it only, then
// compared with the simulated truth of that second.
// Thread-safety: a free function on values.
#pragma once
#include <cstdint>

#include "analytics/timeline/cholecystectomy_simulator.h"
#include "analytics/timeline/procedure_monitor.h"

namespace st::analytics {

struct PhaseAccuracy {
  long long seconds = 0;
  long long correct = 0;
  double accuracy() const { return seconds > 0 ? static_cast<double>(correct) / static_cast<double>(seconds) : 0.0; }
};

PhaseAccuracy SimulatedPhaseAccuracy(const ProcedureModel& model, std::uint64_t seed,
                                     const SimulationOptions& simulation = {}, const MonitorOptions& monitor = {});

}  // namespace st::analytics
