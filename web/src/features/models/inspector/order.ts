// Keeping an And-node's children in sequence, left to right. Dagre orders a
// rank to cut edge crossings, which can swap an And-node's steps; after the
// layout, children that are leaves with no other parent are packed back in
// their `order` within the space they took. (Every And edge also carries its
// position as a label, so the sequence reads right where this cannot apply.)
import { childrenOf } from './graph';
import type { AogGraph } from './model';

/** A drawn node: its centre and width. */
export interface Box {
  x: number;
  y: number;
  w: number;
}

/** New centre x of the children that move (unchanged ones left out). */
export function childOrderFix(graph: AogGraph, hidden: ReadonlySet<number>, boxes: ReadonlyMap<number, Box>): Map<number, number> {
  const visible = graph.edges.filter((e) => !hidden.has(e.from) && !hidden.has(e.to));
  const parents = new Map<number, number>();
  const hasChildren = new Set<number>();
  for (const e of visible) {
    parents.set(e.to, (parents.get(e.to) ?? 0) + 1);
    hasChildren.add(e.from);
  }
  const children = childrenOf({ ...graph, edges: visible });
  const moved = new Map<number, number>();
  for (const n of graph.nodes) {
    if (n.kind !== 'and' || hidden.has(n.id)) continue;
    const kids = [...new Set(children.get(n.id) ?? [])];
    if (kids.length < 2) continue;
    const placed = kids.map((id) => ({ id, box: boxes.get(id) }));
    if (placed.some((p) => !p.box || hasChildren.has(p.id) || parents.get(p.id) !== 1)) continue;
    const items = placed as { id: number; box: Box }[];
    const y = items[0]?.box.y ?? 0;
    if (items.some((p) => Math.abs(p.box.y - y) > 1)) continue;
    const sorted = [...items].sort((a, b) => a.box.x - b.box.x);
    const gaps = sorted.slice(1).map((p, i) => {
      const prev = sorted[i];
      return prev ? p.box.x - p.box.w / 2 - (prev.box.x + prev.box.w / 2) : 0;
    });
    let left = (sorted[0]?.box.x ?? 0) - (sorted[0]?.box.w ?? 0) / 2;
    items.forEach((p, i) => {
      const x = left + p.box.w / 2;
      if (Math.abs(x - p.box.x) > 0.5) moved.set(p.id, x);
      left += p.box.w + (gaps[i] ?? 0);
    });
  }
  return moved;
}
