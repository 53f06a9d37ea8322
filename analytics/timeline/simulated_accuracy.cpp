#include "analytics/timeline/simulated_accuracy.h"

namespace st::analytics {

PhaseAccuracy SimulatedPhaseAccuracy(const ProcedureModel& model, std::uint64_t seed, const SimulationOptions& simulation,
                                     const MonitorOptions& monitor_options) {
  const SimulatedProcedure proc = SimulateCholecystectomy(model, seed, simulation);
  const std::vector<InstrumentSample> samples = RenderSamples(proc, seed, simulation);
  ProcedureMonitor monitor(model, monitor_options);
  PhaseAccuracy out;
  std::size_t second = 0;
  for (const auto& s : samples) {
    while (second < proc.phase_of_second.size() && s.t_us >= static_cast<std::int64_t>(second) * 1000000) {
      const PhaseEstimate est = monitor.phase();
      out.correct += est.phase >= 0 && model.phases[est.phase].name == proc.phase_of_second[second];
      ++out.seconds;
      ++second;
    }
    monitor.Push(s);
  }
  return out;
}

}  // namespace st::analytics
