// A demonstration with a joints stream (the flag robot, or with ten joints
// the bell robot) or a stream recorded
// from a meshcat client, replayed in meshcat's viewer at the page's time: the
// viewer holds the motion as a paused animation and this view seeks it
// whenever the time moves. Without a video, its own Play and slider move the
// page's time (Space plays or pauses).
import { useEffect, useRef, useState } from 'react';
import { api, type Demonstration } from '../../api/client';
import { useLoaded } from '../../shared/hooks/useLoaded';
import { usePlayback } from '../../shared/hooks/usePlayback';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { BELL_JOINTS } from './api';
import { replayStream, valuesAt } from './replay';

function secondsText(ms: number): string {
  return (ms / 1000).toFixed(1);
}

interface Props {
  demo: Demonstration;
  currentMs: number;
  onSeek: (ms: number) => void;
  /** Play, the slider and Space (where no video owns the page's time). */
  controls: boolean;
}

export function SceneReplay({ demo, currentMs, onSeek, controls }: Props) {
  const frame = useRef<HTMLIFrameElement>(null);
  const stream = replayStream(demo);
  const endMs = stream?.end_ms ?? 0;
  const [ready, setReady] = useState(false);
  const { playing, togglePlay, seek } = usePlayback({ currentMs, endMs, onSeek, spaceKey: controls });
  const isJoints = stream?.name === 'joints' && stream.kind !== 'meshcat_poses';
  const { data: joints, error } = useLoaded(isJoints ? () => api.getStream(demo.id, 'joints') : null, [demo.id, isJoints, stream?.n_samples]);

  // The viewer says when its animation has come; from then on it follows the time.
  useEffect(() => {
    const onMessage = (event: MessageEvent<{ source?: string; state?: string }>) => {
      if (event.source !== frame.current?.contentWindow || event.data.source !== 'meshcat-embed') return;
      if (event.data.state === 'replay-ready') setReady(true);
    };
    window.addEventListener('message', onMessage);
    return () => {
      window.removeEventListener('message', onMessage);
    };
  }, []);
  useEffect(() => {
    if (!ready) return;
    frame.current?.contentWindow?.postMessage({ source: 'taskstudio', seekMs: currentMs }, window.location.origin);
  }, [ready, currentMs]);

  if (!stream) return null;
  const row = joints ? valuesAt(joints, currentMs) : [];
  return (
    <section className="card scene-replay" data-testid="scene-replay" aria-labelledby="scene-replay-heading">
      <h2 id="scene-replay-heading">3D replay</h2>
      <ErrorMessage error={error} context="Loading the joints" />
      {controls ? (
        <div className="scene-replay-controls">
          <button type="button" data-testid="replay-play" aria-pressed={playing} onClick={togglePlay}>
            {playing ? 'Pause' : 'Play'}
          </button>
          <input
            type="range"
            min={0}
            max={Math.max(endMs, 1)}
            step={1}
            value={Math.min(currentMs, endMs)}
            aria-label="Replay time"
            data-testid="replay-time"
            onChange={(e) => {
              seek(Number(e.target.value));
            }}
          />
          <span className="muted">
            {secondsText(currentMs)} / {secondsText(endMs)} s · Space plays or pauses
          </span>
        </div>
      ) : null}
      <p className="muted robot-joints" data-testid="replay-readout">
        {joints ? (
          stream.dim === 2 * BELL_JOINTS.length ? (
            // The bell robot: each arm's shoulder pitch (the first of its five joints).
            <>
              left {BELL_JOINTS[0]} <output data-testid="replay-left">{(row[0] ?? 0).toFixed(2)}</output> right {BELL_JOINTS[0]}{' '}
              <output data-testid="replay-right">{(row[BELL_JOINTS.length] ?? 0).toFixed(2)}</output>
            </>
          ) : (
            <>
              left <output data-testid="replay-left">{(row[0] ?? 0).toFixed(2)}</output> right{' '}
              <output data-testid="replay-right">{(row[1] ?? 0).toFixed(2)}</output>
            </>
          )
        ) : stream.kind === 'meshcat_poses' ? (
          <>
            Recorded from a meshcat client: {stream.dim / 16} moving {stream.dim === 16 ? 'part' : 'parts'}, {stream.n_samples} samples.
          </>
        ) : null}
      </p>
      <iframe
        ref={frame}
        className="robot-scene"
        title="3D replay (meshcat)"
        src={`/meshcat-embed.html?demonstration=${encodeURIComponent(demo.id)}`}
        data-testid="replay-frame"
      />
    </section>
  );
}
