import { useImperativeHandle, useRef, useState, type Ref } from 'react';

/** What the rest of the page (and later the timeline editor) may ask of the player. */
export interface PlayerHandle {
  seekMs: (ms: number) => void;
  step: (deltaMs: number) => void;
  togglePlay: () => void;
  currentMs: () => number;
  /** The <video> itself (the waveform plays and seeks through it). */
  element: () => HTMLVideoElement | null;
  isPlaying: () => boolean;
}

const PLAYBACK_RATES = [0.25, 0.5, 0.75, 1, 1.5, 2] as const;

interface Props {
  src: string;
  ref?: Ref<PlayerHandle>;
  /** Called once the <video> element exists, so the waveform can attach to it. */
  onElement?: (v: HTMLVideoElement | null) => void;
  /** Called with the current time whenever it changes (time updates, seeks). */
  onTimeChange?: (ms: number) => void;
}

export function VideoPlayer({ src, ref, onTimeChange, onElement }: Props) {
  const video = useRef<HTMLVideoElement>(null);
  const [currentMs, setCurrentMs] = useState(0);
  const [durationMs, setDurationMs] = useState<number | null>(null);
  const [rate, setRate] = useState(1);
  const [error, setError] = useState<string | null>(null);

  const report = () => {
    const v = video.current;
    if (!v) return;
    const ms = Math.round(v.currentTime * 1000);
    setCurrentMs(ms);
    onTimeChange?.(ms);
  };

  useImperativeHandle(
    ref,
    () => ({
      seekMs: (ms) => {
        const v = video.current;
        if (v) v.currentTime = Math.max(0, ms / 1000);
      },
      step: (deltaMs) => {
        const v = video.current;
        if (!v) return;
        const end = Number.isFinite(v.duration) ? v.duration : Infinity;
        v.currentTime = Math.min(end, Math.max(0, v.currentTime + deltaMs / 1000));
      },
      togglePlay: () => {
        const v = video.current;
        if (!v) return;
        if (v.paused || v.ended) {
          v.play().catch((e: unknown) => {
            setError(e instanceof Error ? e.message : String(e));
          });
        } else v.pause();
      },
      currentMs: () => Math.round((video.current?.currentTime ?? 0) * 1000),
      element: () => video.current,
      isPlaying: () => {
        const v = video.current;
        return v !== null && !v.paused && !v.ended;
      },
    }),
    [],
  );

  return (
    <section className="card player" aria-label="Video">
      <video
        ref={(el) => {
          video.current = el;
          onElement?.(el);
        }}
        data-testid="video"
        controls
        preload="metadata"
        src={src}
        onLoadedMetadata={(e) => {
          const d = e.currentTarget.duration;
          setDurationMs(Number.isFinite(d) ? Math.round(d * 1000) : null);
          e.currentTarget.playbackRate = rate;
          setError(null);
        }}
        onDurationChange={(e) => {
          const d = e.currentTarget.duration;
          setDurationMs(Number.isFinite(d) ? Math.round(d * 1000) : null);
        }}
        onTimeUpdate={report}
        onSeeked={report}
        onError={() => {
          const code = video.current?.error?.code;
          // 4: MEDIA_ERR_SRC_NOT_SUPPORTED, a format or codec this browser does not play.
          setError(
            code === 4
              ? 'this browser cannot play the video (its format or codec); convert it to MP4 (H.264) or WebM (VP9) and upload that'
              : `the video could not be loaded${code ? ` (media error ${code})` : ''}`,
          );
        }}
      />
      <div className="player-bar">
        <span>
          Time <output data-testid="current-ms">{currentMs}</output> ms / <span data-testid="duration-ms">{durationMs ?? '—'}</span> ms
        </span>
        <label htmlFor="playback-rate">Speed</label>
        <select
          id="playback-rate"
          value={rate}
          onChange={(e) => {
            const r = Number(e.target.value);
            setRate(r);
            if (video.current) video.current.playbackRate = r;
          }}
        >
          {PLAYBACK_RATES.map((r) => (
            <option key={r} value={r}>
              {r}×
            </option>
          ))}
        </select>
        <span className="muted hint">Space: play/pause · ←/→: 1 s · ,/.: 1 frame · ?: all keys</span>
      </div>
      {error ? (
        <p className="error" role="alert">
          {error}
        </p>
      ) : null}
    </section>
  );
}
