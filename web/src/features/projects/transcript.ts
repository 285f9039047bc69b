// Transcript files parsed in the browser before anything is sent to the server:
// WebVTT (cues, optional `<v Speaker>` voice tag) and CSV `start_ms,end_ms,text[,speaker]`
// with an optional header row. Errors name the 1-based line.

export interface TranscriptCue {
  start_ms: number;
  end_ms: number;
  text: string;
  speaker?: string;
}

export type TranscriptFormat = 'webvtt' | 'csv';

export class TranscriptError extends Error {
  readonly line: number;
  constructor(line: number, message: string) {
    super(`line ${line}: ${message}`);
    this.name = 'TranscriptError';
    this.line = line;
  }
}

function stripBom(text: string): string {
  return text.startsWith('\uFEFF') ? text.slice(1) : text;
}

export function detectFormat(text: string, filename?: string): TranscriptFormat {
  const lower = filename?.toLowerCase() ?? '';
  if (lower.endsWith('.vtt')) return 'webvtt';
  if (lower.endsWith('.csv')) return 'csv';
  return /^WEBVTT(?:[ \t]|$)/.test(stripBom(text).split(/\r\n|\r|\n/, 1)[0] ?? '') ? 'webvtt' : 'csv';
}

export function parseTranscript(text: string, filename?: string): TranscriptCue[] {
  return detectFormat(text, filename) === 'webvtt' ? parseWebVtt(text) : parseCsvTranscript(text);
}

// ---------------------------------------------------------------- WebVTT

const TIMESTAMP = /^(?:(\d+):)?([0-5]\d):([0-5]\d)\.(\d{3})$/;

/** `HH:MM:SS.mmm` or `MM:SS.mmm` → milliseconds, or null when malformed. */
export function parseVttTimestamp(s: string): number | null {
  const m = TIMESTAMP.exec(s);
  if (!m) return null;
  const [, h, min, sec, ms] = m;
  return ((Number(h ?? 0) * 60 + Number(min)) * 60 + Number(sec)) * 1000 + Number(ms);
}

const ENTITIES: Record<string, string> = {
  amp: '&',
  lt: '<',
  gt: '>',
  quot: '"',
  apos: "'",
  nbsp: '\u00A0',
  lrm: '\u200E',
  rlm: '\u200F',
};

function decodeEntities(s: string): string {
  return s.replace(/&(#x[0-9a-f]+|#\d+|[a-z]+);/gi, (whole, name: string) => {
    if (name.startsWith('#x') || name.startsWith('#X')) return String.fromCodePoint(parseInt(name.slice(2), 16));
    if (name.startsWith('#')) return String.fromCodePoint(parseInt(name.slice(1), 10));
    return ENTITIES[name.toLowerCase()] ?? whole;
  });
}

/** The cue text without markup, and the first `<v Speaker>` voice, if any. */
export function parseCuePayload(payload: string): { text: string; speaker?: string } {
  let speaker: string | undefined;
  const withoutTags = payload.replace(/<([^>]*)>/g, (_, tag: string) => {
    const voice = /^v(?:\.[^\s>]*)?[ \t]+([^>]+)$/.exec(tag);
    if (voice && speaker === undefined) speaker = decodeEntities(voice[1]?.trim() ?? '');
    return '';
  });
  const text = decodeEntities(withoutTags).replace(/\s+/g, ' ').trim();
  return speaker ? { text, speaker } : { text };
}

export function parseWebVtt(input: string): TranscriptCue[] {
  const lines = stripBom(input).split(/\r\n|\r|\n/);
  if (!/^WEBVTT(?:[ \t]|$)/.test(lines[0] ?? '')) {
    throw new TranscriptError(1, 'a WebVTT file must start with "WEBVTT"');
  }
  const cues: TranscriptCue[] = [];
  let i = 1;
  // The header block runs to the first blank line.
  while (i < lines.length && (lines[i] ?? '').trim() !== '') i++;
  while (i < lines.length) {
    while (i < lines.length && (lines[i] ?? '').trim() === '') i++;
    if (i >= lines.length) break;
    const blockStart = i;
    const block: string[] = [];
    while (i < lines.length && (lines[i] ?? '').trim() !== '') block.push(lines[i++] ?? '');
    const first = block[0] ?? '';
    if (/^(NOTE|STYLE|REGION)(?:[ \t]|$)/.test(first)) continue;
    let timingIndex = 0;
    if (!first.includes('-->')) {
      timingIndex = 1; // a cue identifier
      if (!(block[1] ?? '').includes('-->')) {
        throw new TranscriptError(blockStart + 1, `expected a cue timing line "00:00:01.000 --> 00:00:02.500", got "${first}"`);
      }
    }
    const lineNo = blockStart + timingIndex + 1;
    const timing = block[timingIndex] ?? '';
    const m = /^\s*(\S+)[ \t]+-->[ \t]+(\S+)(?:[ \t].*)?$/.exec(timing);
    if (!m) throw new TranscriptError(lineNo, `malformed cue timing "${timing}"`);
    const start = parseVttTimestamp(m[1] ?? '');
    if (start === null) throw new TranscriptError(lineNo, `malformed start time "${m[1] ?? ''}" (expected HH:MM:SS.mmm)`);
    const end = parseVttTimestamp(m[2] ?? '');
    if (end === null) throw new TranscriptError(lineNo, `malformed end time "${m[2] ?? ''}" (expected HH:MM:SS.mmm)`);
    if (end < start) throw new TranscriptError(lineNo, `the cue ends (${end} ms) before it starts (${start} ms)`);
    const payload = block.slice(timingIndex + 1).join('\n');
    const { text, speaker } = parseCuePayload(payload);
    if (text === '') throw new TranscriptError(lineNo, 'the cue has no text');
    cues.push(speaker ? { start_ms: start, end_ms: end, text, speaker } : { start_ms: start, end_ms: end, text });
  }
  return cues;
}

