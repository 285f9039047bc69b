import { describe, expect, it } from 'vitest';
import {
  TranscriptError,
  detectFormat,
  parseCsvRecords,
  parseCsvTranscript,
  parseTranscript,
  parseVttTimestamp,
  parseWebVtt,
} from './transcript';

function errorOf(f: () => unknown): TranscriptError {
  try {
    f();
  } catch (e) {
    if (e instanceof TranscriptError) return e;
    throw e;
  }
  throw new Error('expected a TranscriptError');
}

describe('WebVTT', () => {
  it('parses timestamps with and without hours', () => {
    expect(parseVttTimestamp('00:00:01.000')).toBe(1000);
    expect(parseVttTimestamp('01:02:03.456')).toBe(3723456);
    expect(parseVttTimestamp('02:03.456')).toBe(123456);
    expect(parseVttTimestamp('1:2:3.4')).toBeNull();
    expect(parseVttTimestamp('00:61:00.000')).toBeNull();
  });

  it('parses cues, identifiers, voices, notes and markup', () => {
    const vtt = [
      '\uFEFFWEBVTT - demo',
      'Kind: captions',
      '',
      'NOTE this is ignored',
      'and so is this',
      '',
      '1',
      '00:00:01.000 --> 00:00:02.500 align:start',
      '<v Alice>Fold the <b>left</b> sleeve</v>',
      '',
      '00:03.000 --> 00:04.000',
      'then the right',
      'one &amp; smooth it',
      '',
      '00:00:05.000 --> 00:00:06.000',
      '<v.loud Bob Smith>Done.',
      '',
    ].join('\r\n');
    expect(parseWebVtt(vtt)).toEqual([
      { start_ms: 1000, end_ms: 2500, text: 'Fold the left sleeve', speaker: 'Alice' },
      { start_ms: 3000, end_ms: 4000, text: 'then the right one & smooth it' },
      { start_ms: 5000, end_ms: 6000, text: 'Done.', speaker: 'Bob Smith' },
    ]);
  });

  it('names the line of a bad timestamp', () => {
    const e = errorOf(() => parseWebVtt('WEBVTT\n\n00:00:01.000 --> 00:00:0x.500\nhello\n'));
    expect(e.line).toBe(3);
    expect(e.message).toMatch(/line 3: malformed end time "00:00:0x.500"/);
  });

  it('names the line of a cue that ends before it starts', () => {
    const e = errorOf(() => parseWebVtt('WEBVTT\n\nid\n00:00:02.000 --> 00:00:01.000\nhello\n'));
    expect(e.line).toBe(4);
    expect(e.message).toMatch(/ends/);
  });

  it('rejects a missing header and a block without timing', () => {
    expect(errorOf(() => parseWebVtt('00:00:01.000 --> 00:00:02.000\nx')).line).toBe(1);
    expect(errorOf(() => parseWebVtt('WEBVTT\n\nfirst\nsecond\n')).line).toBe(3);
  });

  it('rejects a cue without text', () => {
    expect(errorOf(() => parseWebVtt('WEBVTT\n\n00:00:01.000 --> 00:00:02.000\n<v A></v>\n')).line).toBe(3);
  });
});

describe('CSV transcripts', () => {
  it('parses rows without a header', () => {
    expect(parseCsvTranscript('0,1000,grab the shirt\n1000,2500,"fold it, carefully",Alice\n')).toEqual([
      { start_ms: 0, end_ms: 1000, text: 'grab the shirt' },
      { start_ms: 1000, end_ms: 2500, text: 'fold it, carefully', speaker: 'Alice' },
    ]);
  });

  it('parses a header row, in any column order, and skips blank lines', () => {
    const csv = 'text,speaker,start_ms,end_ms\r\n\r\n"say ""hi""",Bob,10,20\r\n';
    expect(parseCsvTranscript(csv)).toEqual([{ start_ms: 10, end_ms: 20, text: 'say "hi"', speaker: 'Bob' }]);
  });

  it('keeps line numbers across quoted newlines', () => {
    const records = parseCsvRecords('a,"x\ny",b\nc,d,e\n');
    expect(records.map((r) => r.line)).toEqual([1, 3]);
    expect(records[0]?.fields).toEqual(['a', 'x\ny', 'b']);
  });

  it('names the line of a bad number', () => {
    const e = errorOf(() => parseCsvTranscript('start_ms,end_ms,text\n0,100,ok\n1.5,200,bad\n'));
    expect(e.line).toBe(3);
    expect(e.message).toMatch(/line 3: start_ms must be a whole number/);
  });

  it('names the line of end before start, empty text and wrong field counts', () => {
    expect(errorOf(() => parseCsvTranscript('100,50,x')).message).toMatch(/line 1: end_ms \(50\) is before/);
    expect(errorOf(() => parseCsvTranscript('0,1,ok\n0,1,  \n')).line).toBe(2);
    expect(errorOf(() => parseCsvTranscript('0,1\n')).message).toMatch(/at least 3 fields/);
    expect(errorOf(() => parseCsvTranscript('0,1,a,b,c\n')).message).toMatch(/at most 4 fields/);
  });

  it('rejects a header without the required columns and an unclosed quote', () => {
    expect(errorOf(() => parseCsvTranscript('begin,end,text\n0,1,x')).message).toMatch(/no "start_ms" column/);
    expect(errorOf(() => parseCsvTranscript('0,1,ok\n0,1,"open\n')).line).toBe(2);
  });
});

describe('format detection', () => {
  it('uses the extension, then the WEBVTT signature', () => {
    expect(detectFormat('anything', 'talk.VTT')).toBe('webvtt');
    expect(detectFormat('WEBVTT\n', 'talk.csv')).toBe('csv');
    expect(detectFormat('WEBVTT\n\n00:01.000 --> 00:02.000\nhi\n')).toBe('webvtt');
    expect(detectFormat('0,1,hi')).toBe('csv');
    expect(parseTranscript('WEBVTT\n\n00:01.000 --> 00:02.000\nhi\n', 'x.txt')).toEqual([
      { start_ms: 1000, end_ms: 2000, text: 'hi' },
    ]);
  });
});
