import { useEffect, type RefObject } from 'react';
import type { PlayerHandle } from '../components/VideoPlayer';
import { playerKeyAction } from '../keyboard';

/** Space toggles play, ←/→ step one second, unless focus is in a control. */
export function usePlayerKeys(player: RefObject<PlayerHandle | null>): void {
  useEffect(() => {
    const onKey = (e: KeyboardEvent) => {
      const action = playerKeyAction(e);
      const p = player.current;
      if (!action || !p) return;
      e.preventDefault();
      if (action.kind === 'toggle') p.togglePlay();
      else p.step(action.deltaMs);
    };
    window.addEventListener('keydown', onKey);
    return () => {
      window.removeEventListener('keydown', onKey);
    };
  }, [player]);
}
