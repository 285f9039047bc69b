// The waveform under the timeline: wavesurfer.js drawing the peaks the server
// computed, playing and seeking through the page's <video> (so the two never
// disagree about the time). Its width is the timeline's, so it zooms and
// scrolls with the tiers.
import { useEffect, useRef } from 'react';
import WaveSurfer from 'wavesurfer.js';

interface Props {
  media: HTMLVideoElement | null;
  peaks: number[];
  durationMs: number;
  widthPx: number;
}

export function Waveform({ media, peaks, durationMs, widthPx }: Props) {
  const container = useRef<HTMLDivElement>(null);
  useEffect(() => {
    if (!container.current || !media || peaks.length === 0 || durationMs <= 0) return;
    const ws = WaveSurfer.create({
      container: container.current,
      media,
      peaks: [peaks],
      duration: durationMs / 1000,
      height: 56,
      normalize: true,
      waveColor: '#90a4c8',
      progressColor: '#3b5b92',
      cursorColor: '#c53030',
      interact: true,
      fillParent: true,
      hideScrollbar: true,
      autoScroll: false,
      autoCenter: false,
    });
    return () => {
      ws.destroy();
    };
  }, [media, peaks, durationMs]);
  return <div ref={container} className="waveform" data-testid="waveform" style={{ width: `${String(widthPx)}px` }} />;
}
