// The pieces of the dialogue panel: the chat turns (studio and teacher
// bubbles, the edits each teacher turn applied) and the steps the studio now
// reads in the demonstration.
import { useEffect, useRef } from 'react';
import { percentText } from '../parse/parseTree';
import { describeEdit, spanText } from './dialogueText';
import { type DialogueTurn as Turn, type StepView as Step } from '../api';

export type SpanToMs = (stateSpan: [number, number]) => [number, number];

interface TurnsProps {
  turns: Turn[];
  toMs: SpanToMs;
}

export function Turns({ turns, toMs }: TurnsProps) {
  const list = useRef<HTMLOListElement>(null);
  useEffect(() => {
    const el = list.current;
    if (el) el.scrollTop = el.scrollHeight;
  }, [turns.length]);
  let lastStudio = -1;
  turns.forEach((t, i) => {
    if (t.speaker === 'studio') lastStudio = i;
  });
  return (
    <ol className="turns" ref={list} aria-label="Dialogue" aria-live="polite">
      {turns.map((t, i) => (
        <li
          key={t.seq}
          className={`turn ${t.speaker}${i === lastStudio && i === turns.length - 1 ? ' current' : ''}`}
          data-testid="turn"
          data-speaker={t.speaker}
          data-seq={t.seq}
        >
          <span className="speaker">{t.speaker === 'studio' ? 'Studio' : 'You'}</span>
          <p className="text">{t.text}</p>
          {t.edits.length > 0 ? (
            <ul className="edits" data-testid="turn-edits">
              {t.edits.map((e, k) => (
                <li key={k} data-testid="edit" data-act={e.act}>
                  {describeEdit(e, toMs)}
                </li>
              ))}
            </ul>
          ) : null}
        </li>
      ))}
    </ol>
  );
}

interface StepsProps {
  steps: Step[];
  /** The step the studio asks about now. */
  current: number | null;
  onSeek: (startMs: number, endMs: number) => void;
}

/** Below this, a step's label is marked as one the studio is unsure of. */
const LABEL_UNSURE = 0.5;

export function Steps({ steps, current, onSeek }: StepsProps) {
  if (steps.length === 0) return <p className="muted">No steps read yet.</p>;
  return (
    <ol className="steps" data-testid="steps" aria-label="Steps as the studio reads them">
      {steps.map((s) => (
        <li
          key={s.index}
          className={`step${s.index === current ? ' current' : ''}`}
          data-testid="step"
          data-index={s.index}
          data-corrected={s.corrected}
        >
          <button
            type="button"
            className="link"
            title={`Seek to step ${String(s.index)}`}
            onClick={() => {
              onSeek(s.time_span_ms[0], s.time_span_ms[1]);
            }}
          >
            {s.index}. {s.name ?? '?'}
          </button>{' '}
          <span className="muted" title="How well the parse fits this step (as the parse panel says)">
            {spanText(s.time_span_ms)} · {percentText(s.confidence)}
          </span>
          {!s.corrected && s.label_confidence < LABEL_UNSURE ? (
            <span className="label-unsure" data-testid="step-label-unsure" title={`How sure the studio is of the label: ${percentText(s.label_confidence)}`}>
              {' '}
              {s.name ? 'label?' : 'unnamed'}
            </span>
          ) : null}
          {s.corrected ? (
            <span className="corrected" title="The teacher corrected or confirmed this step" aria-label="corrected">
              {' '}
              ✓
            </span>
          ) : null}
        </li>
      ))}
    </ol>
  );
}
