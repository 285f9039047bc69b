// Types for cytoscape-svg, which ships none: a Cytoscape extension adding
// `cy.svg(options)` (the current graph as SVG text).
declare module 'cytoscape-svg' {
  import type { Ext } from 'cytoscape';

  const register: Ext;
  export default register;
}
