#include "server/demo/trainee_motion.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace st::server::demo {

namespace {

constexpr double kSampleHz = 100.0;

// One hand's path under construction, sampled at kSampleHz.
struct Hand {
  std::vector<Eigen::Vector3d> p;
  double t_s() const { return static_cast<double>(p.size()) / kSampleHz; }
};

struct Style {
  double speed_mm_s, curve, overshoot, pause_p, pause_s, dwell_s, tremor_mm, drop_p;
};

Style StyleOf(double skill) {
  const double n = 1.0 - skill;  // how novice
  return {35.0 + 85.0 * skill, 0.05 + 0.30 * n, 0.02 + 0.25 * n, 0.05 + 0.5 * n, 0.4 + 2.0 * n, 0.25 + 0.9 * n,
          0.15 + 1.2 * n, 0.02 + 0.18 * n};
}

void Hold(Hand& h, double until_s) {
  const Eigen::Vector3d at = h.p.back();
  while (h.t_s() < until_s) h.p.push_back(at);
}

// A minimum-jerk reach (s = 10 x^3 - 15 x^4 + 6 x^5) along a quadratic curve bowed sideways by `curve`
// of the distance.
void Reach(Hand& h, const Eigen::Vector3d& to, double duration_s, double curve, std::mt19937_64& rng) {
  const Eigen::Vector3d from = h.p.back();
  const Eigen::Vector3d d = to - from;
  Eigen::Vector3d side = d.cross(Eigen::Vector3d::UnitZ());
  if (side.norm() > 1e-9) side.normalize();
  std::normal_distribution<double> unit(0.0, 1.0);
  const Eigen::Vector3d mid = 0.5 * (from + to) + curve * d.norm() * unit(rng) * side;
  const int n = std::max(2, static_cast<int>(duration_s * kSampleHz));
  for (int k = 1; k <= n; ++k) {
    const double x = static_cast<double>(k) / n;
    const double s = x * x * x * (10 - 15 * x + 6 * x * x);
    h.p.push_back((1 - s) * (1 - s) * from + 2 * s * (1 - s) * mid + s * s * to);
  }
}

// A reach as the style makes it: maybe a pause first, then the main movement (overshooting) and a
// corrective submovement when it overshot.
void Move(Hand& h, const Eigen::Vector3d& to, const Style& st, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  if (uni(rng) < st.pause_p) Hold(h, h.t_s() + st.pause_s * (0.5 + uni(rng)));
  const Eigen::Vector3d from = h.p.back();
  const double dist = (to - from).norm();
  const double duration = 0.35 + dist / st.speed_mm_s * (0.8 + 0.4 * uni(rng));
  const double over = st.overshoot * uni(rng);
  if (over > 0.05) {
    Reach(h, to + over * (to - from), duration, st.curve, rng);
    Reach(h, to, 0.25 + over * dist / st.speed_mm_s * 2.0, 0.0, rng);
  } else {
    Reach(h, to, duration, st.curve, rng);
  }
}

void AddTremor(Hand& h, double amplitude_mm, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uni(0.0, 2 * M_PI);
  const double fx = 8.5 + uni(rng) / 4, fy = 9.5 + uni(rng) / 4, px = uni(rng), py = uni(rng), pz = uni(rng);
  for (std::size_t k = 0; k < h.p.size(); ++k) {
    const double t = static_cast<double>(k) / kSampleHz;
    h.p[k] += amplitude_mm * Eigen::Vector3d(std::sin(2 * M_PI * fx * t + px), std::sin(2 * M_PI * fy * t + py),
                                             0.5 * std::sin(2 * M_PI * 7.0 * t + pz));
  }
}

}  // namespace

std::vector<PortPlace> SkillsLabPorts() {
  return {{"P1", {-75, 10, 1490}, {-30, 0, 1650}}, {"P2", {75, -10, 1490}, {30, 0, 1650}}};
}

double SkillAfter(double initial, double ceiling, int sessions, double sessions_to_learn) {
  return ceiling - (ceiling - initial) * std::exp(-static_cast<double>(sessions) / sessions_to_learn);
}

PegTransferTrial SimulatePegTransfer(double skill, int transfers, const PortPlace& left, const PortPlace& right,
                                     std::uint64_t seed) {
  if (!(skill >= 0 && skill <= 1)) throw std::invalid_argument("skill must be in [0, 1], got " + std::to_string(skill));
  if (transfers < 1) throw std::invalid_argument("transfers must be >= 1");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const Style st = StyleOf(skill);
  // Pegs: six on each side of the board, 15-20 mm apart; objects are handed over above the board's centre.
  std::vector<Eigen::Vector3d> pegs_left, pegs_right;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 2; ++c) {
      pegs_left.push_back(left.work_in_room + Eigen::Vector3d(-18.0 * c, -20.0 + 20.0 * r, 10.0));
      pegs_right.push_back(right.work_in_room + Eigen::Vector3d(18.0 * c, -20.0 + 20.0 * r, 10.0));
    }
  const Eigen::Vector3d handover_left = 0.5 * (left.work_in_room + right.work_in_room) + Eigen::Vector3d(-6, 0, -15);
  const Eigen::Vector3d handover_right = handover_left + Eigen::Vector3d(12, 0, 0);
  Hand l, r;
  l.p.push_back(left.work_in_room);
  r.p.push_back(right.work_in_room);
  PegTransferTrial out;
  for (int k = 0; k < transfers; ++k) {
    const auto& from = pegs_left[static_cast<std::size_t>(k) % pegs_left.size()];
    const auto& to = pegs_right[static_cast<std::size_t>(k) % pegs_right.size()];
    // Grasp on the left peg (a dropped object is picked up again).
    do {
      Move(l, from, st, rng);
      Hold(l, l.t_s() + st.dwell_s);
      Move(l, handover_left, st, rng);
      if (uni(rng) >= st.drop_p) break;
      ++out.drops;
    } while (true);
    Move(r, handover_right, st, rng);
    const double meet = std::max(l.t_s(), r.t_s());
    Hold(l, meet + st.dwell_s);
    Hold(r, meet + st.dwell_s);
    Move(r, to, st, rng);
    Hold(r, r.t_s() + st.dwell_s);
    Move(l, left.work_in_room, st, rng);
  }
  const double end = std::max(l.t_s(), r.t_s()) + 0.5;
  Hold(l, end);
  Hold(r, end);
  AddTremor(l, st.tremor_mm, rng);
  AddTremor(r, st.tremor_mm, rng);
  out.left = {kSampleHz, std::move(l.p)};
  out.right = {kSampleHz, std::move(r.p)};
  out.duration_s = end;
  return out;
}

}  // namespace st::server::demo
