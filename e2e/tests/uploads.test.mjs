// Uploads are honest: a file that is not media is refused with a message
// when it is uploaded (not when the page plays it), and a video ffmpeg reads
// but browsers cannot play (MPEG-4 Part 2 in AVI) is kept with a notice that
// says so and how to convert it.
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { test } from 'node:test';
import { apiJson } from '../lib/server.mjs';
import { useStudio } from '../lib/studio.mjs';

const studio = useStudio();

for (const size of [
  { width: 1280, height: 720 },
  { width: 768, height: 1024 },
]) {
  test(`at ${String(size.width)}×${String(size.height)} a text file named .webm is refused at upload, with a message`, { timeout: 120_000 }, () =>
    studio.run(async ({ server, browser }) => {
      const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'uploads-'));
      const fake = path.join(dir, 'notes.webm');
      fs.writeFileSync(fake, 'these are my notes, not a video\n'.repeat(50));
      const project = await apiJson(server, 'POST', '/api/v1/projects', { name: `uploads at ${String(size.width)}` });
      const page = await browser.ctx.newPage();
      await page.setViewportSize(size);
      try {
        await page.goto(`${server.baseUrl}/projects/${encodeURIComponent(project.id)}`);
        await page.locator('#demo-name').fill('not a video');
        await page.locator('#demo-video').setInputFiles(fake);
        await page.getByTestId('upload-submit').click();
        const error = page.getByTestId('upload-error');
        await error.waitFor();
        assert.match(await error.textContent(), /ffprobe cannot read|no video stream|not/i);
        const demos = await apiJson(server, 'GET', `/api/v1/projects/${encodeURIComponent(project.id)}/demonstrations`);
        assert.ok(demos.items.every((d) => !d.video), 'nothing was stored as its video');
      } finally {
        await page.close();
      }
    }),
  );
}

test('a video browsers cannot play is kept, and the page says so', { timeout: 120_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'uploads-'));
    const avi = path.join(dir, 'clip.avi');
    execFileSync('ffmpeg', ['-loglevel', 'error', '-f', 'lavfi', '-i', 'testsrc=duration=2:size=160x120:rate=10', '-c:v', 'mpeg4', '-y', avi]);
    const project = await apiJson(server, 'POST', '/api/v1/projects', { name: 'avi' });
    const demo = await apiJson(server, 'POST', `/api/v1/projects/${encodeURIComponent(project.id)}/demonstrations`, { name: 'an AVI' });
    const res = await fetch(`${server.baseUrl}/api/v1/demonstrations/${encodeURIComponent(demo.id)}/media/video`, {
      method: 'PUT',
      headers: { 'Content-Type': 'video/x-msvideo' },
      body: fs.readFileSync(avi),
    });
    const text = await res.text();
    assert.equal(res.status, 200, text);
    const stored = JSON.parse(text);
    assert.equal(stored.video.probe.browser_playable, false);
    assert.equal(stored.video.probe.video_codec, 'mpeg4');
    // The samples' videos play: no false alarm.
    const projects = await apiJson(server, 'GET', '/api/v1/projects');
    const cloth = projects.items.find((p) => /T-shirt/i.test(p.name));
    const sample = (await apiJson(server, 'GET', `/api/v1/projects/${encodeURIComponent(cloth.id)}/demonstrations`)).items[0];
    assert.equal(sample.video.probe.browser_playable, true, JSON.stringify(sample.video.probe));
    const page = await browser.ctx.newPage();
    try {
      await page.goto(`${server.baseUrl}/demonstrations/${encodeURIComponent(demo.id)}`);
      const notice = page.getByTestId('video-unplayable');
      await notice.waitFor();
      assert.match(await notice.textContent(), /Browsers cannot play this video \(mpeg4\).*ffmpeg/s);
    } finally {
      await page.close();
    }
  }),
);
