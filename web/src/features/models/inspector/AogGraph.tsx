// An And-Or graph drawn with Cytoscape (dagre layout, top to bottom). The
// parent owns the state (collapsed nodes, selection, search matches); this
// draws it, reports taps (select) and double taps (collapse/expand), and
// offers fit, fit-to and PNG/SVG export through its ref. It is drawn in the
// current colour scheme's colours, and redrawn in the new ones when it changes.
import { useEffect, useImperativeHandle, useMemo, useRef, type Ref } from 'react';
import type { Core, EventObject, LayoutOptions, NodeSingular } from 'cytoscape';
import { onColourSchemeChange } from '../../../shared/theme';
import { cytoscape, exportSvg } from './cytoscape';
import { hiddenNodes, nodeElementId, nodeIdOf, toElements, type GraphMarks } from './graph';
import { childOrderFix, type Box } from './order';
import type { AogGraph as Graph } from './model';
import { graphColours, graphStyle } from './style';

export interface AogGraphHandle {
  /** The whole graph in view, unless its labels would be drawn smaller than 10 px: then the top of it at that size. */
  fit: () => void;
  /** Zooms about the view's centre by `factor` (> 1: in). */
  zoomBy: (factor: number) => void;
  /** Zooms to the given nodes (those drawn). */
  fitTo: (ids: readonly number[]) => void;
  png: () => Blob | null;
  svg: () => string | null;
}

interface Props {
  graph: Graph;
  collapsed: ReadonlySet<number>;
  marks?: GraphMarks | null;
  selected: number | null;
  highlighted: readonly number[];
  onSelect: (id: number | null) => void;
  onToggle: (id: number) => void;
  ref?: Ref<AogGraphHandle>;
  testId?: string;
  label?: string;
  /** Node id → an image of its state, for terminals drawn as thumbnails. */
  thumbnails?: ReadonlyMap<number, string>;
}

/** The node labels' font size in the stylesheet, and the smallest it may be drawn at by Fit. */
const LABEL_FONT_PX = 11;
const MIN_LABEL_PX = 10;
const READABLE_ZOOM = MIN_LABEL_PX / LABEL_FONT_PX;

/**
 * Fits the graph, or, where that would make labels unreadable, draws it at
 * the smallest readable size with the root at the top centre (the teacher
 * pans or zooms out from there).
 */
function readableFit(cy: Core): void {
  cy.fit(undefined, 24);
  if (cy.zoom() >= READABLE_ZOOM) return;
  const root = cy.nodes('.root').first();
  const anchor = root.nonempty() ? root : cy.nodes().first();
  cy.zoom(READABLE_ZOOM);
  if (anchor.empty()) return;
  const p = anchor.position();
  cy.pan({ x: cy.width() / 2 - p.x * READABLE_ZOOM, y: 24 + anchor.outerHeight() * READABLE_ZOOM - p.y * READABLE_ZOOM });
}

const LAYOUT = {
  name: 'dagre',
  rankDir: 'TB',
  nodeSep: 24,
  rankSep: 56,
  edgeSep: 8,
  fit: false,
  padding: 24,
  animate: false,
} as LayoutOptions;

