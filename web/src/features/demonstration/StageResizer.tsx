// The handle under the video: drag it (or focus it and press ↑/↓) to make the
// video shorter or taller; the height is remembered in this browser.
import { useRef, type KeyboardEvent, type PointerEvent } from 'react';
import { clampVideo, MAX_VIDEO_PX, MIN_VIDEO_PX, saveVideoHeight } from './layoutPrefs';

const STEP_PX = 40;

interface Props {
  heightPx: number;
  onChange: (px: number) => void;
}

export function StageResizer({ heightPx, onChange }: Props) {
  const drag = useRef<{ y: number; h: number } | null>(null);
  const set = (px: number) => {
    const h = clampVideo(px);
    onChange(h);
    saveVideoHeight(h);
  };
  const down = (e: PointerEvent<HTMLDivElement>) => {
    if (e.button !== 0) return;
    e.currentTarget.setPointerCapture(e.pointerId);
    drag.current = { y: e.clientY, h: heightPx };
  };
  const move = (e: PointerEvent<HTMLDivElement>) => {
    if (drag.current) set(drag.current.h + e.clientY - drag.current.y);
  };
  const up = (e: PointerEvent<HTMLDivElement>) => {
    e.currentTarget.releasePointerCapture(e.pointerId);
    drag.current = null;
  };
  const key = (e: KeyboardEvent<HTMLDivElement>) => {
    if (e.key === 'ArrowUp' || e.key === 'ArrowDown') {
      e.preventDefault();
      e.stopPropagation();
      set(heightPx + (e.key === 'ArrowDown' ? STEP_PX : -STEP_PX));
    }
  };
  return (
    <div
      className="stage-resizer"
      role="separator"
      aria-orientation="horizontal"
      aria-label="Video height (drag, or ↑ and ↓)"
      aria-valuemin={MIN_VIDEO_PX}
      aria-valuemax={MAX_VIDEO_PX}
      aria-valuenow={heightPx}
      tabIndex={0}
      data-testid="video-resizer"
      onPointerDown={down}
      onPointerMove={move}
      onPointerUp={up}
      onKeyDown={key}
    />
  );
}
