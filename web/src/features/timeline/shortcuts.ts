// Every keyboard shortcut of the timeline editor, in one table: the key
// handler reads it and the help overlay (`?`) lists it.

export type EditorAction =
  | 'play'
  | 'frame-back'
  | 'frame-forward'
  | 'second-back'
  | 'second-forward'
  | 'previous-segment'
  | 'next-segment'
  | 'segment'
  | 'delete'
  | 'split'
  | 'merge'
  | 'align'
  | 'undo'
  | 'redo'
  | 'zoom-in'
  | 'zoom-out'
  | 'help';

export interface Shortcut {
  action: EditorAction;
  keys: string;
  what: string;
}

export const SHORTCUTS: readonly Shortcut[] = [
  { action: 'play', keys: 'Space', what: 'play / pause' },
  { action: 'frame-back', keys: ',', what: 'one frame back' },
  { action: 'frame-forward', keys: '.', what: 'one frame forward' },
  { action: 'second-back', keys: '←', what: 'one second back' },
  { action: 'second-forward', keys: '→', what: 'one second forward' },
  { action: 'previous-segment', keys: '↑, or Shift+Tab once one is selected', what: 'select the previous utterance' },
  { action: 'next-segment', keys: '↓, or Tab once one is selected', what: 'select the next utterance' },
  { action: 'segment', keys: 'S', what: 'while playing: start, then end, a new utterance (minus the reaction lag)' },
  { action: 'delete', keys: 'Delete', what: 'delete the selected utterance' },
  { action: 'split', keys: 'X', what: 'split the selected utterance at the playhead' },
  { action: 'merge', keys: 'M', what: 'merge the selected utterance with the next' },
  { action: 'align', keys: 'A', what: 'align the selected utterance to the states it covers' },
  { action: 'undo', keys: 'Ctrl+Z', what: 'undo your last edit (also after a reload)' },
  { action: 'redo', keys: 'Ctrl+Shift+Z or Ctrl+Y', what: 'redo' },
  { action: 'zoom-in', keys: '+', what: 'zoom in' },
  { action: 'zoom-out', keys: '-', what: 'zoom out' },
  { action: 'help', keys: '? (Escape closes)', what: 'show or hide this list' },
];

type KeyLike = Pick<KeyboardEvent, 'key' | 'shiftKey' | 'altKey' | 'ctrlKey' | 'metaKey'>;

/** The editor action of a key press (focus outside text fields is checked by the caller). */
export function editorAction(e: KeyLike): EditorAction | null {
  const mod = e.ctrlKey || e.metaKey;
  if (mod) {
    const k = e.key.toLowerCase();
    if (k === 'z') return e.shiftKey ? 'redo' : 'undo';
    if (k === 'y') return 'redo';
    return null;
  }
  if (e.altKey) return null;
  switch (e.key) {
    case ' ':
      return 'play';
    case ',':
      return 'frame-back';
    case '.':
      return 'frame-forward';
    case 'ArrowLeft':
      return 'second-back';
    case 'ArrowRight':
      return 'second-forward';
    case 'ArrowUp':
      return 'previous-segment';
    case 'ArrowDown':
      return 'next-segment';
    case 'Tab':
      return e.shiftKey ? 'previous-segment' : 'next-segment';
    case 's':
    case 'S':
      return 'segment';
    case 'Delete':
    case 'Backspace':
      return 'delete';
    case 'x':
    case 'X':
      return 'split';
    case 'm':
    case 'M':
      return 'merge';
    case 'a':
    case 'A':
      return 'align';
    case '+':
    case '=':
      return 'zoom-in';
    case '-':
      return 'zoom-out';
    case '?':
      return 'help';
    default:
      return null;
  }
}
