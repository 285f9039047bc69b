// The temporal And-Or graph in the studio: its project page (learn from glove
// demonstrations, import jAOG's grammar, parse), and on a glove demonstration
// the glove view in the video's place.
import type { Method } from '../method';
import { TaogPage } from './TaogPage';
import { Stage } from './panels';

export const taogMethod: Method = {
  kind: 'taog',
  modelHref: (m) => `/projects/${encodeURIComponent(m.project_id)}/taog`,
  projectPages: [{ path: 'taog', label: 'Temporal grammar (glove)', testId: 'taog-link', Page: TaogPage }],
  // The glove's joint angles, the stream the grammar's events are read from.
  appliesTo: (demo) => demo.streams.some((s) => s.name === 'glove_pose'),
  Stage,
};
