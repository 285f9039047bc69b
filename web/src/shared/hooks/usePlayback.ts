// Playing a view's time in real time: Play moves the page's time from where it
// is (or from 0 at the end) one animation frame at a time until `endMs`, and
// Space plays or pauses unless a control or a video's timeline takes the key.
import { useCallback, useEffect, useRef, useState } from 'react';
import { isTypingTarget } from '../keyboard';

interface Options {
  currentMs: number;
  endMs: number;
  onSeek: (ms: number) => void;
  /** Whether Space plays and pauses (off where another view owns the key). */
  spaceKey: boolean;
}

/**
 * `seek` moves the time and, while playing, the place playback goes on from
 * (a click on a slider or a heat map during play).
 */
export function usePlayback({ currentMs, endMs, onSeek, spaceKey }: Options) {
  const [playing, setPlaying] = useState(false);
  // Where playback is: the page's time when it starts, then advanced frame by frame.
  const position = useRef(currentMs);

  const seek = useCallback(
    (ms: number) => {
      position.current = ms;
      onSeek(ms);
    },
    [onSeek],
  );

  const togglePlay = useCallback(() => {
    if (!playing) position.current = currentMs >= endMs ? 0 : currentMs;
    setPlaying(!playing);
  }, [playing, currentMs, endMs]);

  useEffect(() => {
    if (!playing) return;
    let frame = 0;
    let last: number | null = null;
    const tick = (now: number) => {
      const next = position.current + (last === null ? 0 : now - last);
      last = now;
      if (next >= endMs) {
        seek(endMs);
        setPlaying(false);
        return;
      }
      seek(next);
      frame = requestAnimationFrame(tick);
    };
    frame = requestAnimationFrame(tick);
    return () => {
      cancelAnimationFrame(frame);
    };
  }, [playing, endMs, seek]);

  useEffect(() => {
    if (!spaceKey) return;
    const onKey = (e: KeyboardEvent) => {
      if (e.key !== ' ' || e.defaultPrevented || e.ctrlKey || e.metaKey || e.altKey || isTypingTarget(e.target)) return;
      e.preventDefault();
      togglePlay();
    };
    window.addEventListener('keydown', onKey);
    return () => {
      window.removeEventListener('keydown', onKey);
    };
  }, [spaceKey, togglePlay]);

  return { playing, togglePlay, seek };
}
