// Splits one line of an SCFG action grammar (the syntax of the paper's Table I,
// as backend/learn/src/grammar/scfg.rs reads it) into coloured tokens for the
// editor. Lossless: the tokens' texts put together give the line back, so the
// highlighted copy lines up character for character with the textarea.

export type TokenKind = 'nonterminal' | 'terminal' | 'skip' | 'arrow' | 'bar' | 'probability' | 'comment' | 'space' | 'other';

export interface Token {
  kind: TokenKind;
  text: string;
}

const ARROWS = ['->', '=>', '⇒', '→'];
const NAME_CHAR = /[A-Za-z0-9_-]/;
const SPACE = /\s/;

/** What a name is: the server tells nonterminals from terminals by case alone. */
function nameKind(name: string): TokenKind {
  if (name === 'SKIP') return 'skip';
  if (/^[A-Z]/.test(name) && !/[a-z]/.test(name)) return 'nonterminal';
  if (/^[a-z]/.test(name)) return 'terminal';
  return 'other';
}

export function tokenizeLine(line: string): Token[] {
  const out: Token[] = [];
  // Runs of unknown characters become one token, not one per character.
  const push = (kind: TokenKind, text: string) => {
    const last = out[out.length - 1];
    if (kind === 'other' && last?.kind === 'other') last.text += text;
    else out.push({ kind, text });
  };
  let i = 0;
  while (i < line.length) {
    const rest = line.slice(i);
    const c = line.charAt(i);
    const arrow = ARROWS.find((a) => rest.startsWith(a));
    if (c === '#' || rest.startsWith('//')) {
      push('comment', rest);
      break;
    } else if (arrow) {
      push('arrow', arrow);
      i += arrow.length;
    } else if (SPACE.test(c)) {
      let j = i;
      while (j < line.length && SPACE.test(line.charAt(j))) j++;
      push('space', line.slice(i, j));
      i = j;
    } else if (c === '|') {
      push('bar', c);
      i += 1;
    } else if (c === '[') {
      // Unclosed while typing: colour the rest as the probability being written.
      const close = line.indexOf(']', i);
      const end = close < 0 ? line.length : close + 1;
      push('probability', line.slice(i, end));
      i = end;
    } else if (NAME_CHAR.test(c)) {
      let j = i;
      while (j < line.length && NAME_CHAR.test(line.charAt(j)) && !line.startsWith('->', j)) j++;
      const name = line.slice(i, j);
      push(nameKind(name), name);
      i = j;
    } else {
      // One UTF-16 unit at a time is fine: surrogate halves rejoin in the run.
      push('other', c);
      i += 1;
    }
  }
  return out;
}
