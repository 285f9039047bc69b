// Exports and the embedded Rerun viewer on the sample project: a demonstration's
// ELAN export is an ANNOTATION_DOCUMENT; the project page's export link points at
// the chosen format; "Show recording" opens the demonstration's .rrd in the Rerun
// web viewer (an iframe) and the status line says so once a recording is open.
// The viewer must be installed (make rerun-viewer): without it this test fails.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { apiJson } from '../lib/server.mjs';
import { useStudio } from '../lib/studio.mjs';

// The viewer is 42 MB of wasm: 15–20 s in headless Chromium, more on a busy machine.
const VIEWER_TIMEOUT_MS = 90_000;

const studio = useStudio();

test('export a demonstration and the project, open the recording in the Rerun viewer', { timeout: 240_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const viewer = await fetch(`${server.baseUrl}/rerun/index.html`);
    await viewer.arrayBuffer();
    assert.notEqual(
      viewer.status,
      404,
      'the Rerun web viewer is not installed: GET /rerun/index.html answered 404 (run make rerun-viewer, then rerun this test)',
    );
    assert.equal(viewer.status, 200, `GET /rerun/index.html answered ${viewer.status}`);

    const projects = await apiJson(server, 'GET', '/api/v1/projects');
    const sample = projects.items.find((p) => /Sample/.test(p.name));
    assert.ok(sample, `no project named like "Sample" in ${JSON.stringify(projects.items.map((p) => p.name))}`);
    const pid = encodeURIComponent(sample.id);
    const demos = await apiJson(server, 'GET', `/api/v1/projects/${pid}/demonstrations`);
    const demo = demos.items.find((d) => d.streams.some((s) => s.name === 'states')) ?? demos.items[0];
    assert.ok(demo, 'the sample project has a demonstration');
    const did = encodeURIComponent(demo.id);

    // The demonstration's ELAN export.
    const eaf = await fetch(`${server.baseUrl}/api/v1/demonstrations/${did}/export?format=eaf`);
    const eafText = await eaf.text();
    assert.equal(eaf.status, 200, `GET …/export?format=eaf → ${eaf.status}: ${eafText.slice(0, 500)}`);
    assert.match(eafText, /<ANNOTATION_DOCUMENT[\s>]/, `not an ELAN document: ${eafText.slice(0, 500)}`);
    assert.match(eaf.headers.get('content-disposition') ?? '', /attachment/);

    const page = await browser.ctx.newPage();

    // The project page's export menu: the link follows the chosen format.
    await page.goto(`${server.baseUrl}/projects/${pid}`);
    await page.getByTestId('project-title').filter({ hasText: sample.name }).waitFor();
    await page.getByTestId('export-format').selectOption('lerobot');
    const download = page.getByTestId('export-download');
    assert.equal(await download.getAttribute('href'), `/api/v1/projects/${pid}/export?format=lerobot`);
    assert.notEqual(await download.getAttribute('download'), null, 'the export link is a download');

    // The demonstration page: the viewer loads only when asked.
    await page.goto(`${server.baseUrl}/demonstrations/${did}`);
    await page.getByTestId('demonstration-title').filter({ hasText: demo.name }).waitFor();
    assert.equal(await page.getByTestId('rerun-viewer').count(), 0, 'the viewer is not mounted before "Show recording"');
    assert.equal(
      await page.getByTestId('export-download').getAttribute('href'),
      `/api/v1/demonstrations/${did}/export?format=eaf`,
    );
    await page.getByRole('button', { name: 'Show recording' }).click();
    const status = page.getByTestId('rerun-status');
    await status.waitFor();
    assert.doesNotMatch(await status.textContent(), /not installed/);

    const frame = page.getByTestId('rerun-viewer');
    await frame.waitFor({ timeout: 10_000 });
    const src = await frame.getAttribute('src');
    const viewerUrl = new URL(src, server.baseUrl);
    assert.equal(viewerUrl.pathname, '/rerun-embed.html');
    assert.equal(viewerUrl.searchParams.get('url'), `${server.baseUrl}/api/v1/demonstrations/${did}/recording.rrd`);

    try {
      await frame.contentFrame().locator('#the_canvas_id').waitFor({ state: 'visible', timeout: VIEWER_TIMEOUT_MS });
      await page
        .locator('[data-testid="rerun-status"]', { hasText: 'Recording open' })
        .waitFor({ timeout: VIEWER_TIMEOUT_MS });
    } catch (e) {
      // Say what the browser could draw with: the viewer needs WebGL2 or WebGPU.
      const gl = await page.evaluate(() => ({
        webgl2: Boolean(document.createElement('canvas').getContext('webgl2')),
        webgpu: 'gpu' in navigator,
      }));
      const said = await status.textContent().catch(() => '?');
      throw new Error(`the Rerun viewer did not open the recording (status "${said}", ${JSON.stringify(gl)}): ${e.message}`);
    }
    assert.equal(await status.textContent(), 'Recording open');

    // Hiding unmounts it.
    await page.getByRole('button', { name: 'Hide recording' }).click();
    await page.getByRole('button', { name: 'Show recording' }).waitFor();
    assert.equal(await page.getByTestId('rerun-viewer').count(), 0);
    await page.close();
  }),
);
