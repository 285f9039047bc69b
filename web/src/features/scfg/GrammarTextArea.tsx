// The text of an SCFG action grammar with syntax colours, line numbers and
// the server's diagnostics: a plain textarea (so typing, undo and selection
// are the browser's own) over a highlighted copy of the same text, the
// problem ranges underlined, and the list of problems to jump to.
import { useId, useRef, type KeyboardEvent, type ReactNode } from 'react';
import { tokenizeLine } from './highlight';
import { type Diagnostic } from './api';

interface Props {
  id?: string;
  label: string;
  value: string;
  onChange: (v: string) => void;
  diagnostics: Diagnostic[];
  onSave?: () => void;
}

/**
 * Where column `column` (counted from 1 in characters, as the server counts)
 * is in a line as a UTF-16 offset, the unit of the DOM's selections.
 */
function offsetOf(line: string, column: number): number {
  let offset = 0;
  let seen = 1;
  for (const ch of line) {
    if (seen >= column) break;
    offset += ch.length;
    seen++;
  }
  return offset;
}

/** The worst severity among the diagnostics of each line, by line number. */
function severities(diagnostics: Diagnostic[]): Map<number, Diagnostic['severity']> {
  const out = new Map<number, Diagnostic['severity']>();
  for (const d of diagnostics) if (out.get(d.line) !== 'error') out.set(d.line, d.severity);
  return out;
}

/** One highlighted line: tokens cut where a diagnostic's range starts or ends. */
function HighlightedLine({ line, problems }: { line: string; problems: Diagnostic[] }) {
  const ranges = problems.map((d) => ({
    from: offsetOf(line, d.column),
    to: Math.max(offsetOf(line, d.end_column), offsetOf(line, d.column) + 1),
    severity: d.severity,
  }));
  const marked = (at: number) => {
    const hits = ranges.filter((r) => r.from <= at && at < r.to);
    return hits.some((r) => r.severity === 'error') ? 'error' : hits.length ? 'warning' : null;
  };
  const cuts = new Set(ranges.flatMap((r) => [r.from, r.to]));
  const pieces: ReactNode[] = [];
  let at = 0;
  tokenizeLine(line).forEach((token, t) => {
    const end = at + token.text.length;
    let from = at;
    for (let i = at + 1; i <= end; i++) {
      if (i < end && !cuts.has(i)) continue;
      const severity = marked(from);
      pieces.push(
        <span key={`${String(t)}-${String(from)}`} className={`tok-${token.kind}${severity ? ` diag diag-${severity}` : ''}`}>
          {token.text.slice(from - at, i - at)}
        </span>,
      );
      from = i;
    }
    at = end;
  });
  // A problem at or past the end of the line (a missing probability) gets a
  // space to underline; trailing spaces move nothing in unwrapped text.
  const beyond = ranges.filter((r) => r.from >= line.length);
  if (beyond.length) {
    const severity = beyond.some((r) => r.severity === 'error') ? 'error' : 'warning';
    pieces.push(<span key="end" className={`diag diag-${severity}`}> </span>);
  }
  return <>{pieces}</>;
}

export function GrammarTextArea({ id, label, value, onChange, diagnostics, onSave }: Props) {
  const ownId = useId();
  const textId = id ?? ownId;
  const listId = `${textId}-diagnostics`;
  const area = useRef<HTMLTextAreaElement>(null);
  const copy = useRef<HTMLPreElement>(null);
  const gutter = useRef<HTMLDivElement>(null);
  const lines = value.split('\n');
  const marks = severities(diagnostics);
  const hasError = diagnostics.some((d) => d.severity === 'error');

  // The copy and the gutter cannot scroll themselves: they follow the textarea.
  const syncScroll = () => {
    const a = area.current;
    if (!a) return;
    if (copy.current) {
      copy.current.scrollTop = a.scrollTop;
      copy.current.scrollLeft = a.scrollLeft;
    }
    if (gutter.current) gutter.current.scrollTop = a.scrollTop;
  };

  const jumpTo = (d: Diagnostic) => {
    const a = area.current;
    if (!a) return;
    const before = lines.slice(0, Math.max(0, d.line - 1)).reduce((n, l) => n + l.length + 1, 0);
    const at = Math.min(value.length, before + offsetOf(lines[d.line - 1] ?? '', d.column));
    a.focus({ preventScroll: true });
    a.setSelectionRange(at, at);
    // The caret's line a third of the way down the box, and the box in view:
    // a browser does not scroll to a caret set from code.
    const lineHeight = Number.parseFloat(getComputedStyle(a).lineHeight) || 20;
    a.scrollTop = Math.max(0, (d.line - 1) * lineHeight - a.clientHeight / 3);
    // (jsdom has no scrollIntoView.)
    if ('scrollIntoView' in a) a.scrollIntoView({ block: 'nearest' });
    syncScroll();
  };

  const onKeyDown = (e: KeyboardEvent<HTMLTextAreaElement>) => {
    if (onSave && (e.ctrlKey || e.metaKey) && e.key.toLowerCase() === 's') {
      e.preventDefault();
      onSave();
    }
  };

  return (
    <div className="scfg-editor">
      <label htmlFor={textId}>{label}</label>
      <div className="scfg-editor-frame">
        <div ref={gutter} className="scfg-gutter" aria-hidden="true">
          {lines.map((_, i) => {
            const severity = marks.get(i + 1);
            return (
              <div key={i} className={severity ? `gutter-${severity}` : undefined} data-line={i + 1}>
                {i + 1}
              </div>
            );
          })}
        </div>
        <div className="scfg-code">
          <pre ref={copy} className="scfg-highlight" aria-hidden="true">
            {lines.map((line, i) => (
              <span key={i} className="scfg-line">
                <HighlightedLine line={line} problems={diagnostics.filter((d) => d.line === i + 1)} />
                {'\n'}
              </span>
            ))}
          </pre>
          <textarea
            ref={area}
            id={textId}
            className="scfg-text"
            data-testid="grammar-text"
            rows={16}
            wrap="off"
            spellCheck={false}
            autoCapitalize="off"
            autoComplete="off"
            value={value}
            aria-invalid={hasError || undefined}
            aria-describedby={listId}
            onChange={(e) => {
              onChange(e.target.value);
            }}
            onScroll={syncScroll}
            onKeyDown={onKeyDown}
          />
        </div>
      </div>
      <div id={listId} className="scfg-diagnostics" aria-live="polite">
        {diagnostics.length === 0 ? (
          <p className="ok" data-testid="grammar-ok">
            No problems
          </p>
        ) : (
          <ul>
            {diagnostics.map((d, i) => (
              <li key={i} className={`diagnostic-${d.severity}`}>
                <span className="severity">{d.severity}</span>{' '}
                <button type="button" className="link" data-testid="grammar-diagnostic" data-severity={d.severity} onClick={() => { jumpTo(d); }}>
                  line {d.line}, column {d.column}: {d.message}
                </button>
              </li>
            ))}
          </ul>
        )}
      </div>
    </div>
  );
}
