// Test inputs written into a fresh directory: a 6 s VP9 clip, a states CSV and a CSV transcript.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

export const TRANSCRIPT = [
  { start_ms: 0, end_ms: 1500, text: 'pick up the shirt', speaker: 'teacher' },
  { start_ms: 1500, end_ms: 3500, text: 'fold the left sleeve', speaker: 'teacher' },
  { start_ms: 3500, end_ms: 5500, text: 'fold the right sleeve', speaker: 'teacher' },
];

export function makeFixtures() {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'taskstudio-fixtures-'));
  const video = path.join(dir, 'clip.webm');
  execFileSync(
    'ffmpeg',
    ['-y', '-loglevel', 'error', '-f', 'lavfi', '-i', 'testsrc=duration=6:size=320x240:rate=25', '-c:v', 'libvpx-vp9', '-b:v', '200k', '-pix_fmt', 'yuv420p', video],
    { stdio: ['ignore', 'ignore', 'pipe'] },
  );
  const states = path.join(dir, 'states.csv');
  fs.writeFileSync(states, 't_ms,area,width\n0,1.0,0.50\n1500,0.8,0.45\n3000,0.6,0.40\n4500,0.5,0.30\n6000,0.4,0.25\n');
  const transcript = path.join(dir, 'transcript.csv');
  fs.writeFileSync(
    transcript,
    'start_ms,end_ms,text,speaker\n' + TRANSCRIPT.map((u) => `${u.start_ms},${u.end_ms},${u.text},${u.speaker}`).join('\n') + '\n',
  );
  return { dir, video, states, transcript, cleanup: () => fs.rmSync(dir, { recursive: true, force: true }) };
}
