// The model's memory cells after each instruction of fresh runs, on their
// first two principal components (the paper's Figs. 6–9 for the flag task,
// 14 for the bell task), coloured by a part of the instruction the teacher
// picks: how the network sorts what it heard.
import { useState } from 'react';
import type { Schemas } from '../../api/client';

export type CellPca = Schemas['CellPca'];
type Point = CellPca['points'][number];

interface Part {
  value: string;
  label: string;
  of: (p: Point) => string;
}

const words = (p: Point) => p.words.split(' ');
// Models stored before the bell task name the arrangement `flags`.
const arrangementOf = (p: Point) => (p.arrangement as string | undefined) ?? (p as { flags?: string }).flags ?? '';
const verbOf = (p: Point) => words(p).slice(-2).join(' ');

// Flag instructions: objective, verb, truth value (§3.1).
const FLAG_PARTS: Part[] = [
  { value: 'verb', label: 'verb and truth value', of: verbOf },
  { value: 'kind', label: 'instruction type', of: (p) => p.kind },
  { value: 'objective', label: 'objective', of: (p) => words(p).slice(0, -2).join(' ') },
  { value: 'posture', label: 'posture heard in', of: (p) => p.posture },
];

// Bell instructions: verb, objective, adverb (§4.1); and what the arms then did.
const BELL_PARTS: Part[] = [
  { value: 'verb', label: 'verb and adverb', of: (p) => `${words(p)[0] ?? ''} ${words(p).at(-1) ?? ''}` },
  { value: 'kind', label: 'instruction type', of: (p) => p.kind },
  { value: 'objective', label: 'objective', of: (p) => words(p).slice(1, -1).join(' ') },
  { value: 'action', label: 'action taken', of: (p) => p.action ?? '' },
];

const COLOURS = ['#d62728', '#1f77b4', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#7f7f7f', '#bcbd22', '#17becf'];
const W = 520;
const H = 360;
const PAD = 16;

export function CellMap({ pca }: { pca: CellPca }) {
  const [part, setPart] = useState('verb');
  // Bell points say which action followed; flag points do not.
  const parts = pca.points.some((p) => p.action != null) ? BELL_PARTS : FLAG_PARTS;
  // A part the other task's model offered falls back to this one's first.
  const current = parts.find((p) => p.value === part) ?? parts[0];
  const of = current?.of ?? verbOf;
  const groups = [...new Set(pca.points.map(of))].sort();
  const xs = pca.points.map((p) => p.x);
  const ys = pca.points.map((p) => p.y);
  const [x0, x1] = [Math.min(...xs), Math.max(...xs)];
  const [y0, y1] = [Math.min(...ys), Math.max(...ys)];
  const sx = (v: number) => PAD + ((W - 2 * PAD) * (v - x0)) / (x1 - x0 || 1);
  const sy = (v: number) => H - PAD - ((H - 2 * PAD) * (v - y0)) / (y1 - y0 || 1);
  const colour = (g: string) => (groups.length > COLOURS.length ? '#555' : COLOURS[groups.indexOf(g) % COLOURS.length]);
  return (
    <figure className="cell-map">
      <label>
        Colour by{' '}
        <select
          value={current?.value ?? part}
          onChange={(e) => {
            setPart(e.target.value);
          }}
          data-testid="cell-map-part"
        >
          {parts.map((p) => (
            <option key={p.value} value={p.value}>
              {p.label}
            </option>
          ))}
        </select>
      </label>
      <svg viewBox={`0 0 ${String(W)} ${String(H)}`} role="img" aria-label="Memory cells on their first two principal components" data-testid="cell-map">
        {pca.points.map((p, k) => (
          <circle key={k} cx={sx(p.x)} cy={sy(p.y)} r={3} fill={colour(of(p))} fillOpacity={0.75}>
            <title>{`${p.words} (${arrangementOf(p)}, ${p.action ?? p.posture})`}</title>
          </circle>
        ))}
      </svg>
      <figcaption className="cell-map-legend">
        {groups.length <= COLOURS.length
          ? groups.map((g) => (
              <span key={g}>
                <span className="swatch" style={{ background: colour(g) }} /> {g}
              </span>
            ))
          : `${String(groups.length)} groups (hover a point for its instruction)`}
      </figcaption>
    </figure>
  );
}
