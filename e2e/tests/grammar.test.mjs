// Stochastic action grammars in the browser, on the box-handling sample:
// edit the grammar (a mistake shows as an error with its line and column;
// clicking it moves the caret there and scrolls to it; the disabled buttons
// say why), at a laptop's and a tablet's size; save a new version, recognise every
// demonstration as a job, read the confusion matrix with its X column, and
// see a demonstration's detectors, parsed path and action probabilities
// drawn in its timeline, and the dialogue saying what was learned.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { apiJson } from '../lib/server.mjs';
import { useStudio } from '../lib/studio.mjs';

const studio = useStudio();

const openGrammar = async (page, server, pid) => {
  await page.goto(`${server.baseUrl}/projects/${pid}`);
  await page.getByTestId('grammar-link').click();
  await page.getByTestId('grammar-version').waitFor();
  await page.waitForFunction(() => document.querySelector('[data-testid="grammar-text"]')?.value.includes('NEXTBOX'));
  await page.getByTestId('grammar-ok').waitFor();
  return page.getByTestId('grammar-text');
};

const boxesId = async (server) => {
  const projects = await apiJson(server, 'GET', '/api/v1/projects');
  const boxes = projects.items.find((p) => /Box handling/.test(p.name));
  assert.ok(boxes, `no box-handling sample in ${JSON.stringify(projects.items.map((p) => p.name))}`);
  return encodeURIComponent(boxes.id);
};

for (const size of [
  { width: 1280, height: 720 },
  { width: 768, height: 1024 },
]) {
  test(`at ${String(size.width)}×${String(size.height)} an error shows where it is, says why the buttons are off, and clicking it scrolls there`, { timeout: 120_000 }, () =>
    studio.run(async ({ server, browser }) => {
      const page = await browser.ctx.newPage();
      await page.setViewportSize(size);
      const editor = await openGrammar(page, server, await boxesId(server));
      const original = await editor.inputValue();
      // A mistake: an alternative without its probability, on a new last line.
      const lines = original.trimEnd().split('\n');
      await editor.fill(`${original.trimEnd()}\nOGONE -> ogone`);
      const problem = page.locator('[data-testid="grammar-diagnostic"][data-severity="error"]').first();
      await problem.waitFor();
      const text = await problem.textContent();
      assert.match(text, new RegExp(`line ${lines.length + 1}, column \\d+: .*probability`), text);
      assert.equal(await page.getByTestId('grammar-save').isDisabled(), true);
      await problem.click();
      const caret = await editor.evaluate((el) => el.value.slice(0, el.selectionStart).split('\n').length);
      assert.equal(caret, lines.length + 1, 'the caret is on the line with the error');
      // Why the buttons are off: the save waits for the errors, the jobs for a save.
      assert.match(await page.getByTestId('grammar-save-why').textContent(), /Fix the errors/);
      assert.match(await page.getByTestId('grammar-run-why').textContent(), /save it as a new version first/);
      assert.equal(await page.getByTestId('recognise-start').isDisabled(), true);

      // An error far down a long text: clicking it scrolls the editor to it.
      const padding = Array.from({ length: 80 }, (_, i) => `# comment ${String(i)}`).join('\n');
      await editor.fill(`${original.trimEnd()}\n${padding}\nOGONE -> ogone`);
      await page.locator('[data-testid="grammar-diagnostic"][data-severity="error"]').filter({ hasText: `line ${String(lines.length + 81)},` }).click();
      const scrolled = await editor.evaluate((el) => {
        const lineHeight = Number.parseFloat(getComputedStyle(el).lineHeight);
        const caretLine = el.value.slice(0, el.selectionStart).split('\n').length;
        const top = (caretLine - 1) * lineHeight;
        // What the teacher sees is the highlighted copy over the textarea: it must have followed.
        const copy = el.parentElement.querySelector('.scfg-highlight');
        const box = el.getBoundingClientRect();
        return {
          inView: top >= el.scrollTop && top < el.scrollTop + el.clientHeight,
          scrollTop: el.scrollTop,
          copyScrollTop: copy.scrollTop,
          onScreen: box.top < window.innerHeight && box.bottom > 0,
        };
      });
      assert.ok(scrolled.scrollTop > 0 && scrolled.inView, `the error's line is in view: ${JSON.stringify(scrolled)}`);
      assert.equal(scrolled.copyScrollTop, scrolled.scrollTop, 'the highlighted copy shows the same lines');
      assert.ok(scrolled.onScreen, 'the editor is on screen');
      await page.close();
    }),
  );
}

