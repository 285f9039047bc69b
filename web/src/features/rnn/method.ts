// The logic-words LSTM in the studio: a robot page per project (train the
// network, type an instruction, watch the arms move in meshcat's 3D view).
import type { Method } from '../method';
import { RobotPage } from './RobotPage';

export const rnnMethod: Method = {
  kind: 'rnn',
  modelHref: (m) => `/projects/${encodeURIComponent(m.project_id)}/robot`,
  projectPages: [{ path: 'robot', label: 'Robot (logic words)', testId: 'robot-link', Page: RobotPage }],
  // A project with one of its models, a demonstration with a joints stream,
  // or nothing yet (where a teacher may start one).
  appliesToProject: (p) =>
    p.models.some((m) => m.kind === 'rnn') ||
    p.demonstrations.some((d) => d.streams.some((s) => s.name === 'joints')) ||
    (p.demonstrations.length === 0 && p.models.length === 0),
  appliesTo: () => false,
};
