// Data for the browser tests, made here and sent through the HTTP API as the edge devices and the
// organisers' tools would: instruments, a procedure type, rooms with ports, running procedures whose
// instrument use follows a laparoscopic cholecystectomy, and trainees' finished peg-transfer sessions.
// Also the labelled synthetic trials from which `smart-trocar cohort build` learns the expert cohort.
// Every random number comes from a seeded generator: the same run gives the same data.

export function rng(seed) {  // mulberry32
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6D2B79F5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

export const INSTRUMENTS = [
  { code: ['red', 'blue'], name: 'Maryland grasper', type: 'grasper' },
  { code: ['green', 'green'], name: 'L-hook', type: 'hook' },
  { code: ['blue', 'yellow'], name: 'Clip applier', type: 'clip_applier' },
  { code: ['red', 'yellow'], name: 'Metzenbaum scissors', type: 'scissors' },
  { code: ['cyan', 'cyan'], name: 'Suction irrigator', type: 'irrigator' },
  { code: ['magenta', 'magenta'], name: 'Specimen bag', type: 'specimen_bag' },
  { code: ['green', 'blue'], name: 'Atraumatic grasper', type: 'grasper' },
];
const code = (name) => INSTRUMENTS.find((i) => i.name === name).code.join('+');

// Which instrument each port holds over a cholecystectomy (seconds from the start), following the phase
// signatures of the model: graspers throughout, the hook for dissection, clips and scissors in between,
// the bag, then irrigation.
const SCHEDULE = {
  P1: [[15, 2500, 'Maryland grasper']],
  P2: [[40, 170, 'L-hook'], [190, 1000, 'L-hook'], [1010, 1070, 'Clip applier'], [1075, 1095, 'Metzenbaum scissors'],
    [1100, 1150, 'Clip applier'], [1160, 1165, 'Metzenbaum scissors'], [1170, 1650, 'L-hook'], [1660, 1850, 'Specimen bag'],
    [1870, 2350, 'Suction irrigator'], [2360, 2480, 'Atraumatic grasper']],
  P3: [[60, 1640, 'Atraumatic grasper'], [1700, 2450, 'Atraumatic grasper']],
};

// Samples of one port between from_s and to_s at hz: the scheduled instrument with a slowly wandering tip
// (tens of mm/s, well under the 200 mm/s safety limit), or an empty port.
// pace > 1 stretches the schedule: a procedure running that much slower than usual.
export function procedureSamples(port, from_s, to_s, hz, random, pace = 1) {
  const out = [];
  const base = { P1: [-60, 40, 1450], P2: [40, 30, 1460], P3: [0, -50, 1440] }[port] || [0, 0, 1450];
  for (let t = from_s; t < to_s; t += 1 / hz) {
    const slot = SCHEDULE[port].find(([a, b]) => t / pace >= a && t / pace < b);
    if (!slot) {
      out.push({ t_s: round(t), instrument: '', confidence: 0.9 });
      continue;
    }
    const w = 0.07;
    out.push({
      t_s: round(t), instrument: code(slot[2]), insertion_mm: 140 + 20 * Math.sin(w * t), tilt_deg: 12, roll_deg: 30,
      tip_mm: [base[0] + 25 * Math.sin(w * t) + random(), base[1] + 20 * Math.cos(0.6 * w * t) + random(), base[2] + 10 * Math.sin(0.3 * w * t)],
      confidence: 0.95,
    });
  }
  return out;
}

const round = (t) => Math.round(t * 1000) / 1000;

// A peg transfer by a trainee of a given skill (0 novice .. 1 expert): six reaches with each hand,
// minimum-jerk moves that novices make slower, with overshoots and tremor. Tips in room mm.
export function pegTransfer(skill, random, hz = 30) {
  const duration = 140 - 85 * skill + 10 * random();
  const reaches = 6, tremor = 3.5 * (1 - skill) + 0.3, overshoot = 0.35 * (1 - skill);
  const samples = { P1: [], P2: [] };
  for (const [port, side] of [['P1', -1], ['P2', 1]]) {
    const targets = [[side * 40, 0, 1450]];
    for (let i = 0; i < reaches; i++) targets.push([side * (20 + 60 * random()), -40 + 80 * random(), 1430 + 30 * random()]);
    const per = duration / reaches;
    for (let t = 0; t < duration; t += 1 / hz) {
      const k = Math.min(reaches - 1, Math.floor(t / per));
      const u = (t - k * per) / per;
      const s = 10 * u ** 3 - 15 * u ** 4 + 6 * u ** 5;  // minimum jerk
      const over = overshoot * Math.sin(Math.PI * u) * Math.sin(3 * Math.PI * u);
      const a = targets[k], b = targets[k + 1];
      const tip = [0, 1, 2].map((j) => a[j] + (b[j] - a[j]) * (s + over) + tremor * (random() - 0.5));
      samples[port].push({ t_s: round(t), instrument: code(port === 'P1' ? 'Maryland grasper' : 'Atraumatic grasper'),
        insertion_mm: 150, tilt_deg: 10, roll_deg: 0, tip_mm: tip, confidence: 0.97 });
    }
  }
  return samples;
}

// Tool CSV (DESIGN.md) of a trial, for the cohort builder.
export function toolCsv(samples) {
  const rows = ['frame,t_s,port,code,instrument,insertion_mm,tilt_deg,roll_deg,tip_x_mm,tip_y_mm,tip_z_mm,confidence'];
  for (const port of Object.keys(samples)) samples[port].forEach((s, i) => {
    const inst = INSTRUMENTS.find((x) => x.code.join('+') === s.instrument);
    rows.push([i, s.t_s, port, s.instrument, inst.name, s.insertion_mm, s.tilt_deg, s.roll_deg, ...s.tip_mm.map((v) => v.toFixed(2)), s.confidence].join(','));
  });
  return rows.join('\n') + '\n';
}

// Labelled cohort trials: two users per level, three trials each, named as JIGSAWS names them.
export function cohortTrials(random) {
  const trials = [];
  const users = { E: ['B', 'C'], I: ['D', 'E'], N: ['F', 'G'] };
  const skill = { E: 0.95, I: 0.6, N: 0.1 };
  for (const [level, names] of Object.entries(users))
    for (const u of names)
      for (let k = 1; k <= 3; k++)
        trials.push({ name: `peg_transfer_${u}00${k}`, level, grs: level === 'E' ? 25 : level === 'I' ? 18 : 10,
          csv: toolCsv(pegTransfer(skill[level] + 0.05 * (random() - 0.5), random)) });
  return trials;
}
