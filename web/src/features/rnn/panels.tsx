// The logic-words method's panel on a demonstration page: the 3D replay of
// its joints (or of a stream recorded from a meshcat client), under the
// video when there is one, else in its place.
import type { DemonstrationContext } from '../method';
import { replayStream } from './replay';
import { SceneReplay } from './SceneReplay';
import './robot.css';

export function Stage({ page }: { page: DemonstrationContext }) {
  const stream = replayStream(page.demo);
  // A new recording or upload of the stream loads the viewer afresh.
  const key = stream ? `${stream.name}:${String(stream.n_samples)}:${String(stream.end_ms)}` : 'none';
  return <SceneReplay key={key} demo={page.demo} currentMs={page.currentMs} onSeek={page.moveTo} controls={!page.demo.video} />;
}
