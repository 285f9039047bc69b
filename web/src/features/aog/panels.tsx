// The And-Or graph's panels on a demonstration page: the parse panel under the
// timeline, and beside it the dialogue that corrects the parse and the
// corrections it made. The three share the model, the granularity and the open
// dialogue (the provider holds them); a new question brings its span into view.
import { createContext, useCallback, useContext, useEffect, useRef, useState, type ReactNode } from 'react';
import type { DemonstrationContext } from '../method';
import { type DialogueView, type Granularity } from './api';
import { Corrections } from './dialogue/Corrections';
import { DialoguePanel } from './dialogue/DialoguePanel';
import { loopApi } from './dialogue/loopApi';
import { ParsePanel } from './parse/ParsePanel';
import { stateMs } from './parse/parseTree';
import './aog.css';

interface Shared {
  modelId: string | null;
  setModelId: (update: (current: string | null) => string | null) => void;
  granularity: Granularity;
  setGranularity: (g: Granularity) => void;
  dialogue: DialogueView | null;
  setDialogue: (d: DialogueView | null) => void;
  modelsVersion: number;
  bumpModels: () => void;
}

const LoopContext = createContext<Shared | null>(null);

function useLoop(): Shared {
  const shared = useContext(LoopContext);
  if (!shared) throw new Error('the And-Or graph panels are mounted outside their provider');
  return shared;
}

/** State spans (of the open dialogue's parse, else the timeline's key states) in ms. */
function spanToMs(page: DemonstrationContext, dialogue: DialogueView | null) {
  const { stateTimes } = page.timeline;
  const ctx = { stateTimes, durationMs: page.durationMs, stateCount: dialogue?.parse.states.length ?? stateTimes.length };
  return (s: [number, number]): [number, number] => [stateMs(s[0], ctx), stateMs(s[1], ctx)];
}

export function Provider({ page, children }: { page: DemonstrationContext; children: ReactNode }) {
  const [modelId, setModelIdState] = useState<string | null>(null);
  const [granularity, setGranularity] = useState<Granularity>('intermediate');
  const [dialogue, setDialogueState] = useState<DialogueView | null>(null);
  const [modelsVersion, setModelsVersion] = useState(0);
  const setModelId = useCallback((update: (current: string | null) => string | null) => {
    setModelIdState(update);
  }, []);
  const setDialogue = useCallback((d: DialogueView | null) => {
    setDialogueState(d);
    if (d) setModelIdState(d.model_id);
  }, []);
  const bumpModels = useCallback(() => {
    setModelsVersion((v) => v + 1);
  }, []);

  // A new question brings its span into view (not over a deep link when the page opens).
  const { focus } = page;
  const question = dialogue?.question ?? null;
  const questionKey = question && dialogue ? `${dialogue.id}:${String(question.time_span_ms[0])}-${String(question.time_span_ms[1])}` : null;
  const askedFirst = useRef(page.openedOnSpan);
  useEffect(() => {
    if (!question || !questionKey) return;
    if (askedFirst.current) {
      askedFirst.current = false;
      return;
    }
    focus(question.time_span_ms[0], question.time_span_ms[1]);
    // The question's identity is its key.
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [questionKey, focus]);

  return (
    <LoopContext.Provider value={{ modelId, setModelId, granularity, setGranularity, dialogue, setDialogue, modelsVersion, bumpModels }}>
      {children}
    </LoopContext.Provider>
  );
}

export function Main({ page }: { page: DemonstrationContext }) {
  const loop = useLoop();
  return (
    <ParsePanel
      demonstrationId={page.demo.id}
      projectId={page.demo.project_id}
      durationMs={page.durationMs}
      stateTimes={page.timeline.stateTimes}
      currentMs={page.currentMs}
      modelId={loop.modelId}
      onModelChange={(id) => {
        loop.setModelId(() => id);
      }}
      onModelsLoaded={(newest) => {
        loop.setModelId((current) => current ?? newest);
      }}
      granularity={loop.granularity}
      onGranularityChange={loop.setGranularity}
      modelsVersion={loop.modelsVersion}
      dialogueParse={loop.dialogue?.parse ?? null}
      dialogueModelId={loop.dialogue?.model_id ?? null}
      question={loop.dialogue?.question ?? null}
      onSeek={page.focus}
    />
  );
}

export function Side({ page }: { page: DemonstrationContext }) {
  const loop = useLoop();
  const toMs = spanToMs(page, loop.dialogue);
  return (
    <>
      <DialoguePanel
        demonstrationId={page.demo.id}
        projectId={page.demo.project_id}
        modelId={loop.modelId}
        granularity={loop.granularity}
        dialogue={loop.dialogue}
        onDialogue={loop.setDialogue}
        onEdited={() => {
          page.timeline.reloadLabels().catch(page.showError);
          page.changed(false);
        }}
        onLearned={(id) => {
          loop.setModelId(() => id);
          loop.bumpModels();
        }}
        onSeek={page.focus}
        toMs={toMs}
        learned={page.remarks.length > 0 ? page.remarks.join(' ') : null}
      />
      <Corrections
        labels={page.timeline.labels}
        toMs={toMs}
        onSeek={page.focus}
        undo={async () => {
          const text = await page.undo('undo');
          if (loop.dialogue) loop.setDialogue(await loopApi.getDialogue(loop.dialogue.id));
          return text;
        }}
      />
    </>
  );
}
