// The glove's 3D hand at the frame nearest the current time: three.js is
// loaded on first use (handThree.ts, a chunk of its own); without WebGL (jsdom,
// a locked-down browser) the view says so instead and the rest of the page
// works on.
import { useEffect, useRef, useState } from 'react';
import { boneColours, boneRgb, css, nearestFrame, palmForce } from './glove';
import type { HandRenderer } from './handThree';
import { type GloveChannels, type GloveHand } from './api';

interface Props {
  hand: GloveHand;
  force: GloveChannels;
  tMs: number[];
  currentMs: number;
}

/** Whether this browser can give a canvas a WebGL context (asked once, on a throwaway canvas). */
function hasWebGL(): boolean {
  try {
    const canvas = document.createElement('canvas');
    return Boolean(canvas.getContext('webgl2') ?? canvas.getContext('webgl'));
  } catch {
    return false;
  }
}

export function HandScene({ hand, force, tMs, currentMs }: Props) {
  const container = useRef<HTMLDivElement>(null);
  const renderer = useRef<HandRenderer | null>(null);
  const [ready, setReady] = useState(0);
  const [webgl] = useState(hasWebGL);
  const [failure, setFailure] = useState<string | null>(null);
  const frame = Math.min(nearestFrame(tMs, currentMs), Math.max(0, hand.points.length - 1));

  useEffect(() => {
    const el = container.current;
    if (!el || !webgl) return;
    let disposed = false;
    import('./handThree').then(
      (m) => {
        if (disposed) return;
        try {
          renderer.current = m.createHandRenderer(el, hand);
          setReady((n) => n + 1);
        } catch (e) {
          setFailure(`The 3D hand could not start: ${e instanceof Error ? e.message : String(e)}`);
        }
      },
      (e: unknown) => {
        if (!disposed) setFailure(`The 3D view did not load: ${e instanceof Error ? e.message : String(e)}`);
      },
    );
    return () => {
      disposed = true;
      renderer.current?.dispose();
      renderer.current = null;
    };
  }, [hand, webgl]);

  useEffect(() => {
    const points = hand.points[frame];
    if (!renderer.current || !points) return;
    renderer.current.show(points, boneColours(hand, force, frame), css(boneRgb(palmForce(hand, force, frame))));
  }, [hand, force, frame, ready]);

  return (
    <div className="glove-hand-wrap">
      <div
        ref={container}
        className="glove-hand"
        data-testid="glove-hand"
        data-frame={frame}
        role="img"
        aria-label={`The hand at frame ${String(frame + 1)} of ${String(hand.points.length)}; drag to turn, scroll to zoom`}
      >
        {webgl ? null : <p className="muted glove-hand-fallback">The 3D hand needs WebGL, which this browser does not offer.</p>}
        {failure ? <p className="muted glove-hand-fallback">{failure}</p> : null}
      </div>
      <p className="muted glove-hand-key">Bones: grey without force, orange to dark red with it; the wrist shows the mean palm force.</p>
    </div>
  );
}
