// The Rerun web viewer on a demonstration's recording (the .rrd export), in an
// iframe. The viewer is 42 MB of wasm: nothing of it loads until the teacher
// asks. Before the iframe mounts, a HEAD of /rerun/index.html tells whether the
// server has the viewer at all; the iframe is the server's /rerun-embed.html,
// which starts the viewer on the recording and exposes it as
// `window.rerunHandle` (same origin), polled until a recording is open.
import { useEffect, useRef, useState } from 'react';
import { api, routes } from '../../api/client';

export const VIEWER_PATH = '/rerun/index.html';
export const EMBED_PATH = '/rerun-embed.html';
const POLL_MS = 500;

export type ViewerState = 'checking' | 'missing' | 'loading' | 'open';

/** What the status line says in each state. */
// eslint-disable-next-line react-refresh/only-export-components -- pure logic, tested
export function statusText(state: ViewerState): string {
  switch (state) {
    case 'checking':
    case 'loading':
      return 'Loading the viewer…';
    case 'open':
      return 'Recording open';
    case 'missing':
      return 'The Rerun viewer is not installed here (run make rerun-viewer)';
  }
}

/** The iframe's src: the viewer, told to open the demonstration's recording (an absolute URL). */
// eslint-disable-next-line react-refresh/only-export-components -- pure logic, tested
export function viewerSrc(origin: string, demonstrationId: string): string {
  const recording = origin + api.url(routes.getRecording, { id: demonstrationId });
  return `${EMBED_PATH}?url=${encodeURIComponent(recording)}`;
}

/**
 * The id of the recording the viewer in `win` has open, or null (no viewer
 * handle yet, no recording yet, or a window this page may not read).
 */
// eslint-disable-next-line react-refresh/only-export-components -- pure logic, tested
export function activeRecordingId(win: unknown): string | null {
  try {
    if (!win || typeof win !== 'object' || !('rerunHandle' in win)) return null;
    const handle: unknown = win.rerunHandle;
    if (!handle || typeof handle !== 'object' || !('get_active_recording_id' in handle)) return null;
    const get: unknown = handle.get_active_recording_id;
    if (typeof get !== 'function') return null;
    const id: unknown = get.call(handle);
    return typeof id === 'string' && id !== '' ? id : null;
  } catch {
    // A cross-origin window, or a viewer that is still starting.
    return null;
  }
}

/**
 * Reads `read()` now and every `intervalMs` until it gives a recording id, then
 * calls `onOpen` once and stops. Returns the function that stops it early.
 */
// eslint-disable-next-line react-refresh/only-export-components -- pure logic, tested
export function watchRecording(read: () => unknown, onOpen: (id: string) => void, intervalMs = POLL_MS): () => void {
  let timer: ReturnType<typeof setTimeout> | null = null;
  let stopped = false;
  const tick = () => {
    timer = null;
    if (stopped) return;
    const id = activeRecordingId(read());
    if (id !== null) {
      stopped = true;
      onOpen(id);
      return;
    }
    timer = setTimeout(tick, intervalMs);
  };
  tick();
  return () => {
    stopped = true;
    if (timer !== null) clearTimeout(timer);
  };
}

/** Whether the server has the viewer: false only when /rerun/index.html answers 404. */
// eslint-disable-next-line react-refresh/only-export-components -- pure logic, tested
export async function viewerInstalled(fetchFn: typeof fetch, signal?: AbortSignal): Promise<boolean> {
  let res = await fetchFn(VIEWER_PATH, { method: 'HEAD', signal });
  // A server that does not answer HEAD: ask with GET.
  if (res.status === 405) res = await fetchFn(VIEWER_PATH, { method: 'GET', signal });
  return res.status !== 404;
}

function ViewerFrame({ demonstrationId }: { demonstrationId: string }) {
  const frame = useRef<HTMLIFrameElement>(null);
  const [state, setState] = useState<ViewerState>('checking');
  const [loaded, setLoaded] = useState(false);

  useEffect(() => {
    const abort = new AbortController();
    viewerInstalled((input, init) => fetch(input, init), abort.signal).then(
      (installed) => {
        if (!abort.signal.aborted) setState(installed ? 'loading' : 'missing');
      },
      () => {
        // The check itself failed (network): try the viewer anyway.
        if (!abort.signal.aborted) setState('loading');
      },
    );
    return () => {
      abort.abort();
    };
  }, []);

  useEffect(() => {
    if (!loaded) return;
    return watchRecording(
      () => frame.current?.contentWindow,
      () => {
        setState('open');
      },
    );
  }, [loaded]);

  return (
    <>
      <p className="muted" role="status" data-testid="rerun-status" data-state={state}>
        {statusText(state)}
      </p>
      {state === 'loading' || state === 'open' ? (
        <iframe
          ref={frame}
          title="Rerun viewer"
          data-testid="rerun-viewer"
          src={viewerSrc(window.location.origin, demonstrationId)}
          style={{ width: '100%', height: '600px', border: 0, display: 'block' }}
          onLoad={() => {
            setLoaded(true);
          }}
        />
      ) : null}
    </>
  );
}

export function RerunViewer({ demonstrationId }: { demonstrationId: string }) {
  const [shown, setShown] = useState(false);
  return (
    <section className="card rerun" aria-label="Recording">
      <h2>Recording</h2>
      {shown ? (
        <>
          <button
            type="button"
            data-testid="rerun-hide"
            onClick={() => {
              setShown(false);
            }}
          >
            Hide recording
          </button>
          <ViewerFrame demonstrationId={demonstrationId} />
        </>
      ) : (
        <>
          <p className="muted">The streams, utterances and labels in the Rerun viewer (a large download).</p>
          <button
            type="button"
            data-testid="rerun-show"
            onClick={() => {
              setShown(true);
            }}
          >
            Show recording
          </button>
        </>
      )}
    </section>
  );
}
