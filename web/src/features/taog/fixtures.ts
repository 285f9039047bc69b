// Small glove data and labels for the glove view's tests.
import type { Label } from '../../api/client';
import { type GloveData } from './api';

const T = 10;
const times = Array.from({ length: T }, (_, t) => t * 100);

/** 10 frames at 10 Hz, 6 pose channels in two groups, 4 force channels, a 3-point hand. */
export const glove: GloveData = {
  t_ms: times,
  pose: {
    names: ['wrist_roll', 'wrist_pitch', 'wrist_yaw', 'thumb_prox_roll', 'thumb_prox_pitch', 'thumb_prox_yaw'],
    values: Array.from({ length: 6 }, (_, c) => times.map((_, t) => Math.sin(t + c))),
  },
  force: {
    names: ['thumb_prox', 'thumb_dist', 'palm_r0c0', 'palm_r0c1'],
    values: [times.map((_, t) => t / (T - 1)), times.map(() => 0), times.map(() => 0.5), times.map(() => 1)],
  },
  hand: {
    points: times.map((_, t) => [
      [0, 0, 0.1],
      [0.02, 0.01 * t, 0.12],
      [0.04, 0.01 * t, 0.14],
    ]),
    bones: [
      [0, 1],
      [1, 2],
    ],
    bone_sensor: [null, 0],
    palm_sensors: [2, 3],
  },
};

const at = '2026-01-01T00:00:00Z';

export function label(id: string, tier: string, start: number, end: number, value: string, revision = 1): Label {
  return { id, demonstration_id: 'd1', tier, unit: 'ms', start, end, value, source: 'job:j1', revision, created_at: at, updated_at: at };
}

/** events: three segments; events_taog: two; primitive: two; bottle (not drawn): one. */
export const labels: Label[] = [
  label('E1', 'events', 0, 300, 'e0'),
  label('E2', 'events', 300, 700, 'e1', 4),
  label('E3', 'events', 700, 1000, 'e7'),
  label('T1', 'events_taog', 0, 500, 'e0'),
  label('T2', 'events_taog', 500, 1000, 'e1'),
  label('P1', 'primitive', 0, 400, 'approach'),
  label('P2', 'primitive', 400, 1000, 'grasp'),
  label('B1', 'bottle', 0, 1000, '1'),
];
