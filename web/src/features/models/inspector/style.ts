// The Cytoscape stylesheet of an And-Or graph: And-nodes boxes, Or-nodes
// diamonds, terminals ellipses; search matches, the selection, collapsed
// nodes and diff marks (added green, removed red, relabelled orange).
import type { StylesheetJson } from 'cytoscape';

export const GRAPH_STYLE: StylesheetJson = [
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
      color: '#1d2330',
      'background-color': '#ffffff',
      'border-width': 1.5,
      'border-color': '#5d6675',
    },
  },
  { selector: 'node.and', style: { shape: 'round-rectangle', 'background-color': '#e8eefc', 'border-color': '#2857c5' } },
  { selector: 'node.or', style: { shape: 'diamond', 'background-color': '#fdf6e3', 'border-color': '#9a6b00' } },
  { selector: 'node.terminal', style: { shape: 'ellipse', 'background-color': '#f1f3f6' } },
  { selector: 'node.root', style: { 'border-width': 3 } },
  { selector: 'node.collapsed', style: { 'border-style': 'dashed', 'border-width': 2.5 } },
  { selector: 'node.match', style: { 'background-color': '#fff1a8', 'border-color': '#c79200', 'border-width': 3 } },
  { selector: 'node.added', style: { 'background-color': '#d9f2e1', 'border-color': '#1e7a3c', 'border-width': 3 } },
  { selector: 'node.removed', style: { 'background-color': '#fadcd9', 'border-color': '#b3261e', 'border-width': 3 } },
  { selector: 'node.relabelled', style: { 'background-color': '#ffe6c7', 'border-color': '#d26a00', 'border-width': 3 } },
  { selector: 'node:selected', style: { 'overlay-color': '#2857c5', 'overlay-opacity': 0.18, 'overlay-padding': 6 } },
  {
    selector: 'edge',
    style: {
      width: 1.5,
      'curve-style': 'bezier',
      'target-arrow-shape': 'triangle',
      'arrow-scale': 0.8,
      'line-color': '#8a93a3',
      'target-arrow-color': '#8a93a3',
      label: 'data(label)',
      'font-size': 10,
      color: '#5d6675',
      'text-background-color': '#ffffff',
      'text-background-opacity': 0.9,
      'text-background-padding': '2px',
    },
  },
  { selector: 'edge.branch', style: { 'line-style': 'dashed' } },
  {
    selector: 'edge.changed',
    style: { 'line-color': '#d26a00', 'target-arrow-color': '#d26a00', width: 2.5, color: '#a34f00', 'font-weight': 'bold' },
  },
];
