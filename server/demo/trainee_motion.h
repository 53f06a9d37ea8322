// Simulated trainees doing the FLS peg transfer with two graspers: each object is lifted from a peg on the
// left with the left hand, passed in mid-air to the right hand and placed on a peg on the right. Skill
// (0 = first-day novice .. 1 = expert) shapes every movement the way the skill literature describes it:
// experts make single, fast, nearly straight minimum-jerk reaches; novices are slower, curve, overshoot
// and correct (submovements), pause to think, drop objects (which must be picked up again) and tremble
// more (physiological tremor, ~9 Hz). Learning: skill rises with repeated sessions along an exponential
// learning curve towards the trainee's ceiling.
// Thread-safety: pure functions of their arguments.
#pragma once
#include <cstdint>

#include "server/demo/port_script.h"

namespace st::server::demo {

struct PegTransferTrial {
  TipPath left, right;  // the two tips in the room
  double duration_s = 0;
  int drops = 0;        // objects dropped (FLS errors)
};

// transfers: objects moved (FLS: 6 there and back = 12; the demo uses fewer to keep sessions short).
// Throws std::invalid_argument for a skill outside [0, 1] or transfers < 1.
PegTransferTrial SimulatePegTransfer(double skill, int transfers, const PortPlace& left, const PortPlace& right,
                                     std::uint64_t seed);

// Skill after `sessions` completed sessions: ceiling - (ceiling - initial) exp(-sessions / sessions_to_learn).
double SkillAfter(double initial, double ceiling, int sessions, double sessions_to_learn = 6.0);

// The skills lab's two ports: P1 left hand, P2 right hand, over one peg board.
std::vector<PortPlace> SkillsLabPorts();

}  // namespace st::server::demo