test('edit a grammar, recognise, read the confusion matrix and the timeline', { timeout: 240_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const pid = await boxesId(server);
    const page = await browser.ctx.newPage();

    // The sample's grammar is version 1.
    const editor = await openGrammar(page, server, pid);
    const original = await editor.inputValue();

    // An edit, saved as version 2.
    await editor.fill(`# Edited in the browser test.\n${original}`);
    await page.getByTestId('grammar-ok').waitFor();
    await page.getByTestId('grammar-save').click();
    await page.getByTestId('grammar-saved').filter({ hasText: 'version 2' }).waitFor();
    const models = await apiJson(server, 'GET', `/api/v1/models?project_id=${pid}`);
    const grammars = models.items.filter((m) => m.kind === 'scfg');
    assert.equal(grammars.length, 2);
    const v2 = grammars.find((m) => m.version === 2);
    assert.ok(v2.parent_id, 'version 2 revises version 1');

    // Recognition over every demonstration, as a job with a progress bar.
    await page.getByTestId('recognise-start').click();
    await page.locator('[data-testid="recognise-status"][data-status="succeeded"]').waitFor({ timeout: 180_000 });
    await page.getByTestId('association').first().waitFor();
    const learned = await page.getByTestId('association').first().textContent();
    assert.match(learned, /the \w+ object .* — (NEXTBOX|PLACE|DROP)/, learned);

    // The confusion matrix: every demonstration counted once, with X.
    await page.getByTestId('confusion-link').click();
    const table = page.getByTestId('confusion-table');
    await table.waitFor();
    const headers = await table.locator('th').allTextContents();
    assert.ok(headers.includes('X'), `headers ${JSON.stringify(headers)}`);
    const confusion = await apiJson(server, 'GET', `/api/v1/projects/${pid}/confusion?model_id=${encodeURIComponent(v2.id)}`);
    const total = confusion.rows.reduce((n, r) => n + r.total, 0);
    const demos = await apiJson(server, 'GET', `/api/v1/projects/${pid}/demonstrations?limit=200`);
    assert.equal(total, demos.items.length);
    assert.deepEqual(confusion.actions, ['DROP', 'PLACE', 'NEXTBOX']);
    const cells = await table.locator('td.diagonal').count();
    assert.ok(cells >= 1, 'the diagonal is marked');

    // One demonstration: its recognition drawn in the timeline.
    const demo = demos.items[0];
    await page.goto(`${server.baseUrl}/demonstrations/${encodeURIComponent(demo.id)}`);
    await page.getByTestId('recognition-summary').waitFor();
    const verdict = await page.getByTestId('recognition-verdict').textContent();
    assert.match(verdict, /Recognised as|Not recognised|No parse/);
    const tracks = page.getByTestId('tracks');
    await tracks.getByTestId('tier-detectors').waitFor();
    const segments = tracks.getByTestId('tier-path').locator('.path-segment');
    assert.ok((await segments.count()) >= 4, 'the parsed path has a run per phase');
    const first = await segments.first().getAttribute('data-terminal');
    assert.ok(['aobj', 'SKIP'].includes(first), `the path starts by approaching the object, not ${first}`);
    const lines2 = await tracks.getByTestId('tier-prefix').locator('polyline').count();
    assert.ok(lines2 >= 3, `one prefix line per action, got ${lines2}`);
    const path = await page.getByTestId('recognition-path').textContent();
    assert.match(path, /aobj .*contact .*abox/);

    // The dialogue says what the studio has learned about this object.
    const said = await page.getByTestId('dialogue-learned').textContent();
    assert.match(said, /(This looks like (DROP|PLACE|NEXTBOX)|I cannot tell)\. What I have learned: the \w+ object/, said);
  }));
