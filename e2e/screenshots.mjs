// The README's screenshots, taken from the real UI on the samples a fresh
// data directory loads (make screenshots; not a test): the projects page,
// a cloth demonstration in the editor, a learned And-Or graph, and a glove
// demonstration; and the editor, the graph and the correction dialogue at
// 1280×720 and 768×1024.
// Writes PNGs to docs/screenshots/.
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchBrowser } from './lib/browser.mjs';
import { apiJson, startServer } from './lib/server.mjs';

const out = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../docs/screenshots');
fs.mkdirSync(path.join(out, 'sizes'), { recursive: true });
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** Polls `get` until `ready(value)` holds, for up to `ms`. */
async function until(what, get, ready, ms = 180_000) {
  const end = Date.now() + ms;
  for (;;) {
    const value = await get();
    if (ready(value)) return value;
    if (Date.now() > end) throw new Error(`timed out waiting for ${what}`);
    await sleep(500);
  }
}

const server = await startServer();
const browser = await launchBrowser();
try {
  // The three samples load in the background after the server answers.
  const projects = await until(
    'the samples',
    () => apiJson(server, 'GET', '/api/v1/projects'),
    (p) => p.items.length >= 3,
  );
  const byName = (word) => {
    const p = projects.items.find((x) => x.name.toLowerCase().includes(word));
    if (!p) throw new Error(`no sample project named like ${word}: ${projects.items.map((x) => x.name).join(', ')}`);
    return p;
  };
  const cloth = byName('t-shirt');
  const glove = byName('bottle');
  const firstDemo = async (project) =>
    (await apiJson(server, 'GET', `/api/v1/projects/${project.id}/demonstrations?limit=1`)).items[0];

  // An And-Or graph learned from the cloth demonstrations, as a teacher would start it.
  const job = await apiJson(server, 'POST', '/api/v1/jobs', { kind: 'learn-aog', project_id: cloth.id });
  const done = await until(
    'the learning job',
    () => apiJson(server, 'GET', `/api/v1/jobs/${job.id}`),
    (j) => ['succeeded', 'failed', 'cancelled'].includes(j.status),
  );
  if (done.status !== 'succeeded') throw new Error(`learn-aog ${done.status}: ${done.error}`);

  const page = await browser.ctx.newPage();
  await page.setViewportSize({ width: 1280, height: 800 });
  const shoot = async (name, url) => {
    await page.goto(server.baseUrl + url);
    await page.waitForLoadState('networkidle');
    await sleep(1500); // the viewers and the graph layout settle
    await page.screenshot({ path: path.join(out, `${name}.png`) });
    console.log(`docs/screenshots/${name}.png  ${url}`);
  };
  // The correction dialogue beside its steps: the demonstration parsed with
  // the model (once), a dialogue started (or the open one), scrolled to.
  const shootDialogue = async (name, demoId, modelId) => {
    await page.goto(`${server.baseUrl}/demonstrations/${demoId}`);
    await page.getByTestId('parse-panel').waitFor();
    await page.getByTestId('parse-model').selectOption(modelId);
    await page.getByTestId('parse-granularity').selectOption('primitive');
    if ((await page.getByTestId('parse-node').count()) === 0) {
      await page.getByTestId('parse-start').click();
      await page.getByTestId('parse-node').first().waitFor({ timeout: 120_000 });
    }
    if ((await page.getByTestId('dialogue').count()) === 0) await page.getByTestId('dialogue-start').click();
    await page.locator('[data-testid="turn"][data-speaker="studio"]').first().waitFor();
    await page.getByTestId('dialogue-panel').scrollIntoViewIfNeeded();
    await sleep(1000);
    await page.screenshot({ path: path.join(out, `${name}.png`) });
    console.log(`docs/screenshots/${name}.png  the dialogue on /demonstrations/${demoId}`);
  };
  await shoot('projects', '/');
  await shoot('demonstration', `/demonstrations/${(await firstDemo(cloth)).id}`);
  await shoot('model', `/models/${done.model_id}`);
  await shoot('glove', `/demonstrations/${(await firstDemo(glove)).id}`);

  // The editor and the inspector at a laptop's and a tablet's size, so a
  // change of layout can be compared with these.
  for (const [width, height] of [
    [1280, 720],
    [768, 1024],
  ]) {
    await page.setViewportSize({ width, height });
    await shoot(`sizes/demonstration-${String(width)}x${String(height)}`, `/demonstrations/${(await firstDemo(cloth)).id}`);
    await shoot(`sizes/model-${String(width)}x${String(height)}`, `/models/${done.model_id}`);
    await shootDialogue(`sizes/dialogue-${String(width)}x${String(height)}`, (await firstDemo(cloth)).id, done.model_id);
  }
} finally {
  await browser.close();
  await server.stop();
}
