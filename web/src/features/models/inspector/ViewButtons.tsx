// Fit, zoom out and zoom in for one drawn graph: the inspector's toolbar and
// each side of the compare page share them, with the same step.
import type { RefObject } from 'react';
import type { AogGraphHandle } from './AogGraph';

/** One zoom step (a button or a key): a quarter larger or smaller. */
export const ZOOM_STEP = 1.25;

interface Props {
  graph: RefObject<AogGraphHandle | null>;
  /** Prefixes the buttons' test ids ("" gives fit, zoom-out, zoom-in). */
  testIdPrefix?: string;
  /** Names the graph in the buttons' accessible names, where a page has two. */
  name?: string;
}

export function ViewButtons({ graph, testIdPrefix = '', name }: Props) {
  const of = name ? ` ${name}` : '';
  return (
    <>
      <button type="button" data-testid={`${testIdPrefix}fit`} title="Fit the graph (f)" aria-label={`Fit${of}`} onClick={() => graph.current?.fit()}>
        Fit
      </button>
      <button type="button" data-testid={`${testIdPrefix}zoom-out`} aria-label={`Zoom out${of}`} title="Zoom out (-)" onClick={() => graph.current?.zoomBy(1 / ZOOM_STEP)}>
        −
      </button>
      <button type="button" data-testid={`${testIdPrefix}zoom-in`} aria-label={`Zoom in${of}`} title="Zoom in (+)" onClick={() => graph.current?.zoomBy(ZOOM_STEP)}>
        +
      </button>
    </>
  );
}
