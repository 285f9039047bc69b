import { type ParseNode } from '../api';
// Parse trees for the tests: a full parse of a four-state demonstration and a
// partial one with an unexplained stretch.

export function node(kind: ParseNode['kind'], span: [number, number], name: string | null, children: ParseNode[] = [], confidence = 0.9): ParseNode {
  return {
    node: kind === 'unknown' ? null : span[0] * 10 + span[1],
    kind,
    name,
    labels: name ? [{ frame: name, count: 2 }] : null,
    state_span: span,
    time_span_ms: [span[0] * 1000, span[1] * 1000],
    states: [span[0], span[1]],
    confidence,
    children,
  };
}

/** root Or → And(0-3) → [terminal 0-1, And(1-3) → [terminal 1-2, terminal 2-3]] */
export const fullTree: ParseNode = node('or', [0, 3], 'FOLD [OBJ: shirt]', [
  node('and', [0, 3], null, [
    node('terminal', [0, 1], 'GRASP', [], 0.8),
    node('and', [1, 3], 'FOLD [PART: sleeves]', [node('terminal', [1, 2], 'FOLD [PART: left sleeve]'), node('terminal', [2, 3], null, [], 0.4)]),
  ]),
]);

export const fragments: ParseNode[] = [
  node('and', [0, 2], 'FOLD [PART: sleeves]', [node('terminal', [0, 1], 'A'), node('terminal', [1, 2], 'B')]),
  node('unknown', [2, 3], null, [], 0.2),
  node('terminal', [3, 4], 'C'),
];
