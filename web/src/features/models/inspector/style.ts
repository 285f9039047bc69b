// The Cytoscape stylesheet of an And-Or graph: And-nodes boxes, Or-nodes
// diamonds, terminals ellipses (or thumbnails of their state, captioned below); search matches, the selection, collapsed
// nodes and diff marks (added green, removed red, relabelled orange). Its
// colours are palette.css's, read when the graph is drawn, so it follows the
// light or dark scheme.
import type { StylesheetJson } from 'cytoscape';
import { themeColour } from '../../../shared/theme';
import { THUMBNAIL_H, THUMBNAIL_W } from './graph';

/** Each colour the graph uses: the CSS variable it comes from, and the light value where there is none (unit tests). */
const COLOUR_VARIABLES = {
  text: ['--fg', '#1d2330'],
  /** Behind the graph: the card it is drawn on, and exported images. */
  canvas: ['--card', '#ffffff'],
  nodeBg: ['--graph-node-bg', '#ffffff'],
  nodeBorder: ['--muted', '#5d6675'],
  andBg: ['--graph-and-bg', '#e8eefc'],
  andBorder: ['--accent', '#2857c5'],
  orBg: ['--graph-or-bg', '#fdf6e3'],
  orBorder: ['--graph-or-border', '#9a6b00'],
  terminalBg: ['--graph-terminal-bg', '#f1f3f6'],
  matchBg: ['--match-bg', '#fff1a8'],
  matchBorder: ['--match-border', '#c79200'],
  addedBg: ['--added-bg', '#d9f2e1'],
  added: ['--added', '#1e7a3c'],
  removedBg: ['--removed-bg', '#fadcd9'],
  removed: ['--removed', '#b3261e'],
  relabelledBg: ['--relabelled-bg', '#ffe6c7'],
  relabelled: ['--relabelled', '#d26a00'],
  relabelledText: ['--relabelled-fg', '#a34f00'],
  selection: ['--accent', '#2857c5'],
  edge: ['--graph-edge', '#8a93a3'],
  edgeText: ['--muted', '#5d6675'],
} as const;

export type GraphColours = Record<keyof typeof COLOUR_VARIABLES, string>;

/** The graph's colours in the current scheme. */
export function graphColours(): GraphColours {
  const entries = Object.entries(COLOUR_VARIABLES).map(([key, [name, fallback]]) => [key, themeColour(name, fallback)]);
  return Object.fromEntries(entries) as GraphColours;
}

export function graphStyle(c: GraphColours = graphColours()): StylesheetJson {
  return [
    {
      selector: 'node',
      style: {
        label: 'data(label)',
        width: 'data(w)',
        height: 'data(h)',
        'text-wrap': 'wrap',
        'text-max-width': '240px',
        'text-valign': 'center',
        'text-halign': 'center',
        'font-size': 11,
        'font-family': 'system-ui, sans-serif',
        color: c.text,
        'background-color': c.nodeBg,
        'border-width': 1.5,
        'border-color': c.nodeBorder,
      },
    },
    { selector: 'node.and', style: { shape: 'round-rectangle', 'background-color': c.andBg, 'border-color': c.andBorder } },
    { selector: 'node.or', style: { shape: 'diamond', 'background-color': c.orBg, 'border-color': c.orBorder } },
    { selector: 'node.terminal', style: { shape: 'ellipse', 'background-color': c.terminalBg } },
    {
      selector: 'node.thumbnail',
      style: {
        shape: 'round-rectangle',
        'background-image': 'data(thumbnail)',
        // The frame at its own size in the middle of a node as wide as its caption.
        'background-width': THUMBNAIL_W,
        'background-height': THUMBNAIL_H,
        'background-clip': 'node',
        'text-valign': 'bottom',
        'text-margin-y': 4,
      },
    },
    { selector: 'node.root', style: { 'border-width': 3 } },
    { selector: 'node.collapsed', style: { 'border-style': 'dashed', 'border-width': 2.5 } },
    { selector: 'node.match', style: { 'background-color': c.matchBg, 'border-color': c.matchBorder, 'border-width': 3 } },
    { selector: 'node.added', style: { 'background-color': c.addedBg, 'border-color': c.added, 'border-width': 3 } },
    { selector: 'node.removed', style: { 'background-color': c.removedBg, 'border-color': c.removed, 'border-width': 3 } },
    { selector: 'node.relabelled', style: { 'background-color': c.relabelledBg, 'border-color': c.relabelled, 'border-width': 3 } },
    { selector: 'node:selected', style: { 'overlay-color': c.selection, 'overlay-opacity': 0.18, 'overlay-padding': 6 } },
    {
      selector: 'edge',
      style: {
        width: 1.5,
        'curve-style': 'bezier',
        'target-arrow-shape': 'triangle',
        'arrow-scale': 0.8,
        'line-color': c.edge,
        'target-arrow-color': c.edge,
        label: 'data(label)',
        'font-size': 10,
        color: c.edgeText,
        'text-background-color': c.canvas,
        'text-background-opacity': 0.9,
        'text-background-padding': '2px',
      },
    },
    { selector: 'edge.branch', style: { 'line-style': 'dashed' } },
    {
      selector: 'edge.changed',
      style: { 'line-color': c.relabelled, 'target-arrow-color': c.relabelled, width: 2.5, color: c.relabelledText, 'font-weight': 'bold' },
    },
  ];
}