// ---------------------------------------------------------------- CSV

/** RFC 4180 records with the 1-based line each starts on (quoted fields may hold commas, `""` and newlines). */
export function parseCsvRecords(input: string): { line: number; fields: string[] }[] {
  const text = stripBom(input);
  const records: { line: number; fields: string[] }[] = [];
  let fields: string[] = [];
  let field = '';
  let line = 1;
  let recordLine = 1;
  let inQuotes = false;
  let quotedField = false;
  let i = 0;
  const endRecord = () => {
    fields.push(field);
    if (!(fields.length === 1 && fields[0]?.trim() === '' && !quotedField)) {
      records.push({ line: recordLine, fields });
    }
    fields = [];
    field = '';
    quotedField = false;
  };
  while (i < text.length) {
    const c = text.charAt(i);
    if (inQuotes) {
      if (c === '"') {
        if (text[i + 1] === '"') {
          field += '"';
          i += 2;
          continue;
        }
        inQuotes = false;
        i++;
        continue;
      }
      if (c === '\n' || (c === '\r' && text[i + 1] !== '\n')) line++;
      field += c;
      i++;
      continue;
    }
    if (c === '"' && field.trim() === '') {
      inQuotes = true;
      quotedField = true;
      field = '';
      i++;
    } else if (c === ',') {
      fields.push(field);
      field = '';
      i++;
    } else if (c === '\r' || c === '\n') {
      endRecord();
      i += c === '\r' && text[i + 1] === '\n' ? 2 : 1;
      line++;
      recordLine = line;
    } else {
      field += c;
      i++;
    }
  }
  if (inQuotes) throw new TranscriptError(recordLine, 'a quoted field is never closed');
  if (field !== '' || fields.length > 0 || quotedField) endRecord();
  return records;
}

const COLUMNS = ['start_ms', 'end_ms', 'text', 'speaker'] as const;
type Column = (typeof COLUMNS)[number];

function parseMs(value: string, line: number, column: string): number {
  const v = value.trim();
  if (!/^\d+$/.test(v)) throw new TranscriptError(line, `${column} must be a whole number of milliseconds, got "${value}"`);
  return Number(v);
}

export function parseCsvTranscript(input: string): TranscriptCue[] {
  const records = parseCsvRecords(input);
  if (records.length === 0) return [];
  // Columns by position unless the first row is a header (its first field is not a number).
  let order: (Column | null)[] = [...COLUMNS];
  let body = records;
  const first = records[0];
  if (first && !/^\s*\d+\s*$/.test(first.fields[0] ?? '')) {
    order = first.fields.map((f) => {
      const name = f.trim().toLowerCase();
      return (COLUMNS as readonly string[]).includes(name) ? (name as Column) : null;
    });
    for (const required of ['start_ms', 'end_ms', 'text'] as const) {
      if (!order.includes(required)) {
        throw new TranscriptError(first.line, `the header row has no "${required}" column (expected start_ms,end_ms,text[,speaker])`);
      }
    }
    body = records.slice(1);
  }
  return body.map(({ line, fields }) => {
    const needed = Math.max(order.indexOf('start_ms'), order.indexOf('end_ms'), order.indexOf('text')) + 1;
    if (fields.length < needed) {
      throw new TranscriptError(line, `expected at least ${needed} fields (start_ms,end_ms,text[,speaker]), got ${fields.length}`);
    }
    if (fields.length > order.length) {
      throw new TranscriptError(line, `expected at most ${order.length} fields, got ${fields.length} (quote text that contains commas)`);
    }
    const get = (c: Column): string | undefined => {
      const idx = order.indexOf(c);
      return idx < 0 ? undefined : fields[idx];
    };
    const start = parseMs(get('start_ms') ?? '', line, 'start_ms');
    const end = parseMs(get('end_ms') ?? '', line, 'end_ms');
    if (end < start) throw new TranscriptError(line, `end_ms (${end}) is before start_ms (${start})`);
    const text = (get('text') ?? '').trim();
    if (text === '') throw new TranscriptError(line, 'the text is empty');
    const speaker = get('speaker')?.trim();
    return speaker ? { start_ms: start, end_ms: end, text, speaker } : { start_ms: start, end_ms: end, text };
  });
}
