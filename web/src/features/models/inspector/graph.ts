// Pure graph logic of the inspector: which nodes a set of collapsed nodes
// hides, which nodes a search matches, and the graph (with any diff marks)
// as Cytoscape element definitions. No Cytoscape runtime here, so it is
// tested in node and stays out of the main bundle's concerns.
import type { ElementDefinition } from 'cytoscape';
import { nodeCaption, nodeSymbol, statesText, type AogGraph, type AogNode } from './model';

/** Each node's children in edge order (an And-node's by `order`). */
export function childrenOf(graph: AogGraph): Map<number, number[]> {
  const map = new Map<number, number[]>();
  const sorted = [...graph.edges].sort((a, b) => (a.order ?? 0) - (b.order ?? 0));
  for (const e of sorted) {
    const list = map.get(e.from) ?? [];
    list.push(e.to);
    map.set(e.from, list);
  }
  return map;
}

/** The nodes drawing starts from: the root(s), and any node nothing points to. */
export function rootsOf(graph: AogGraph): number[] {
  const hasParent = new Set(graph.edges.map((e) => e.to));
  return graph.nodes.filter((n) => n.root || !hasParent.has(n.id)).map((n) => n.id);
}

/**
 * The nodes hidden when `collapsed` are folded: those that cannot be reached
 * from a root without passing through a collapsed node. A node shared with a
 * branch that is still open stays visible.
 */
export function hiddenNodes(graph: AogGraph, collapsed: ReadonlySet<number>): Set<number> {
  const children = childrenOf(graph);
  const visible = new Set<number>();
  const stack = rootsOf(graph);
  while (stack.length) {
    const id = stack.pop();
    if (id === undefined || visible.has(id)) continue;
    visible.add(id);
    if (collapsed.has(id)) continue;
    for (const c of children.get(id) ?? []) if (!visible.has(c)) stack.push(c);
  }
  return new Set(graph.nodes.map((n) => n.id).filter((id) => !visible.has(id)));
}

/** How many descendants a collapsed node hides (for its "+n" badge). */
export function descendantCount(graph: AogGraph, id: number): number {
  const children = childrenOf(graph);
  const seen = new Set<number>();
  const stack = [...(children.get(id) ?? [])];
  while (stack.length) {
    const c = stack.pop();
    if (c === undefined || seen.has(c) || c === id) continue;
    seen.add(c);
    stack.push(...(children.get(c) ?? []));
  }
  return seen.size;
}

/** Collapses `id` if open and it has children, opens it if collapsed. */
export function toggleCollapsed(graph: AogGraph, collapsed: ReadonlySet<number>, id: number): Set<number> {
  const next = new Set(collapsed);
  if (next.has(id)) next.delete(id);
  else if (graph.edges.some((e) => e.from === id)) next.add(id);
  return next;
}

/** `collapsed` without the collapsed ancestors of `id`, so that `id` is drawn. */
export function revealNode(graph: AogGraph, collapsed: ReadonlySet<number>, id: number): Set<number> {
  const parents = new Map<number, number[]>();
  for (const e of graph.edges) parents.set(e.to, [...(parents.get(e.to) ?? []), e.from]);
  const next = new Set(collapsed);
  const seen = new Set<number>();
  const stack = [...(parents.get(id) ?? [])];
  while (stack.length) {
    const p = stack.pop();
    if (p === undefined || seen.has(p)) continue;
    seen.add(p);
    next.delete(p);
    stack.push(...(parents.get(p) ?? []));
  }
  return next;
}

/** A graph this small reads well whole: nothing is folded by default. */
export const SMALL_GRAPH_NODES = 25;
/** The most nodes the first view of a graph shows. */
export const FIRST_VIEW_NODES = 60;

/**
 * What the inspector folds when it opens a graph: every node with children
 * at depth 2 (the root at 0, shortest path), so the first view is the top of
 * the task; shallower still if that shows more than `maxVisible` nodes. A
 * graph of at most [`SMALL_GRAPH_NODES`] nodes opens whole.
 */
export function defaultCollapsed(graph: AogGraph, maxVisible = FIRST_VIEW_NODES): Set<number> {
  if (graph.nodes.length <= SMALL_GRAPH_NODES) return new Set();
  const children = childrenOf(graph);
  const depth = new Map<number, number>();
  let frontier = rootsOf(graph);
  for (const r of frontier) depth.set(r, 0);
  for (let d = 1; frontier.length; d++) {
    const next: number[] = [];
    for (const id of frontier)
      for (const c of children.get(id) ?? []) {
        if (depth.has(c)) continue;
        depth.set(c, d);
        next.push(c);
      }
    frontier = next;
  }
  let cut = new Set<number>();
  for (let level = 2; level >= 0; level--) {
    cut = new Set([...depth].filter(([id, d]) => d === level && (children.get(id)?.length ?? 0) > 0).map(([id]) => id));
    if (graph.nodes.length - hiddenNodes(graph, cut).size <= maxVisible) return cut;
  }
  return cut;
}

/** Every node once, depth-first from the roots (children in order), with its depth: the node list's outline. */
export function outline(graph: AogGraph): { id: number; depth: number }[] {
  const children = childrenOf(graph);
  const seen = new Set<number>();
  const out: { id: number; depth: number }[] = [];
  const visit = (id: number, depth: number) => {
    if (seen.has(id)) return;
    seen.add(id);
    out.push({ id, depth });
    for (const c of children.get(id) ?? []) visit(c, depth + 1);
  };
  for (const r of rootsOf(graph)) visit(r, 0);
  for (const n of graph.nodes) visit(n.id, 0);
  return out;
}

