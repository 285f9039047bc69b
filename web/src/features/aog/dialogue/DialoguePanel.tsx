// The dialogue beside the parse: the studio asks about the demonstration one
// step at a time and the teacher answers in words ("no, that was fold the left
// sleeve", "that was two steps", "undo"); each answer may become corrections.
// Past dialogues can be reopened, and a model learned again from the corrections.
import { useState, type KeyboardEvent } from 'react';
import type { Job } from '../../../api/client';
import { plural } from '../../../shared/format';
import { ErrorMessage } from '../../../shared/ErrorMessage';
import { JobProgress } from '../../../shared/JobProgress';
import { isFinished, useJob } from '../../../shared/hooks/useJob';
import { useLoaded } from '../../../shared/hooks/useLoaded';
import { Steps, Turns, type SpanToMs } from './DialogueParts';
import { attachEdits, spanText } from './dialogueText';
import { loopApi, type ModelSummary } from './loopApi';
import { type DialogueView, type Granularity } from '../api';

interface Props {
  demonstrationId: string;
  projectId: string;
  /** The model chosen in the parse panel: a new dialogue reads the demonstration with it. */
  modelId: string | null;
  granularity: Granularity;
  dialogue: DialogueView | null;
  onDialogue: (d: DialogueView | null) => void;
  /** A turn may have changed the demonstration's labels. */
  onEdited: () => void;
  /** A model was learned again from the corrections. */
  onLearned: (modelId: string) => void;
  onSeek: (startMs: number, endMs: number) => void;
  toMs: SpanToMs;
  /** What the studio can say it has learned from recognising this demonstration. */
  learned?: string | null;
}

const QUICK = [
  { text: 'yes', label: 'Yes' },
  { text: 'no', label: 'No' },
  { text: 'undo', label: 'Undo' },
] as const;

