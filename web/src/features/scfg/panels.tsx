// The action grammar's panels on a demonstration page: the recognition panel,
// its tiers in the timeline, and what the recognition taught (a remark for the
// dialogue). The provider holds the newest recognition.
import { createContext, useCallback, useContext, useState, type ReactNode } from 'react';
import type { DemonstrationContext } from '../method';
import type { TimelineAxis } from '../timeline/axis';
import { scfgApi, type Recognition } from './api';
import { RecognitionPanel } from './RecognitionPanel';
import { RecognitionTiers } from './RecognitionTiers';
import './scfg.css';

interface Shared {
  recognition: Recognition | null;
  onRecognition: (r: Recognition | null) => void;
}

const RecognitionContext = createContext<Shared>({ recognition: null, onRecognition: () => undefined });

export function Provider({ page, children }: { page: DemonstrationContext; children: ReactNode }) {
  const [recognition, setRecognition] = useState<Recognition | null>(null);
  const projectId = page.demo.project_id;
  const { remark } = page;
  // What the studio says in the dialogue about this demonstration's object.
  const onRecognition = useCallback(
    (r: Recognition | null) => {
      setRecognition(r);
      if (!r) {
        remark('scfg', null);
        return;
      }
      const seen = r.action ? `This looks like ${r.action}.` : 'I cannot tell which action this is.';
      scfgApi.getAssociations(projectId, r.model_id).then(
        (all) => {
          const mine = all.find((a) => a.colour === r.object_colour);
          remark('scfg', mine ? `${seen} What I have learned: ${mine.sentence} — ${mine.action} (${String(mine.count)} of ${String(mine.total)}).` : seen);
        },
        () => {
          remark('scfg', seen);
        },
      );
    },
    [projectId, remark],
  );
  return <RecognitionContext.Provider value={{ recognition, onRecognition }}>{children}</RecognitionContext.Provider>;
}

export function Main({ page }: { page: DemonstrationContext }) {
  const { onRecognition } = useContext(RecognitionContext);
  return <RecognitionPanel demonstrationId={page.demo.id} projectId={page.demo.project_id} inTimeline={page.inTimeline} onRecognition={onRecognition} />;
}

export function Tiers({ axis }: { page: DemonstrationContext; axis: TimelineAxis }) {
  const { recognition } = useContext(RecognitionContext);
  return recognition ? <RecognitionTiers recognition={recognition} xOf={axis.xOf} widthPx={axis.widthPx} /> : null;
}
