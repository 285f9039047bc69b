// Measures the timeline editor on a long demonstration (make bench; not a
// test): a 30-minute video with 1,000 utterances and 5,000 key states.
// Prints how long the page takes until the editor shows every utterance,
// and the longest main-thread task (long-task observer) during a scripted
// zoom and scroll. Goal: open in under 1 s, no task over 50 ms.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { launchBrowser } from '../lib/browser.mjs';
import { apiJson, startServer } from '../lib/server.mjs';

const MINUTES = 30;
const UTTERANCES = 1000;
const STATES = 5000;
const durationMs = MINUTES * 60_000;

const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'taskstudio-bench-'));
const video = path.join(dir, 'long.webm');
process.stdout.write(`encoding a ${MINUTES}-minute clip… `);
execFileSync('ffmpeg', [
  '-y', '-loglevel', 'error',
  '-f', 'lavfi', '-i', `testsrc=size=160x120:rate=5:duration=${MINUTES * 60}`,
  '-f', 'lavfi', '-i', `sine=frequency=300:sample_rate=8000:duration=${MINUTES * 60}`,
  '-c:v', 'libvpx-vp9', '-deadline', 'realtime', '-cpu-used', '8', '-b:v', '20k', '-g', '50',
  '-c:a', 'libopus', '-b:a', '8k', video,
]);
console.log('done');

process.env.TASKSTUDIO_NO_SAMPLE = 'true';
const server = await startServer();
const browser = await launchBrowser();
try {
  const project = await apiJson(server, 'POST', '/api/v1/projects', { name: 'Long demonstration', description: '' });
  const demo = await apiJson(server, 'POST', `/api/v1/projects/${project.id}/demonstrations`, { name: '30 minutes', teacher: 'bench' });
  const base = `${server.baseUrl}/api/v1/demonstrations/${demo.id}`;
  const put = await fetch(`${base}/media/video`, { method: 'PUT', headers: { 'content-type': 'video/webm' }, body: fs.readFileSync(video) });
  if (!put.ok) throw new Error(`upload: ${put.status} ${await put.text()}`);
  const csv = ['t_ms,a,b', ...Array.from({ length: STATES }, (_, i) => `${Math.round(((i + 0.5) * durationMs) / STATES)},${i % 7},${i % 11}`)].join('\n');
  const stream = await fetch(`${base}/streams/states?kind=states`, { method: 'PUT', headers: { 'content-type': 'text/csv' }, body: csv });
  if (!stream.ok) throw new Error(`states: ${stream.status} ${await stream.text()}`);
  const clock = (ms) => {
    const h = Math.floor(ms / 3_600_000);
    const m = Math.floor((ms % 3_600_000) / 60_000);
    const s = Math.floor((ms % 60_000) / 1000);
    return `${String(h).padStart(2, '0')}:${String(m).padStart(2, '0')}:${String(s).padStart(2, '0')}.${String(ms % 1000).padStart(3, '0')}`;
  };
  const step = durationMs / UTTERANCES;
  const vtt = ['WEBVTT', ...Array.from({ length: UTTERANCES }, (_, i) => `\n${clock(Math.round(i * step))} --> ${clock(Math.round(i * step + step * 0.6))}\nfold the ${i % 2 ? 'left' : 'right'} sleeve to the middle`)].join('\n');
  const imported = await fetch(`${base}/transcripts?format=vtt`, { method: 'POST', body: vtt });
  if (!imported.ok) throw new Error(`transcript: ${imported.status} ${await imported.text()}`);

  const page = await browser.ctx.newPage();
  await page.setViewportSize({ width: 1400, height: 1000 });
  await page.addInitScript(() => {
    window.__longTasks = [];
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) window.__longTasks.push({ start: e.startTime, duration: e.duration });
    }).observe({ type: 'longtask', buffered: true });
  });
  const opened = Date.now();
  await page.goto(`${server.baseUrl}/demonstrations/${demo.id}`);
  // Open: the list holds every utterance and the timeline has drawn its view.
  await page.waitForFunction(
    (n) => document.querySelectorAll('[data-testid="utterance-row"]').length >= n && document.querySelectorAll('[data-testid="utterance-block"], [data-testid="utterance-coverage"]').length > 0,
    UTTERANCES,
    { timeout: 60_000 },
  );
  const openMs = Date.now() - opened;
  // The waveform arrives after: its peaks are fetched, then wavesurfer draws them.
  await page.waitForFunction(
    () => [...document.querySelectorAll('[data-testid="waveform"] *')].some((el) => el.shadowRoot?.querySelector('canvas')),
    null,
    { timeout: 60_000 },
  );
  const waveformMs = Date.now() - opened;
  await page.waitForTimeout(500);
  const loadTasks = await page.evaluate(() => window.__longTasks.splice(0));
  // Zoom in five times, then scroll along the whole recording in 20 steps.
  await page.locator('h1').click();
  for (let i = 0; i < 5; i++) {
    await page.keyboard.press('+');
    await page.waitForTimeout(100);
  }
  await page.waitForTimeout(300);
  const zoomTasks = await page.evaluate(() => window.__longTasks.splice(0));
  const width = await page.evaluate(() => document.querySelector('.timeline-scroll').scrollWidth);
  for (let i = 1; i <= 20; i++) {
    await page.evaluate((x) => {
      document.querySelector('.timeline-scroll').scrollLeft = x;
    }, (width * i) / 20);
    await page.waitForTimeout(50);
  }
  await page.waitForTimeout(300);
  const scrollTasks = await page.evaluate(() => window.__longTasks.splice(0));
  const interactTasks = [...zoomTasks, ...scrollTasks];
  // Open again: now the waveform comes from the server's cache.
  const reopened = Date.now();
  await page.reload();
  await page.waitForFunction(
    () => [...document.querySelectorAll('[data-testid="waveform"] *')].some((el) => el.shadowRoot?.querySelector('canvas')),
    null,
    { timeout: 60_000 },
  );
  const cachedWaveformMs = Date.now() - reopened;
  const longest = (tasks) => (tasks.length ? Math.max(...tasks.map((t) => t.duration)) : 0);
  console.log(`\n## Timeline editor on a long demonstration (headless Chromium)\n`);
  console.log(`${MINUTES}-minute video, ${UTTERANCES} utterances, ${STATES} key states.\n`);
  console.log('| measurement | value | goal |');
  console.log('|---|---|---|');
  console.log(`| open: navigation until all utterances are listed and the timeline is drawn | ${openMs} ms | < 1000 ms |`);
  console.log(`| … until the waveform is drawn too (first open, audio decoded now) | ${waveformMs} ms | — |`);
  console.log(`| … the same on a second open (peaks cached) | ${cachedWaveformMs} ms | — |`);
  console.log(`| long tasks while opening, waveform included (count, longest) | ${loadTasks.length}, ${longest(loadTasks).toFixed(0)} ms | — |`);
  console.log(`| longest task during zoom ×5 and scroll ×20 | ${longest(interactTasks).toFixed(0)} ms (${interactTasks.length} over 50 ms) | ≤ 50 ms |`);
  console.log(`| … of which zooming: longest, count over 50 ms | ${longest(zoomTasks).toFixed(0)} ms, ${zoomTasks.length} | — |`);
  console.log(`| … of which scrolling: longest, count over 50 ms | ${longest(scrollTasks).toFixed(0)} ms, ${scrollTasks.length} | — |`);
  await page.close();
} finally {
  await browser.close();
  await server.stop();
  fs.rmSync(dir, { recursive: true, force: true });
}
