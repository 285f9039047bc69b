// Which key presses belong to the focused control rather than to the page's shortcuts.

function tagOf(target: EventTarget | null): string | null {
  const tag = (target as Partial<Element> | null)?.tagName;
  return typeof tag === 'string' ? tag.toLowerCase() : null;
}

/** True when a key press is typing into a field (a text input, text area, select or editable text). */
export function isTextEntry(target: EventTarget | null): boolean {
  const tag = tagOf(target);
  if (tag === null) return false;
  return (target as HTMLElement).isContentEditable || tag === 'input' || tag === 'textarea' || tag === 'select';
}

/** True when a key press belongs to the focused control (typing, choosing, pressing a button, the video's own controls). */
export function isTypingTarget(target: EventTarget | null): boolean {
  const tag = tagOf(target);
  return isTextEntry(target) || tag === 'button' || tag === 'video' || tag === 'audio';
}
