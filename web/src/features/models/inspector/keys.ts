// The inspector's keyboard: "f" fits the graph, "+" and "-" zoom, "/"
// focuses the search, Escape clears the selection. Keys typed into a text field are left alone
// (buttons, e.g. the node list's, still pass them on).
import { isTextEntry } from '../../../shared/keyboard';

export { isTextEntry };

export type InspectorCommand = 'fit' | 'zoom-in' | 'zoom-out' | 'search' | 'clear';

interface KeyLike {
  key: string;
  target: EventTarget | null;
  ctrlKey?: boolean;
  metaKey?: boolean;
  altKey?: boolean;
}

/** The command a key press means, or null. */
export function inspectorCommand(e: KeyLike): InspectorCommand | null {
  if (e.ctrlKey || e.metaKey || e.altKey || isTextEntry(e.target)) return null;
  if (e.key === 'f' || e.key === 'F') return 'fit';
  if (e.key === '+' || e.key === '=') return 'zoom-in';
  if (e.key === '-' || e.key === '_') return 'zoom-out';
  if (e.key === '/') return 'search';
  if (e.key === 'Escape') return 'clear';
  return null;
}
