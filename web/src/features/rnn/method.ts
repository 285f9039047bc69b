// The logic-words LSTM in the studio: a robot page per project (train the
// network, type an instruction, watch the arms move in meshcat's 3D view),
// and on a demonstration with joints (or a recorded meshcat stream) its 3D replay.
import type { Method } from '../method';
import { Stage } from './panels';
import { RobotPage } from './RobotPage';
import { replayStream } from './replay';

export const rnnMethod: Method = {
  kind: 'rnn',
  modelHref: (m) => `/projects/${encodeURIComponent(m.project_id)}/robot`,
  projectPages: [{ path: 'robot', label: 'Robot (logic words)', testId: 'robot-link', Page: RobotPage }],
  // A project with one of its models, a demonstration with a joints (or recorded meshcat) stream,
  // or nothing yet (where a teacher may start one).
  appliesToProject: (p) =>
    p.models.some((m) => m.kind === 'rnn') ||
    p.demonstrations.some((d) => replayStream(d) !== null) ||
    (p.demonstrations.length === 0 && p.models.length === 0),
  appliesTo: (demo) => replayStream(demo) !== null,
  Stage,
};
