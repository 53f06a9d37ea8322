#include "analytics/timeline/cholecystectomy_simulator.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

namespace st::analytics {

const std::vector<std::string>& CholecystectomyPhases() {
  static const std::vector<std::string> kPhases = {"Preparation", "CalotTriangleDissection", "ClippingCutting",
                                                   "GallbladderDissection", "GallbladderPackaging",
                                                   "CleaningCoagulation", "GallbladderRetraction"};
  return kPhases;
}

std::string SimulationOptions::Check() const {
  if (!(fps > 0 && fps <= 120)) return "fps must be in (0, 120]";
  if (!(flicker_probability >= 0 && flicker_probability < 0.5)) return "flicker_probability must be in [0, 0.5)";
  if (!(duration_scale > 0)) return "duration_scale must be positive";
  return "";
}

namespace {

struct Instrument {
  const char* code;
  const char* name;
  const char* type;
};
const Instrument kGrasper{"red+red", "Atraumatic grasper", "grasper"};
const Instrument kHook{"blue+blue", "L-hook", "hook"};
const Instrument kClipper{"green+green", "Clip applier", "clip_applier"};
const Instrument kScissors{"yellow+yellow", "Scissors", "scissors"};
const Instrument kIrrigator{"cyan+cyan", "Suction irrigator", "irrigator"};
const Instrument kBipolar{"magenta+magenta", "Bipolar forceps", "bipolar"};
const Instrument kBag{"red+blue", "Specimen bag", "specimen_bag"};

// How one port is used during one phase: instruments in turn, each bout lasting ~bout_s, the port in
// use for about `busy` of the time.
struct PortUse {
  const char* port;
  std::vector<Instrument> sequence;  // cycled in order
  double busy;
  double bout_s;
  bool ordered_once = false;          // true: the sequence is split over the phase (clip first, then cut)
};

std::vector<PortUse> Script(int phase) {
  switch (phase) {
    case 0: return {{"P1", {kGrasper}, 0.7, 60}, {"P2", {kGrasper}, 0.4, 30}};
    case 1: return {{"P1", {kGrasper}, 0.95, 400}, {"P2", {kHook}, 0.85, 150}};
    case 2: return {{"P1", {kGrasper}, 0.95, 400}, {"P2", {kClipper, kScissors}, 0.85, 90, true}};
    case 3: return {{"P1", {kGrasper}, 0.95, 400}, {"P2", {kHook}, 0.85, 150}};
    case 4: return {{"P1", {kGrasper}, 0.9, 120}, {"P3", {kBag}, 0.9, 200}, {"P2", {kGrasper}, 0.4, 40}};
    case 5: return {{"P1", {kGrasper}, 0.8, 120}, {"P2", {kIrrigator, kBipolar}, 0.8, 45}};
    default: return {{"P3", {kBag}, 0.85, 150}, {"P2", {kGrasper}, 0.6, 60}, {"P1", {kGrasper}, 0.3, 40}};
  }
}

std::int64_t Us(double s) { return static_cast<std::int64_t>(std::llround(s * 1e6)); }

}  // namespace

SimulatedProcedure SimulateCholecystectomy(const ProcedureModel& model, std::uint64_t seed,
                                           const SimulationOptions& options) {
  if (const auto e = options.Check(); !e.empty()) throw std::invalid_argument(e);
  const auto& names = CholecystectomyPhases();
  std::vector<int> model_index;
  for (const auto& n : names) {
    const int k = model.PhaseIndex(n);
    if (k < 0) throw std::invalid_argument("the simulator needs phase '" + n + "' in model '" + model.name + "'");
    model_index.push_back(k);
  }
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  SimulatedProcedure out;
  double t = 0;
  for (int phase = 0; phase < 7; ++phase) {
    const auto& law = model.phases[model_index[phase]].duration;
    const double d = std::clamp(std::exp(law.log_mean + law.log_sd * normal(rng)) * options.duration_scale, 20.0, 10800.0);
    const double t0 = t, t1 = t + d;
    for (int s = static_cast<int>(std::ceil(t0)); s < t1; ++s) out.phase_of_second.push_back(names[phase]);
    for (const auto& use : Script(phase)) {
      const double idle_s = use.bout_s * (1 - use.busy) / use.busy;
      std::exponential_distribution<double> bout(1.0 / use.bout_s), pause(1.0 / std::max(idle_s, 1.0));
      // The first instrument goes in within seconds of the phase start: phase changes are instrument changes.
      double u = t0 + 2.0 + 6.0 * uniform(rng);
      std::size_t turn = 0;
      while (u < t1 - 1.0) {
        const Instrument& ins = use.ordered_once
                                    ? use.sequence[std::min(use.sequence.size() - 1,
                                                            static_cast<std::size_t>((u - t0) / d * use.sequence.size()))]
                                    : use.sequence[turn++ % use.sequence.size()];
        const double v = std::min(u + std::max(5.0, bout(rng)), t1 - 0.5);
        out.intervals.push_back({use.port, ins.code, ins.name, ins.type, Us(u), Us(v)});
        u = v + std::max(2.0, pause(rng));
      }
    }
    t = t1;
  }
  out.end_us = Us(t);
  std::sort(out.intervals.begin(), out.intervals.end(),
            [](const auto& a, const auto& b) { return a.start_us < b.start_us; });
  return out;
}

std::vector<InstrumentSample> RenderSamples(const SimulatedProcedure& proc, std::uint64_t seed,
                                            const SimulationOptions& options) {
  if (const auto e = options.Check(); !e.empty()) throw std::invalid_argument(e);
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::map<std::string, std::vector<const PortInterval*>> by_port;
  for (const auto& i : proc.intervals) by_port[i.port].push_back(&i);
  for (const char* p : {"P1", "P2", "P3"}) by_port[p];
  const auto frame_us = static_cast<std::int64_t>(1e6 / options.fps);
  std::vector<InstrumentSample> out;
  std::map<std::string, std::size_t> cursor;
  std::map<std::string, Eigen::Vector3d> tip;
  for (const auto& [port, list] : by_port) tip[port] = Eigen::Vector3d(100.0 * static_cast<double>(port.back() - '0'), 0, 1500);
  for (std::int64_t t = 0; t <= proc.end_us + 5 * frame_us; t += frame_us) {
    for (auto& [port, list] : by_port) {
      std::size_t& c = cursor[port];
      while (c < list.size() && list[c]->end_us <= t) ++c;
      InstrumentSample s;
      s.t_us = t;
      s.port = port;
      const PortInterval* in = (c < list.size() && list[c]->start_us <= t) ? list[c] : nullptr;
      if (in != nullptr) {
        s.code = in->code;
        s.instrument = in->instrument;
        s.type = in->type;
        s.confidence = 0.9;
        tip[port] += Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) * (10.0 / options.fps);
        s.tip_in_room_mm = tip[port];
      }
      if (uniform(rng) < options.flicker_probability) {
        if (s.present() && uniform(rng) < 0.5) {
          s = InstrumentSample{};  // missed marker
          s.t_us = t;
          s.port = port;
        } else {
          s.code = "green+blue";  // misread as an instrument that is not there
          s.instrument = "Needle holder";
          s.type = "needle_holder";
          s.confidence = 0.6;
        }
      }
      out.push_back(std::move(s));
    }
  }
  return out;
}

}  // namespace st::analytics
