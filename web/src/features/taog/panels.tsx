// The temporal grammar's panel on a demonstration page: the glove view, in the
// video's place.
import type { DemonstrationContext } from '../method';
import { GloveView } from './GloveView';
import './taog.css';

export function Stage({ page }: { page: DemonstrationContext }) {
  return (
    <GloveView
      demonstrationId={page.demo.id}
      currentMs={page.currentMs}
      onSeek={page.moveTo}
      labelsVersion={page.version}
      spaceKey={!page.demo.video}
      onLabelsChanged={() => {
        page.changed(false);
      }}
    />
  );
}
