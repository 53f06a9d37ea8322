#include "server/demo/port_script.h"

#include "server/demo/demo_world.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace st::server::demo {

namespace {

vision::InstrumentState StateOf(const vision::CatalogInstrument& i) {
  vision::InstrumentState s;
  s.present = true;
  s.colour0 = i.colour0;
  s.colour1 = i.colour1;
  s.marker_radius_mm = i.marker_radius_mm;
  s.marker_to_tip_mm = i.marker_to_tip_mm;
  s.shaft_diameter_mm = i.shaft_diameter_mm;
  return s;
}

// The disc must stay 55-190 mm from the lens (the trackers' working range): with the camera 90 mm above
// the pivot that is an insertion of L - 280 .. L - 145 mm.
double ClampInsertion(double insertion_mm, double marker_to_tip_mm) {
  return std::clamp(insertion_mm, marker_to_tip_mm - 280.0, marker_to_tip_mm - 145.0);
}

// Instrument state for a tip target: the insertion is the distance to the pivot; a slight tilt in the
// port and a roll make the other readings move too.
PortState Place(const Eigen::Vector3d& pivot, const Eigen::Vector3d& tip_target, vision::InstrumentState s,
                const std::string& code, double tilt_x_rad, double tilt_y_rad, double roll_rad) {
  PortState out;
  out.room_from_trocar = TrocarTowards(pivot, tip_target);
  s.insertion_mm = ClampInsertion((pivot - tip_target).norm(), s.marker_to_tip_mm);
  s.tilt_x_rad = tilt_x_rad;
  s.tilt_y_rad = tilt_y_rad;
  s.roll_rad = roll_rad;
  out.instrument = s;
  out.code = code;
  return out;
}

double Wave(std::uint64_t seed, int k, double t_s, double period_s) {
  const double phase = 0.618034 * static_cast<double>((seed * 7919 + static_cast<std::uint64_t>(k) * 104729) % 1000);
  return std::sin(2 * M_PI * t_s / period_s + phase);
}

}  // namespace

Eigen::Vector3d PortState::tip_in_room() const {
  if (!instrument) return Eigen::Vector3d::Constant(std::nan(""));
  return room_from_trocar * vision::PoseInTrocar(*instrument).tip;
}

Eigen::Isometry3d TrocarTowards(const Eigen::Vector3d& pivot_in_room, const Eigen::Vector3d& tip_in_room) {
  Eigen::Vector3d z = pivot_in_room - tip_in_room;
  if (!(z.norm() > 1e-6)) throw std::invalid_argument("TrocarTowards: the tip is at the pivot");
  z.normalize();
  // Lean: the axis's horizontal part (room z is vertical); the camera's mount (x) goes that way, since the
  // camera looks back across the axis. Nearly vertical axes take room +x.
  Eigen::Vector3d lean(z.x(), z.y(), 0.0);
  Eigen::Vector3d x = lean.norm() > 1e-3 ? Eigen::Vector3d(lean.normalized()) : Eigen::Vector3d::UnitX();
  x = (x - x.dot(z) * z).normalized();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear().col(0) = x;
  t.linear().col(1) = z.cross(x);
  t.linear().col(2) = z;
  t.translation() = pivot_in_room;
  return t;
}

std::vector<PortPlace> OperatingRoomPorts(int count) {
  if (count < 1 || count > 4) throw std::invalid_argument("an operating room has 1-4 ports, got " + std::to_string(count));
  // Tips 160 mm below the incisions, leaning ~8-12 degrees towards the gallbladder.
  std::vector<PortPlace> all = {{"P1", {-90, 40, 1490}, {-65, 20, 1650}},
                                {"P2", {80, -30, 1480}, {55, -20, 1640}},
                                {"P3", {0, 110, 1500}, {0, 80, 1660}},
                                {"P4", {-30, -110, 1470}, {-15, -85, 1630}}};
  all.resize(static_cast<std::size_t>(count));
  return all;
}

