// What the pages tell a teacher: lists searchable by name, a project's links
// to the methods it holds only, the breadcrumb naming the project, the
// history saying what changed (not ids), and every model on the models page
// with the λ it was learned with; a change without a name says so, and a
// first visit gets a tour. Each at a laptop's and a tablet's size.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { apiJson } from '../lib/server.mjs';
import { useStudio } from '../lib/studio.mjs';

const studio = useStudio();

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

const SIZES = [
  { width: 1280, height: 720 },
  { width: 768, height: 1024 },
];

async function open(browser, size) {
  const page = await browser.ctx.newPage();
  await page.setViewportSize(size);
  return page;
}

/** The studio as a first visit sees it: nothing remembered in the browser (the teacher's name, the tour put away). */
async function firstVisit(page, server) {
  await page.goto(server.baseUrl);
  await page.evaluate(() => {
    localStorage.clear();
  });
  await page.reload();
}

async function projectNamed(server, pattern) {
  const projects = await apiJson(server, 'GET', '/api/v1/projects');
  const p = projects.items.find((x) => pattern.test(x.name));
  assert.ok(p, `no project like ${String(pattern)} in ${projects.items.map((x) => x.name).join(', ')}`);
  return p;
}

for (const size of SIZES) {
  const at = `at ${String(size.width)}×${String(size.height)}`;

  test(`${at}: the lists search by name, and a project links to the methods it holds`, { timeout: 120_000 }, () =>
    studio.run(async ({ server, browser }) => {
      const cloth = await projectNamed(server, /T-shirt/i);
      const boxes = await projectNamed(server, /Box handling/);
      const glove = await projectNamed(server, /bottle/i);
      const page = await open(browser, size);
      try {
        await page.goto(server.baseUrl);
        await page.getByTestId('project-item').first().waitFor();
        await page.getByTestId('project-search').fill('bottle');
        await page.waitForFunction(() => document.querySelectorAll('[data-testid="project-item"]').length === 1);
        assert.match(await page.getByTestId('project-item').textContent(), /bottle/i);
        await page.getByTestId('project-search').fill('no such project anywhere');
        await page.getByTestId('project-none').waitFor();

        // Each sample links to its own methods' pages, not the others'.
        const links = async (project) => {
          await page.goto(`${server.baseUrl}/projects/${encodeURIComponent(project.id)}`);
          await page.getByTestId('demonstration-item').first().waitFor();
          await sleep(500); // the models and the streams behind the links
          return page.locator('.project-links a').evaluateAll((as) => as.map((a) => a.dataset.testid));
        };
        assert.deepEqual(await links(cloth), ['models-link']);
        assert.deepEqual(await links(boxes), ['models-link', 'grammar-link', 'confusion-page-link']);
        assert.deepEqual(await links(glove), ['models-link', 'taog-link']);

        // The demonstration list: by a part of one name.
        await page.goto(`${server.baseUrl}/projects/${encodeURIComponent(cloth.id)}`);
        await page.getByTestId('demonstration-item').first().waitFor();
        const all = await page.getByTestId('demonstration-item').count();
        const demos = await apiJson(server, 'GET', `/api/v1/projects/${encodeURIComponent(cloth.id)}/demonstrations`);
        const name = demos.items[0].name;
        const expected = demos.items.filter((d) => d.name.toLowerCase().includes(name.toLowerCase())).length;
        assert.ok(expected < all, 'the search narrows the list');
        await page.getByTestId('demonstration-search').fill(name);
        await page.waitForFunction((n) => document.querySelectorAll('[data-testid="demonstration-item"]').length === n, expected);
      } finally {
        await page.close();
      }
    }),
  );

  test(`${at}: the breadcrumb names the project and the history says what changed`, { timeout: 120_000 }, () =>
    studio.run(async ({ server, browser }) => {
      const cloth = await projectNamed(server, /T-shirt/i);
      const demos = await apiJson(server, 'GET', `/api/v1/projects/${encodeURIComponent(cloth.id)}/demonstrations`);
      const demo = demos.items[0];
      const made = await apiJson(server, 'POST', `/api/v1/demonstrations/${encodeURIComponent(demo.id)}/utterances`, {
        start_ms: 1000,
        end_ms: 2500,
        text: 'now the history test sleeve',
      });
      const page = await open(browser, size);
      try {
        await page.goto(`${server.baseUrl}/demonstrations/${encodeURIComponent(demo.id)}`);
        await page.getByTestId('breadcrumb-project').filter({ hasText: cloth.name }).waitFor();
        await page.getByTestId('event-history').locator('summary').click();
        const first = page.getByTestId('event-text').first();
        await first.waitFor();
        const text = await first.textContent();
        assert.match(text, /added utterance “now the history test sleeve” \(1\.0 s–2\.5 s\)/, text);
        assert.ok(!text.includes(made.id), 'no raw id');
      } finally {
        await page.close();
      }
    }),
  );

  test(`${at}: the models page lists every kind of model, with the λ each AoG was learned with`, { timeout: 240_000 }, () =>
    studio.run(async ({ server, browser }) => {
      const cloth = await projectNamed(server, /T-shirt/i);
      const boxes = await projectNamed(server, /Box handling/);
      const job = await apiJson(server, 'POST', '/api/v1/jobs', { kind: 'learn-aog', project_id: cloth.id, config: { lambda: 0.3 } });
      for (let i = 0; i < 240; i++) {
        const j = await apiJson(server, 'GET', `/api/v1/jobs/${job.id}`);
        if (j.status === 'succeeded') break;
        assert.ok(!['failed', 'cancelled'].includes(j.status), `learn-aog ${j.status}: ${j.error}`);
        await sleep(500);
      }
      const page = await open(browser, size);
      try {
        await page.goto(`${server.baseUrl}/projects/${encodeURIComponent(cloth.id)}/models`);
        await page.getByTestId('model-item').first().waitFor();
        assert.equal((await page.getByTestId('model-lambda').first().textContent()).trim(), '0.3');

        // The box project's action grammar is on its models page too, linked to the grammar page.
        await page.goto(`${server.baseUrl}/projects/${encodeURIComponent(boxes.id)}/models`);
        const other = page.locator('[data-testid="other-model"][data-kind="scfg"]').first();
        await other.waitFor();
        await other.getByRole('link').click();
        await page.getByTestId('grammar-text').waitFor();
        assert.match(page.url(), /\/grammar\?model=/);
      } finally {
        await page.close();
      }
    }),
  );

  test(`${at}: a change made without a name says it was saved as anonymous, until a name is typed`, { timeout: 120_000 }, () =>
    studio.run(async ({ server, browser }) => {
      const page = await open(browser, size);
      try {
        await firstVisit(page, server);
        await page.getByTestId('project-item').first().waitFor();
        assert.equal(await page.getByTestId('anonymous-note').count(), 0, 'nothing said before a change');
        await page.locator('#project-name').fill(`made anonymously ${at}`);
        await page.getByTestId('project-form').locator('button[type="submit"]').click();
        await page.getByTestId('anonymous-note').waitFor();
        await page.getByTestId('teacher-name').fill('Ada');
        await page.getByTestId('anonymous-note').waitFor({ state: 'detached' });
        await page.locator('#project-name').fill(`made by Ada ${at}`);
        await page.getByTestId('project-form').locator('button[type="submit"]').click();
        await page.getByTestId('project-item').filter({ hasText: `made by Ada ${at}` }).waitFor();
        assert.equal(await page.getByTestId('anonymous-note').count(), 0, 'a named change says nothing');
      } finally {
        await page.close();
      }
    }),
  );

  test(`${at}: a first visit gets a short tour of the sample, put away for good with "Got it"`, { timeout: 60_000 }, () =>
    studio.run(async ({ server, browser }) => {
      const page = await open(browser, size);
      try {
        await firstVisit(page, server);
        const tour = page.getByTestId('tour');
        await tour.waitFor();
        assert.match(await tour.textContent(), /Sample: T-shirt folding/);
        await tour.getByRole('link', { name: 'models page' }).click();
        await page.getByTestId('models-title').waitFor();
        await page.goto(server.baseUrl);
        await page.getByTestId('tour-done').click();
        await page.reload();
        await page.getByTestId('project-item').first().waitFor();
        assert.equal(await page.getByTestId('tour').count(), 0);
      } finally {
        await page.close();
      }
    }),
  );
}
