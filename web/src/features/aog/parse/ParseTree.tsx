// A parse drawn over the demonstration's time axis: each node a bracket over
// its span with its label, rows by depth, faint where the model is unsure,
// hatched red where it cannot explain a change. Clicking a bracket seeks there.
import { spanText } from '../dialogue/dialogueText';
import { plural } from '../../../shared/format';
import {
  confidenceOpacity,
  flatten,
  layoutBrackets,
  nodeLabel,
  percentOf,
  percentText,
  rowCount,
  sameSpan,
  type TimeContext,
} from './parseTree';
import { type AogParse as ParseBody, type Granularity, type QuestionView as Question } from '../api';

const ROW_PX = 30;

interface Props {
  parse: Pick<ParseBody, 'trees' | 'partial' | 'states'>;
  granularity: Granularity;
  durationMs: number;
  stateTimes: readonly number[];
  currentMs: number;
  /** What the dialogue asks about now: drawn as a band, its node marked. */
  question?: Question | null;
  onSeek: (startMs: number, endMs: number) => void;
}

export function ParseTree({ parse, granularity, durationMs, stateTimes, currentMs, question, onSeek }: Props) {
  const ctx: TimeContext = { stateTimes, durationMs, stateCount: Math.max(stateTimes.length, parse.states.length) };
  const brackets = layoutBrackets(flatten(parse.trees, ctx), granularity, parse.partial);
  const rows = Math.max(1, rowCount(brackets));
  const left = (ms: number) => `${String(percentOf(ms, durationMs))}%`;
  const width = (a: number, b: number) => `max(3px, ${String(percentOf(b, durationMs) - percentOf(a, durationMs))}%)`;

  return (
    <div className="parse-tree" data-testid="parse-tree" data-granularity={granularity} data-partial={parse.partial}>
      {parse.partial ? (
        <p className="parse-partial" data-testid="parse-partial" role="note">
          partial parse: {plural(parse.trees.length, 'fragment')} — the model explains parts of this demonstration, not all of it
        </p>
      ) : null}
      <div className="parse-rows" style={{ height: `${String(rows * ROW_PX + 4)}px` }}>
        {question ? (
          <div
            className="parse-question"
            data-testid="parse-question"
            data-state-span={`${String(question.state_span[0])}-${String(question.state_span[1])}`}
            style={{ left: left(question.time_span_ms[0]), width: width(question.time_span_ms[0], question.time_span_ms[1]) }}
            title={`The studio asks about ${spanText(question.time_span_ms)}`}
          />
        ) : null}
        {brackets.map((b) => {
          const { node } = b;
          const label = nodeLabel(node);
          const asked = question ? sameSpan(question.state_span, node.state_span) : false;
          const frames = node.labels?.length ? ` · ${node.labels.map((l) => `${l.frame} (${String(l.count)})`).join(', ')}` : '';
          return (
            <button
              key={b.key}
              type="button"
              className={`parse-node kind-${node.kind}${asked ? ' asked' : ''}${node.name ? '' : ' unlabelled'}`}
              data-testid="parse-node"
              data-kind={node.kind}
              data-state-span={`${String(node.state_span[0])}-${String(node.state_span[1])}`}
              data-confidence={node.confidence}
              data-row={b.row}
              style={{
                left: left(b.startMs),
                width: width(b.startMs, b.endMs),
                top: `${String(b.row * ROW_PX)}px`,
                opacity: confidenceOpacity(node.confidence),
              }}
              title={`${label} — ${spanText([b.startMs, b.endMs])}, states ${String(node.state_span[0])}–${String(node.state_span[1])} · ${percentText(node.confidence)} confident${frames}`}
              aria-label={`${label}, ${spanText([b.startMs, b.endMs])}, ${percentText(node.confidence)} confident`}
              onClick={() => {
                onSeek(b.startMs, b.endMs);
              }}
            >
              <span className="parse-label">{label}</span>
              <span className="parse-confidence">{percentText(node.confidence)}</span>
            </button>
          );
        })}
        <div className="parse-playhead" style={{ left: left(currentMs) }} aria-hidden="true" />
      </div>
      {brackets.length === 0 ? <p className="muted">Nothing at this granularity.</p> : null}
    </div>
  );
}