ProcedurePortScript::ProcedurePortScript(PortPlace place, std::vector<analytics::PortInterval> intervals,
                                         vision::InstrumentCatalog catalog, std::int64_t end_us, std::uint64_t seed,
                                         std::vector<StillWindow> still)
    : place_(std::move(place)), catalog_(std::move(catalog)), end_us_(end_us), seed_(seed), still_(std::move(still)) {
  for (auto& i : intervals)
    if (i.port == place_.port) intervals_.push_back(std::move(i));
  std::sort(intervals_.begin(), intervals_.end(), [](const auto& a, const auto& b) { return a.start_us < b.start_us; });
}

PortState ProcedurePortScript::at(std::int64_t t_us) const {
  const analytics::PortInterval* active = nullptr;
  for (const auto& i : intervals_)
    if (i.start_us <= t_us && t_us < i.end_us) active = &i;
  // Still windows freeze the motion at the window's start.
  std::int64_t motion_us = t_us;
  for (const auto& w : still_)
    if (w.from_us <= t_us && t_us < w.to_us) motion_us = w.from_us;
  const double t_s = static_cast<double>(motion_us) * 1e-6;
  // One continuous motion per port: the trocar does not jump when an instrument goes in or out. The
  // retractor port (P4 holds the liver up) barely moves; the others wander ~10 mm at the tip.
  const std::uint64_t s = seed_ + 977 * static_cast<std::uint64_t>(place_.port.empty() ? 0 : place_.port.back());
  const double amplitude = place_.port == "P4" ? 5.0 : 10.0;
  const Eigen::Vector3d tip = place_.work_in_room + amplitude * Eigen::Vector3d(Wave(s, 0, t_s, 23.0) + 0.4 * Wave(s, 1, t_s, 7.0),
                                                                                Wave(s, 2, t_s, 31.0) + 0.4 * Wave(s, 3, t_s, 9.0),
                                                                                0.8 * Wave(s, 4, t_s, 17.0));
  if (!active) {
    PortState empty;
    empty.room_from_trocar = TrocarTowards(place_.pivot_in_room, tip);
    return empty;
  }
  return Place(place_.pivot_in_room, tip, StateOf(FindInstrument(catalog_, active->code)), active->code, 0.01 * Wave(s, 5, t_s, 13.0),
               0.01 * Wave(s, 6, t_s, 11.0), 0.6 * Wave(s, 7, t_s, 29.0));
}

Eigen::Vector3d TipPath::at(std::int64_t t_us) const {
  if (tip_in_room.empty()) throw std::invalid_argument("TipPath is empty");
  const double x = static_cast<double>(t_us) * 1e-6 * sample_hz;
  if (x <= 0) return tip_in_room.front();
  const auto i = static_cast<std::size_t>(x);
  if (i + 1 >= tip_in_room.size()) return tip_in_room.back();
  const double f = x - static_cast<double>(i);
  return (1 - f) * tip_in_room[i] + f * tip_in_room[i + 1];
}

std::int64_t TipPath::end_us() const {
  return tip_in_room.empty() ? 0 : static_cast<std::int64_t>(static_cast<double>(tip_in_room.size() - 1) / sample_hz * 1e6);
}

TrainingPortScript::TrainingPortScript(PortPlace place, TipPath path, vision::CatalogInstrument instrument, std::int64_t end_us)
    : place_(std::move(place)), path_(std::move(path)), instrument_(std::move(instrument)), end_us_(end_us) {}

PortState TrainingPortScript::at(std::int64_t t_us) const {
  const double t_s = static_cast<double>(t_us) * 1e-6;
  return Place(place_.pivot_in_room, path_.at(t_us), StateOf(instrument_), instrument_.code_text(), 0.0, 0.0,
               0.8 * std::sin(2 * M_PI * t_s / 11.0));
}

}  // namespace st::server::demo
