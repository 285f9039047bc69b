import { describe, expect, it } from 'vitest';
import { tokenizeLine } from './highlight';

const kinds = (line: string) => tokenizeLine(line).map((t) => `${t.kind}:${t.text}`);

describe('tokenizeLine', () => {
  it('tells every kind of token apart', () => {
    expect(kinds('AOBJ -> AOBJ aobj [0.5] | SKIP aobj [1/3] # repeats')).toEqual([
      'nonterminal:AOBJ', 'space: ', 'arrow:->', 'space: ', 'nonterminal:AOBJ', 'space: ', 'terminal:aobj', 'space: ',
      'probability:[0.5]', 'space: ', 'bar:|', 'space: ', 'skip:SKIP', 'space: ', 'terminal:aobj', 'space: ',
      'probability:[1/3]', 'space: ', 'comment:# repeats',
    ]);
  });

  it('reads every arrow, // comments and names with digits, _ and -', () => {
    expect(kinds('NEXT_BOX2=>h-leave⇒a→b')).toEqual(['nonterminal:NEXT_BOX2', 'arrow:=>', 'terminal:h-leave', 'arrow:⇒', 'terminal:a', 'arrow:→', 'terminal:b']);
    expect(kinds('  // all of it')).toEqual(['space:  ', 'comment:// all of it']);
  });

  it('ends a name at -> and calls mixed case, digits first and stray characters other', () => {
    expect(kinds('A->b')).toEqual(['nonterminal:A', 'arrow:->', 'terminal:b']);
    expect(kinds('Drop 2x _a ;;')).toEqual(['other:Drop', 'space: ', 'other:2x', 'space: ', 'other:_a', 'space: ', 'other:;;']);
    expect(kinds('SKIPPED SKIP')).toEqual(['nonterminal:SKIPPED', 'space: ', 'skip:SKIP']);
  });

  it('colours an unclosed probability to the end of the line', () => {
    expect(kinds('a [0.')).toEqual(['terminal:a', 'space: ', 'probability:[0.']);
  });

  it('gives the line back when its tokens are put together', () => {
    const lines = [
      '# DROP, as Table I gives it',
      'BEGIN ⇒ DROP [1.0]',
      '       | SKIP abox [0.1]   ',
      'X -> -- ->> ==> [ ] é ☃ 😀 \t',
      '',
      'a-->b//c',
    ];
    for (const line of lines) {
      const tokens = tokenizeLine(line);
      expect(tokens.map((t) => t.text).join('')).toBe(line);
      expect(tokens.every((t) => t.text.length > 0)).toBe(true);
    }
  });
});
