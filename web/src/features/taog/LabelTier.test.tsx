// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen, waitFor } from '@testing-library/react';
import { useState } from 'react';
import { afterEach, describe, expect, it, vi } from 'vitest';
import type { Label } from '../../api/client';
import { labels } from './fixtures';
import { tierLabels } from './glove';
import { LabelTier } from './LabelTier';
import { mockFetch, must } from './testing';

afterEach(() => {
  cleanup();
  vi.unstubAllGlobals();
});

const events = tierLabels(labels, 'events');

function Harness({ onChanged, onSeek }: { onChanged: () => void; onSeek?: (ms: number) => void }) {
  const [selected, setSelected] = useState<string | null>(null);
  const [status, setStatus] = useState('');
  return (
    <>
      <LabelTier
        demonstrationId="d1"
        tier="events"
        labels={events}
        others={[]}
        axis={{ endMs: 1000, widthPx: 200 }}
        currentMs={0}
        selectedId={selected}
        onSelect={setSelected}
        onSeek={onSeek}
        onChanged={onChanged}
        onStatus={setStatus}
      />
      <p data-testid="status">{status}</p>
    </>
  );
}

function patched(id: string, value: string, revision: number): Label {
  const l = labels.find((x) => x.id === id);
  if (!l) throw new Error(id);
  return { ...l, value, revision: revision + 1 };
}

function segments(): HTMLElement[] {
  return screen.getAllByTestId('glove-segment');
}

describe('LabelTier', () => {
  it('draws a segment per label, placed on the axis, in colours by value', () => {
    render(<Harness onChanged={vi.fn()} />);
    expect(segments().map((s) => s.dataset.value)).toEqual(['e0', 'e1', 'e7']);
    expect(segments()[1]?.style.left).toBe('60px');
    expect(segments()[1]?.style.width).toBe('80px');
    expect(segments()[0]?.style.background).not.toBe(segments()[1]?.style.background);
    expect(screen.queryByLabelText('Label of the selected segment')).toBeNull();
  });

  it('relabels the selected segment through PATCH with If-Match, then reloads', async () => {
    const calls = mockFetch((method, path, body) =>
      method === 'PATCH' && path === '/api/v1/labels/E2' ? { body: patched('E2', (body as { value: string }).value, 4) } : undefined,
    );
    const onChanged = vi.fn();
    const onSeek = vi.fn();
    render(<Harness onChanged={onChanged} onSeek={onSeek} />);
    fireEvent.click(must(segments()[1]), { clientX: 100 });
    expect(onSeek).toHaveBeenLastCalledWith(500);
    expect(segments()[1]?.getAttribute('aria-selected')).toBe('true');
    const select = screen.getByLabelText<HTMLSelectElement>('Label of the selected segment');
    expect(select.value).toBe('e1');
    // The tier's values and e0..e7 (e7 is the largest seen).
    expect([...select.options].map((o) => o.value)).toEqual(['e0', 'e1', 'e2', 'e3', 'e4', 'e5', 'e6', 'e7']);
    fireEvent.change(select, { target: { value: 'e3' } });
    await waitFor(() => {
      expect(onChanged).toHaveBeenCalledTimes(1);
    });
    expect(calls).toHaveLength(1);
    expect(calls[0]?.method).toBe('PATCH');
    expect(calls[0]?.path).toBe('/api/v1/labels/E2');
    expect(calls[0]?.headers.get('If-Match')).toBe('"4"');
    expect(calls[0]?.body).toEqual({ value: 'e3' });
    expect(screen.getByTestId('status').textContent).toBe('events: segment 2 relabelled e1 → e3 (Ctrl+Z undoes)');
  });

  it('sets e0..e8 with the keys 1–9 and moves the selection with the arrows', async () => {
    const calls = mockFetch((method, path, body) => {
      const id = path.split('/').at(-1) ?? '';
      return method === 'PATCH' ? { body: patched(id, (body as { value: string }).value, 1) } : undefined;
    });
    const onChanged = vi.fn();
    render(<Harness onChanged={onChanged} />);
    const tier = screen.getByTestId('glove-tier-events');
    // Nothing selected: a digit does nothing; → selects the first segment.
    fireEvent.keyDown(tier, { key: '3' });
    expect(calls).toHaveLength(0);
    fireEvent.keyDown(tier, { key: 'ArrowRight' });
    expect(segments()[0]?.getAttribute('aria-selected')).toBe('true');
    fireEvent.keyDown(tier, { key: 'ArrowRight' });
    fireEvent.keyDown(tier, { key: 'ArrowRight' });
    fireEvent.keyDown(tier, { key: 'ArrowRight' });
    expect(segments()[2]?.getAttribute('aria-selected')).toBe('true');
    expect(tier.getAttribute('aria-activedescendant')).toBe('glove-seg-E3');
    fireEvent.keyDown(tier, { key: '9' });
    await waitFor(() => {
      expect(onChanged).toHaveBeenCalledTimes(1);
    });
    expect(calls[0]?.path).toBe('/api/v1/labels/E3');
    expect(calls[0]?.body).toEqual({ value: 'e8' });
    expect(calls[0]?.headers.get('If-Match')).toBe('"1"');
    fireEvent.keyDown(tier, { key: 'ArrowLeft' });
    fireEvent.keyDown(tier, { key: '1' });
    await waitFor(() => {
      expect(onChanged).toHaveBeenCalledTimes(2);
    });
    expect(calls[1]?.path).toBe('/api/v1/labels/E2');
    expect(calls[1]?.body).toEqual({ value: 'e0' });
    // The key for the value it already has sends nothing.
    fireEvent.keyDown(tier, { key: '2' });
    expect(calls).toHaveLength(2);
  });

  it('undoes with Ctrl+Z and redoes with Ctrl+Shift+Z', async () => {
    const report = { direction: 'undo', reversed_seq: 7, entity: 'label', entity_id: 'E2', action: 'update' };
    const calls = mockFetch((method, path) =>
      method === 'POST' && (path.endsWith('/undo') || path.endsWith('/redo')) ? { body: { done: true, report } } : undefined,
    );
    const onChanged = vi.fn();
    render(<Harness onChanged={onChanged} />);
    const tier = screen.getByTestId('glove-tier-events');
    fireEvent.keyDown(tier, { key: 'z', ctrlKey: true });
    await waitFor(() => {
      expect(onChanged).toHaveBeenCalledTimes(1);
    });
    expect(screen.getByTestId('status').textContent).toBe('Undid: label changed back.');
    fireEvent.keyDown(tier, { key: 'Z', ctrlKey: true, shiftKey: true });
    await waitFor(() => {
      expect(onChanged).toHaveBeenCalledTimes(2);
    });
    expect(calls.map((c) => `${c.method} ${c.path}`)).toEqual(['POST /api/v1/demonstrations/d1/undo', 'POST /api/v1/demonstrations/d1/redo']);
    expect(screen.getByTestId('status').textContent).toBe('Redid: label changed back.');
  });

  it('says so when the label changed elsewhere (412) and reloads', async () => {
    mockFetch((method) => (method === 'PATCH' ? { status: 412, body: { detail: 'stale', current_revision: 5 } } : undefined));
    const onChanged = vi.fn();
    render(<Harness onChanged={onChanged} />);
    fireEvent.click(must(segments()[0]));
    fireEvent.change(screen.getByLabelText('Label of the selected segment'), { target: { value: 'e2' } });
    await waitFor(() => {
      expect(onChanged).toHaveBeenCalledTimes(1);
    });
    expect(screen.getByTestId('status').textContent).toBe('events: segment 1 was changed elsewhere; reloaded.');
  });
});
