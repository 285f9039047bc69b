/** True when a key press belongs to the focused control (typing, choosing, pressing a button, the video's own controls). */
export function isTypingTarget(target: EventTarget | null): boolean {
  if (!target || typeof (target as Partial<Element>).tagName !== 'string') return false;
  const el = target as HTMLElement;
  if (el.isContentEditable) return true;
  const tag = el.tagName.toLowerCase();
  return tag === 'input' || tag === 'textarea' || tag === 'select' || tag === 'button' || tag === 'video' || tag === 'audio';
}

export type PlayerKeyAction = { kind: 'toggle' } | { kind: 'step'; deltaMs: number };

/** The player action of a key press on the demonstration page, or null when the key is not ours. */
export function playerKeyAction(e: Pick<KeyboardEvent, 'key' | 'target' | 'altKey' | 'ctrlKey' | 'metaKey'>): PlayerKeyAction | null {
  if (e.altKey || e.ctrlKey || e.metaKey || isTypingTarget(e.target)) return null;
  switch (e.key) {
    case ' ':
      return { kind: 'toggle' };
    case 'ArrowLeft':
      return { kind: 'step', deltaMs: -1000 };
    case 'ArrowRight':
      return { kind: 'step', deltaMs: 1000 };
    default:
      return null;
  }
}
