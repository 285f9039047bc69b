// One label tier of the glove view as a strip of segments on the view's time
// axis, which the teacher corrects: click a segment (or move with ←/→), then
// pick its label in the list or press 1–9 for e0–e8; each change is a PATCH
// with If-Match, then the labels reload. Ctrl+Z / Ctrl+Shift+Z undo and redo.
import { useRef, useState, type KeyboardEvent as ReactKeyboardEvent, type MouseEvent as ReactMouseEvent } from 'react';
import { api, ApiError, type Label } from '../../api/client';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { msOf, seconds, tierOptions, undoText, valueColour, xOf, type Axis } from './glove';

interface Props {
  demonstrationId: string;
  tier: string;
  /** This tier's labels, by start. */
  labels: Label[];
  /** Every non-event value the view shows, for the colours. */
  others: string[];
  axis: Axis;
  currentMs: number;
  /** The selected segment's label id when it is on this tier. */
  selectedId: string | null;
  onSelect: (id: string | null) => void;
  onSeek?: (ms: number) => void;
  /** After a change: reload the labels. */
  onChanged: () => unknown;
  /** What the last edit did, for the view's status line. */
  onStatus: (text: string) => void;
}

export function LabelTier({ demonstrationId, tier, labels, others, axis, currentMs, selectedId, onSelect, onSeek, onChanged, onStatus }: Props) {
  const strip = useRef<HTMLDivElement>(null);
  const [busy, setBusy] = useState(false);
  const [error, setError] = useState<unknown>(null);
  const index = labels.findIndex((l) => l.id === selectedId);
  const selected = index >= 0 ? labels[index] : undefined;
  const options = tierOptions(labels);

  const relabel = async (label: Label, value: string) => {
    if (value === label.value || busy) return;
    const n = labels.findIndex((l) => l.id === label.id) + 1;
    setBusy(true);
    setError(null);
    try {
      await api.updateLabel(label, { value });
      onStatus(`${tier}: segment ${String(n)} relabelled ${label.value} → ${value} (Ctrl+Z undoes)`);
    } catch (e) {
      if (e instanceof ApiError && e.isConflict) onStatus(`${tier}: segment ${String(n)} was changed elsewhere; reloaded.`);
      else setError(e);
    } finally {
      setBusy(false);
    }
    await onChanged();
  };

  const undo = async (direction: 'undo' | 'redo') => {
    setError(null);
    try {
      onStatus(undoText(direction, await api.undo(demonstrationId, direction)));
      await onChanged();
    } catch (e) {
      setError(e);
    }
  };

  const select = (i: number) => {
    const label = labels[i];
    if (!label) return;
    onSelect(label.id);
    onSeek?.(label.start);
  };

  const onKeyDown = (e: ReactKeyboardEvent) => {
    const mod = e.ctrlKey || e.metaKey;
    let handled = true;
    if (mod && e.key.toLowerCase() === 'z') void undo(e.shiftKey ? 'redo' : 'undo');
    else if (mod || e.altKey) handled = false;
    else if (/^[1-9]$/.test(e.key) && selected) void relabel(selected, `e${String(Number(e.key) - 1)}`);
    else if (e.key === 'ArrowRight') select(selected ? Math.min(labels.length - 1, index + 1) : 0);
    else if (e.key === 'ArrowLeft') select(selected ? Math.max(0, index - 1) : labels.length - 1);
    else if (e.key === 'Escape' && selected) onSelect(null);
    else handled = false;
    if (handled) {
      e.preventDefault();
      e.stopPropagation();
    }
  };

  const onSegment = (e: ReactMouseEvent, label: Label) => {
    onSelect(label.id);
    const left = strip.current?.getBoundingClientRect().left ?? 0;
    onSeek?.(Math.max(label.start, Math.min(label.end, msOf(axis, e.clientX - left))));
    strip.current?.focus();
  };

  return (
    <div className="glove-row glove-tier-row">
      <div className="glove-row-name" title={`Tier ${tier}`}>
        {tier}
      </div>
      <div
        ref={strip}
        className="glove-row-body glove-tier"
        data-testid={`glove-tier-${tier}`}
        role="listbox"
        aria-label={`${tier} segments: ←/→ move, 1–9 set e0–e8, Ctrl+Z undoes`}
        aria-activedescendant={selected ? `glove-seg-${selected.id}` : undefined}
        tabIndex={0}
        onKeyDown={onKeyDown}
      >
        {labels.map((l, i) => {
          const left = xOf(axis, l.start);
          const width = Math.max(2, xOf(axis, l.end) - left);
          const isSelected = l.id === selectedId;
          return (
            <div
              key={l.id}
              id={`glove-seg-${l.id}`}
              role="option"
              aria-selected={isSelected}
              className={`glove-segment${isSelected ? ' selected' : ''}`}
              data-testid="glove-segment"
              data-value={l.value}
              data-label-id={l.id}
              style={{ left: `${String(left)}px`, width: `${String(width)}px`, background: valueColour(l.value, others) }}
              title={`${tier} segment ${String(i + 1)}: ${l.value}, ${seconds(l.start)}–${seconds(l.end)} s`}
              onClick={(e) => {
                onSegment(e, l);
              }}
            >
              {width >= 22 ? l.value : null}
            </div>
          );
        })}
        <div className="glove-cursor" style={{ left: `${String(xOf(axis, currentMs))}px` }} aria-hidden="true" />
      </div>
      <div className="glove-row-side">
        {selected ? (
          <select
            aria-label="Label of the selected segment"
            value={selected.value}
            disabled={busy}
            onChange={(e) => {
              void relabel(selected, e.target.value);
            }}
          >
            {options.map((o) => (
              <option key={o} value={o}>
                {o}
              </option>
            ))}
          </select>
        ) : (
          <span className="muted">{labels.length} segments</span>
        )}
        <ErrorMessage error={error} context="Relabelling" testId="glove-tier-error" />
      </div>
    </div>
  );
}
