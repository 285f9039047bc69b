// The And-Or graph in the studio, on every demonstration: the parse panel under
// the timeline, and beside it the dialogue that corrects the parse and the
// corrections it made. The three share the model, the granularity and the
// open dialogue; a new question brings its span into view.
import type { Method } from '../method';
import { Main, Provider, Side } from './panels';

export const aogMethod: Method = {
  kind: 'aog',
  modelHref: (m) => `/models/${encodeURIComponent(m.id)}`,
  // Its models have the models page, which every project links.
  projectPages: [],
  // Every demonstration can be parsed: the graph reads its labels and key states.
  appliesTo: () => true,
  Provider,
  Main,
  Side,
};