export function AogGraph({ graph, collapsed, marks, selected, highlighted, onSelect, onToggle, ref, testId = 'aog-graph', label, thumbnails }: Props) {
  const container = useRef<HTMLDivElement>(null);
  const cyRef = useRef<Core | null>(null);
  const handlers = useRef({ onSelect, onToggle });
  useEffect(() => {
    handlers.current = { onSelect, onToggle };
  });

  const elements = useMemo(() => toElements(graph, { collapsed, marks: marks ?? null, thumbnails }), [graph, collapsed, marks, thumbnails]);
  const hidden = useMemo(() => hiddenNodes(graph, collapsed), [graph, collapsed]);

  useEffect(() => {
    const el = container.current;
    if (!el) return;
    const cy = cytoscape({
      container: el,
      style: graphStyle(),
      elements: [],
      minZoom: 0.05,
      maxZoom: 2.5,
      boxSelectionEnabled: false,
      selectionType: 'single',
    });
    cyRef.current = cy;
    const nodeOf = (e: EventObject) => nodeIdOf((e.target as NodeSingular).id());
    cy.on('tap', 'node', (e) => {
      handlers.current.onSelect(nodeOf(e));
    });
    cy.on('dbltap', 'node', (e) => {
      const id = nodeOf(e);
      if (id !== null) handlers.current.onToggle(id);
    });
    cy.on('tap', (e) => {
      if (e.target === cy) handlers.current.onSelect(null);
    });
    // The size labels are drawn at, for the teacher's zoom and for tests.
    const showScale = () => {
      el.dataset.zoom = cy.zoom().toFixed(3);
      el.dataset.labelPx = (LABEL_FONT_PX * cy.zoom()).toFixed(1);
    };
    cy.on('zoom', showScale);
    const observer = typeof ResizeObserver === 'undefined' ? null : new ResizeObserver(() => cy.resize());
    observer?.observe(el);
    const stopRestyling = onColourSchemeChange(() => {
      cy.style(graphStyle());
    });
    return () => {
      stopRestyling();
      observer?.disconnect();
      cyRef.current = null;
      cy.destroy();
    };
  }, []);

  useEffect(() => {
    const cy = cyRef.current;
    if (!cy) return;
    cy.batch(() => {
      cy.elements().remove();
      cy.add(elements);
    });
    cy.layout(LAYOUT).run();
    // Put And-children back in sequence where dagre swapped them.
    const boxes = new Map<number, Box>();
    cy.nodes().forEach((n) => {
      const id = nodeIdOf(n.id());
      if (id !== null) boxes.set(id, { x: n.position('x'), y: n.position('y'), w: n.outerWidth() });
    });
    const moved = childOrderFix(graph, hidden, boxes);
    if (moved.size) {
      cy.batch(() => {
        for (const [id, x] of moved) cy.getElementById(nodeElementId(id)).position('x', x);
      });
    }
    readableFit(cy);
  }, [elements, graph, hidden]);

  useEffect(() => {
    const cy = cyRef.current;
    if (!cy) return;
    cy.nodes(':selected').unselect();
    if (selected === null) return;
    const node = cy.getElementById(nodeElementId(selected));
    if (node.empty()) return;
    node.select();
    const box = node.boundingBox();
    const view = cy.extent();
    if (box.x1 < view.x1 || box.x2 > view.x2 || box.y1 < view.y1 || box.y2 > view.y2) cy.center(node);
  }, [selected, elements]);

  useEffect(() => {
    const cy = cyRef.current;
    if (!cy) return;
    cy.nodes('.match').removeClass('match');
    for (const id of highlighted) cy.getElementById(nodeElementId(id)).addClass('match');
  }, [highlighted, elements]);

  useImperativeHandle(
    ref,
    () => ({
      fit: () => {
        if (cyRef.current) readableFit(cyRef.current);
      },
      zoomBy: (factor) => {
        const cy = cyRef.current;
        if (!cy) return;
        cy.zoom({ level: cy.zoom() * factor, renderedPosition: { x: cy.width() / 2, y: cy.height() / 2 } });
      },
      fitTo: (ids) => {
        const cy = cyRef.current;
        if (!cy) return;
        const nodes = cy.collection();
        for (const id of ids) nodes.merge(cy.getElementById(nodeElementId(id)));
        if (nodes.nonempty()) cy.fit(nodes, 60);
      },
      // Exported on the card's colour, so the labels (light in the dark scheme) stay readable.
      png: () => cyRef.current?.png({ output: 'blob', full: true, scale: 2, bg: graphColours().canvas }) ?? null,
      svg: () => (cyRef.current ? exportSvg(cyRef.current, { full: true, bg: graphColours().canvas }) : null),
    }),
    [],
  );

  return (
    <div
      ref={container}
      className="aog-graph"
      data-testid={testId}
      data-nodes={elements.filter((e) => e.group === 'nodes').length}
      role="img"
      aria-label={label ?? 'And-Or graph'}
    />
  );
}