/** The text a search looks in: label, every label, symbol, states. */
export function searchText(n: AogNode): string {
  return [n.label ?? '', ...n.labels.map((l) => l.frame), nodeSymbol(n), statesText(n)].join('\n').toLowerCase();
}

/** Ids of the nodes whose text contains every word of `query` (case-insensitive); none for an empty query. */
export function matchNodes(graph: AogGraph, query: string): number[] {
  const words = query.toLowerCase().split(/\s+/).filter(Boolean);
  if (!words.length) return [];
  return graph.nodes.filter((n) => {
    const text = searchText(n);
    return words.every((w) => text.includes(w));
  }).map((n) => n.id);
}

export type NodeMark = 'added' | 'removed' | 'relabelled';

/** Diff marks for one side of a comparison. */
export interface GraphMarks {
  nodes: Map<number, { mark: NodeMark; note?: string }>;
  /** Keyed by edgeKey(from, to): the text drawn on the edge (e.g. "0.40 → 0.60"). */
  edges: Map<string, string>;
}

export function edgeKey(from: number, to: number): string {
  return `${from}->${to}`;
}

export function nodeElementId(id: number): string {
  return `n${id}`;
}

/** The node id of a Cytoscape node element id ("n12" → 12). */
export function nodeIdOf(elementId: string): number | null {
  const m = /^n(\d+)$/.exec(elementId);
  return m ? Number(m[1]) : null;
}

export function formatProbability(p: number): string {
  return p.toFixed(2);
}

export interface ElementOptions {
  collapsed?: ReadonlySet<number>;
  marks?: GraphMarks | null;
  /** Node id → the URL of an image of its state (terminals drawn as thumbnails). */
  thumbnails?: ReadonlyMap<number, string>;
}

/**
 * Where each terminal's state can be seen: its first occurrence in a
 * demonstration with video, at the time the state change ends (the state
 * the terminal reaches), as `url(demonstration, ms)` gives it.
 */
export function terminalFrames(
  graph: AogGraph,
  withVideo: ReadonlySet<string>,
  url: (demonstrationId: string, ms: number) => string,
): Map<number, string> {
  const terminals = new Set(graph.nodes.filter((n) => n.kind === 'terminal').map((n) => n.id));
  const out = new Map<number, string>();
  for (const o of graph.occurrences) {
    if (terminals.has(o.node) && !out.has(o.node) && withVideo.has(o.demonstration_id)) {
      out.set(o.node, url(o.demonstration_id, o.time_span_ms[1]));
    }
  }
  return out;
}

/** A thumbnail terminal's size in the graph (a 4:3 frame). */
export const THUMBNAIL_W = 64;
export const THUMBNAIL_H = 48;

/** Cytoscape elements of the visible part of the graph. */
export function toElements(graph: AogGraph, options: ElementOptions = {}): ElementDefinition[] {
  const collapsed = options.collapsed ?? new Set<number>();
  const hidden = hiddenNodes(graph, collapsed);
  const marks = options.marks;
  const out: ElementDefinition[] = [];
  for (const n of graph.nodes) {
    if (hidden.has(n.id)) continue;
    const mark = marks?.nodes.get(n.id);
    let caption = nodeCaption(n);
    if (mark?.note) caption += `\n${mark.note}`;
    const isCollapsed = collapsed.has(n.id);
    if (isCollapsed) caption += `\n(+${descendantCount(graph, n.id)})`;
    const lines = caption.split('\n');
    const widest = Math.max(...lines.map((l) => l.length));
    const classes: string[] = [n.kind];
    if (n.root) classes.push('root');
    if (isCollapsed) classes.push('collapsed');
    if (mark) classes.push(mark.mark);
    const thumbnail = options.thumbnails?.get(n.id);
    if (thumbnail) classes.push('thumbnail');
    out.push({
      group: 'nodes',
      // A thumbnail terminal is the picture with its caption under it, as
      // wide as the caption so the layout keeps captions apart.
      data: thumbnail
        ? { id: nodeElementId(n.id), label: caption, kind: n.kind, thumbnail, w: Math.min(260, Math.max(THUMBNAIL_W, widest * 6.6)), h: THUMBNAIL_H }
        : {
            id: nodeElementId(n.id),
            label: caption,
            kind: n.kind,
            w: Math.min(260, Math.max(n.kind === 'or' ? 70 : 50, widest * 6.6 + (n.kind === 'or' ? 40 : 18))),
            h: lines.length * 15 + (n.kind === 'or' ? 26 : 12),
          },
      classes: classes.join(' '),
    });
  }
  const childCount = new Map<number, number>();
  for (const e of graph.edges) if (e.order !== null) childCount.set(e.from, (childCount.get(e.from) ?? 0) + 1);
  graph.edges.forEach((e, i) => {
    if (hidden.has(e.from) || hidden.has(e.to)) return;
    const change = marks?.edges.get(edgeKey(e.from, e.to));
    // An And-node's child carries its place in the sequence (1, 2, …); an Or branch its probability.
    const position = e.order !== null && (childCount.get(e.from) ?? 0) > 1 ? String(e.order + 1) : '';
    const label = change ?? (e.probability !== null ? formatProbability(e.probability) : position);
    out.push({
      group: 'edges',
      data: { id: `e${i}`, source: nodeElementId(e.from), target: nodeElementId(e.to), label },
      classes: [e.probability !== null ? 'branch' : 'child', change ? 'changed' : ''].filter(Boolean).join(' '),
    });
  });
  return out;
}
