import { type Recognition } from './api';
// A recognition for the tests: the detector outputs of the paper's Table II
// (12 steps of 250 ms, 7 terminals), recognised as DROP.

const terminals = ['abox', 'lbox', 'aobj', 'lobj', 'contact', 'ogone', 'hgone'];
const detectors = [
  [0.1174, 0.1426, 0.6868, 0.0532, 0.0, 0.18, 0.1985],
  [0.5284, 0.0136, 0.0336, 0.4245, 0.0, 0.3826, 0.1726],
  [0.4796, 0.0216, 0.0512, 0.4476, 0.0, 0.3627, 0.2095],
  [0.2098, 0.064, 0.6849, 0.0413, 0.0, 0.3103, 0.2053],
  [0.159, 0.0681, 0.7359, 0.037, 0.0, 0.3186, 0.3366],
  [0.1598, 0.0654, 0.7477, 0.027, 0.0001, 0.1427, 0.5125],
  [0.1208, 0.093, 0.7614, 0.0248, 0.0013, 0.2728, 0.5846],
  [0.3048, 0.0277, 0.6464, 0.021, 1.0, 0.2159, 0.6022],
  [0.3261, 0.0254, 0.6296, 0.0189, 1.0, 0.1977, 0.6196],
  [0.2905, 0.2511, 0.1193, 0.3392, 0.0, 0.8438, 0.2689],
  [0.3092, 0.2697, 0.1366, 0.2846, 0.0, 0.8446, 0.2708],
  [0.4722, 0.4753, 0.0328, 0.0197, 0.0, 0.8549, 0.2335],
];
const path = ['aobj', 'aobj', 'aobj', 'aobj', 'aobj', 'aobj', 'SKIP', 'contact', 'abox', 'lobj', 'ogone', 'ogone'];
const t_ms = path.map((_, i) => i * 250);

export const recognition: Recognition = {
  parse_id: 'p1',
  model_id: 'm1',
  created_at: '2024-01-01T00:00:00Z',
  action: 'DROP',
  recognised: true,
  best_action: 'DROP',
  path,
  viterbi_logprob: -18,
  inside_logprob: -17.5,
  tree: { label: 'DROP', start: 0, end: 12 },
  steps: 12,
  actions: [
    { action: 'NEXTBOX', inside_logprob: -20, viterbi_logprob: -21 },
    { action: 'DROP', inside_logprob: -17.5, viterbi_logprob: -18 },
    { action: 'PLACE', inside_logprob: null, viterbi_logprob: null },
  ],
  min_logprob_per_step: -2.5,
  kind: 'scfg',
  object_colour: null,
  t_ms,
  step_ms: 250,
  terminals,
  detectors,
  prefix: {
    NEXTBOX: [-0.5, -1, -2, -3, -4, -5, -6, -7, -8, -9, null, null],
    DROP: [-0.5, -0.9, -1.5, -2, -2.5, -3, -3.5, -4, -4.5, -5, -5.5, null],
    PLACE: [-1, -1.5, -2.5, -3.5, -4.5, null, null, null, null, null, null, null],
  },
  segments: [
    { terminal: 'aobj', start_ms: 0, end_ms: 1500 },
    { terminal: 'SKIP', start_ms: 1500, end_ms: 1750 },
    { terminal: 'contact', start_ms: 1750, end_ms: 2000 },
    { terminal: 'abox', start_ms: 2000, end_ms: 2250 },
    { terminal: 'lobj', start_ms: 2250, end_ms: 2500 },
    { terminal: 'ogone', start_ms: 2500, end_ms: 3000 },
  ],
};