export function DialoguePanel(p: Props) {
  const { onDialogue, demonstrationId } = p;
  const [list, setList] = useState<DialogueView[]>([]);
  const [text, setText] = useState('');
  const [busy, setBusy] = useState(false);
  const [error, setError] = useState<unknown>(null);
  const [context, setContext] = useState('The dialogue');
  const [learnJobId, setLearnJobId] = useState<string | null>(null);
  const [learned, setLearned] = useState<ModelSummary | null>(null);
  const d = p.dialogue;

  const fail = (what: string) => (e: unknown) => {
    setContext(what);
    setError(e);
  };

  // The newest dialogue opens again after a reload.
  useLoaded(() => loopApi.listDialogues(demonstrationId), [demonstrationId, onDialogue], {
    onLoaded: (items) => {
      setList(items);
      const newest = items[0];
      if (newest) onDialogue(newest);
    },
    onError: fail('Loading the dialogues'),
  });

  const remember = (view: DialogueView) => {
    setList((items) => [view, ...items.filter((x) => x.id !== view.id)].sort((a, b) => b.created_at.localeCompare(a.created_at)));
    onDialogue(view);
  };

  const start = async () => {
    if (!p.modelId) return;
    setError(null);
    setBusy(true);
    try {
      remember(await loopApi.createDialogue(demonstrationId, p.modelId, p.granularity));
    } catch (e) {
      fail('Starting the dialogue')(e);
    } finally {
      setBusy(false);
    }
  };

  const reopen = async (id: string) => {
    setError(null);
    try {
      onDialogue(await loopApi.getDialogue(id));
    } catch (e) {
      fail('Opening the dialogue')(e);
    }
  };

  const send = async (words: string) => {
    const said = words.trim();
    if (!d || !said || busy) return;
    setError(null);
    setBusy(true);
    try {
      const r = await loopApi.sendTurn(d.id, said);
      remember(attachEdits(r.dialogue, r.edits));
      setText('');
      if (r.edits.length > 0) p.onEdited();
    } catch (e) {
      fail('Sending the answer')(e);
    } finally {
      setBusy(false);
    }
  };

  const onKey = (e: KeyboardEvent<HTMLInputElement>) => {
    if (e.key === 'Enter' && !e.shiftKey && !e.nativeEvent.isComposing) {
      e.preventDefault();
      void send(text);
    }
  };

  const learnedJob = (job: Job) => {
    if (job.status !== 'succeeded' || !job.model_id) return;
    const id = job.model_id;
    loopApi.getModel(id).then(
      (m) => {
        setLearned(m);
        p.onLearned(id);
      },
      fail('Loading the new model'),
    );
  };
  const job = useJob(learnJobId, learnedJob);
  const learning = learnJobId !== null && !isFinished(job);
  const learnAgain = async () => {
    if (!d) return;
    setError(null);
    setLearned(null);
    try {
      setLearnJobId((await loopApi.startLearning(p.projectId, d.model_id)).id);
    } catch (e) {
      fail('Starting to learn')(e);
    }
  };

  const open = d?.status === 'open';
  return (
    <section className="card dialogue-panel" aria-labelledby="dialogue-heading" data-testid="dialogue-panel">
      <h2 id="dialogue-heading">Dialogue</h2>
      {p.learned ? (
        <p className="turn studio learned" data-testid="dialogue-learned" data-speaker="studio">
          {p.learned}
        </p>
      ) : null}
      <div className="buttons">
        <button type="button" data-testid="dialogue-start" disabled={!p.modelId || busy} onClick={() => void start()}>
          Correct in a dialogue
        </button>
        {list.length > 0 ? (
          <label>
            Reopen{' '}
            <select
              data-testid="dialogue-reopen"
              value={d?.id ?? ''}
              onChange={(e) => {
                if (e.target.value) void reopen(e.target.value);
              }}
            >
              {d ? null : <option value="">choose…</option>}
              {list.map((x) => (
                <option key={x.id} value={x.id}>
                  {new Date(x.created_at).toLocaleString()} · {x.status} · {plural(x.turns.length, 'turn', 'turns')}
                </option>
              ))}
            </select>
          </label>
        ) : null}
      </div>
      {d ? (
        <div className="dialogue" data-testid="dialogue" data-dialogue-id={d.id} data-status={d.status}>
          <Turns turns={d.turns} toMs={p.toMs} />
          {d.question ? (
            <p className="question" data-testid="dialogue-question">
              Asking about{' '}
              <button type="button" className="link" onClick={() => { p.onSeek(d.question?.time_span_ms[0] ?? 0, d.question?.time_span_ms[1] ?? 0); }}>
                {spanText(d.question.time_span_ms)}
              </button>
              {d.question.label ? ` (${d.question.label})` : ''}
            </p>
          ) : null}
          <div className="answer">
            <input
              type="text"
              data-testid="dialogue-input"
              aria-label="Your answer"
              placeholder={open ? 'e.g. "no, that was fold the left sleeve" (Enter sends)' : 'This dialogue is closed'}
              value={text}
              disabled={!open}
              onChange={(e) => {
                setText(e.target.value);
              }}
              onKeyDown={onKey}
            />
            <button type="button" data-testid="dialogue-send" disabled={!open || busy || !text.trim()} onClick={() => void send(text)}>
              Send
            </button>
          </div>
          <div className="buttons quick">
            {QUICK.map((q) => (
              <button key={q.text} type="button" data-testid={`quick-${q.text}`} disabled={!open || busy} onClick={() => void send(q.text)}>
                {q.label}
              </button>
            ))}
          </div>
          <h3>Steps as the studio reads them</h3>
          <Steps steps={d.steps} current={d.question?.step ?? null} onSeek={p.onSeek} />
          <div className="buttons">
            <button type="button" data-testid="learn-again" disabled={learning} onClick={() => void learnAgain()}>
              Learn again
            </button>
          </div>
          {job ? <JobProgress job={job} testId="learn-job" label="learning progress" /> : null}
          {learned ? (
            <p className="success" data-testid="learned-model" data-model-id={learned.id}>
              Learned model version {learned.version}; it is now chosen in the parse panel.
            </p>
          ) : null}
        </div>
      ) : (
        <p className="muted">No dialogue yet. Parse first, then correct the reading in a dialogue.</p>
      )}
      <ErrorMessage error={error} context={context} testId="dialogue-error" />
    </section>
  );
}
