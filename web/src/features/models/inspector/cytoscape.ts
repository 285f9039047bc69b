// Cytoscape with the extensions the inspector uses (dagre layout, SVG export)
// registered once. Only the lazily loaded inspector pages import this, so
// Cytoscape stays out of the main bundle.
import cytoscape, { type Core } from 'cytoscape';
import dagre from 'cytoscape-dagre';
import svg from 'cytoscape-svg';

cytoscape.use(dagre);
cytoscape.use(svg);

export { cytoscape };

export interface SvgOptions {
  /** The whole graph (true) or the viewport (false). */
  full?: boolean;
  scale?: number;
  bg?: string;
}

/** The graph as SVG text (cytoscape-svg's `cy.svg`). */
export function exportSvg(cy: Core, options: SvgOptions = {}): string {
  return (cy as Core & { svg(o: SvgOptions): string }).svg(options);
}

/** Offers a blob to the browser as a download. */
export function download(blob: Blob, fileName: string): void {
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = fileName;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => {
    URL.revokeObjectURL(url);
  }, 1000);
}
