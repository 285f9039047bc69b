// The waveform above the tiers: wavesurfer.js drawing the peaks the server
// computed, playing and seeking through the page's <video> (so the two never
// disagree about the time). wavesurfer scrolls and zooms itself, drawing only
// the canvases in view, and is kept at the same zoom and scroll position as
// the tiers below it. Its colours are the colour scheme's.
import { useEffect, useRef } from 'react';
import WaveSurfer from 'wavesurfer.js';
import { themeColour, useColourScheme } from '../../shared/theme';

function waveColours() {
  return {
    waveColor: themeColour('--wave', '#90a4c8'),
    progressColor: themeColour('--wave-progress', '#3b5b92'),
    cursorColor: themeColour('--recording', '#c53030'),
  };
}

interface Props {
  media: HTMLVideoElement | null;
  peaks: number[];
  durationMs: number;
  pxPerSec: number;
  scrollLeft: number;
  /** The teacher scrolled the waveform itself (wheel, drag). */
  onScroll: (scrollLeft: number) => void;
}

export function Waveform({ media, peaks, durationMs, pxPerSec, scrollLeft, onScroll }: Props) {
  const container = useRef<HTMLDivElement>(null);
  const ws = useRef<WaveSurfer | null>(null);
  // Read inside the effects without re-creating wavesurfer when they change.
  const scrolled = useRef(onScroll);
  const zoom = useRef(pxPerSec);
  useEffect(() => {
    scrolled.current = onScroll;
    zoom.current = pxPerSec;
  });

  useEffect(() => {
    if (!container.current || !media || peaks.length === 0 || durationMs <= 0) return;
    const w = WaveSurfer.create({
      container: container.current,
      media,
      peaks: [peaks],
      duration: durationMs / 1000,
      height: 56,
      normalize: true,
      ...waveColours(),
      interact: true,
      fillParent: false,
      minPxPerSec: zoom.current,
      hideScrollbar: true,
      autoScroll: false,
      autoCenter: false,
    });
    w.on('scroll', (_start, _end, left) => {
      scrolled.current(left);
    });
    ws.current = w;
    return () => {
      ws.current = null;
      w.destroy();
    };
  }, [media, peaks, durationMs]);

  const scheme = useColourScheme();
  useEffect(() => {
    ws.current?.setOptions(waveColours());
  }, [scheme]);

  useEffect(() => {
    try {
      ws.current?.zoom(pxPerSec);
    } catch {
      // Not ready yet: the next zoom applies it.
    }
  }, [pxPerSec]);

  useEffect(() => {
    const w = ws.current;
    if (w && Math.abs(w.getScroll() - scrollLeft) > 1) w.setScroll(scrollLeft);
  }, [scrollLeft]);

  return <div ref={container} className="waveform" data-testid="waveform" />;
}
