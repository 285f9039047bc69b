// How the studio looks to the browser's colour preference and to the
// keyboard, at a laptop's and a tablet's size: with a dark preference the
// projects, project, demonstration (video and glove) and inspector pages are
// dark and every text on them readable; with a light one they keep today's
// light colours; and whatever Tab reaches shows a focus ring that stands out
// from what is around it, in both schemes.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { videoDuration } from '../lib/harness.mjs';
import { apiJson } from '../lib/server.mjs';
import { useStudio } from '../lib/studio.mjs';

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** Polls the project list until the three samples (loaded in the background) are in. */
async function sampleProjects(server) {
  for (let i = 0; i < 240; i++) {
    const projects = await apiJson(server, 'GET', '/api/v1/projects');
    const find = (re) => projects.items.find((p) => re.test(p.name));
    if (find(/Sample/) && find(/T-shirt/i) && find(/Glove/)) return { sample: find(/Sample/), cloth: find(/T-shirt/i), glove: find(/Glove/) };
    await sleep(500);
  }
  throw new Error('the sample projects did not load');
}

async function firstDemonstration(server, project, withVideo) {
  const demos = await apiJson(server, 'GET', `/api/v1/projects/${encodeURIComponent(project.id)}/demonstrations?limit=50`);
  return withVideo ? demos.items.find((d) => d.video) : demos.items[0];
}

async function learnGraph(server, projectId) {
  const job = await apiJson(server, 'POST', '/api/v1/jobs', { kind: 'learn-aog', project_id: projectId, config: {} });
  for (let i = 0; i < 360; i++) {
    const j = await apiJson(server, 'GET', `/api/v1/jobs/${job.id}`);
    if (j.status === 'succeeded') return j.model_id;
    assert.ok(!['failed', 'cancelled'].includes(j.status), `learn-aog ${j.status}: ${j.error}`);
    await sleep(500);
  }
  throw new Error('learn-aog did not finish');
}

const studio = useStudio({
  setUp: async (s) => {
    const { sample, cloth, glove } = await sampleProjects(s.server);
    s.sample = sample;
    s.demo = await firstDemonstration(s.server, sample, true);
    s.gloveDemo = await firstDemonstration(s.server, glove, false);
    s.modelId = await learnGraph(s.server, cloth.id);
  },
});

/**
 * Colour arithmetic run in the page (WCAG 2 relative luminance and contrast),
 * and what is behind an element: its own and its ancestors' backgrounds,
 * composited down to the first opaque one (null where a gradient or an image
 * is among them, or an inline style colours it: a data colour, not the theme's).
 */
function installColourTools() {
  const parse = (s) => {
    const m = /rgba?\(([^)]+)\)/.exec(s);
    if (!m) return null;
    const [r, g, b, a = 1] = m[1].split(/[\s,/]+/).filter(Boolean).map(Number);
    return [r, g, b, a];
  };
  const channel = (c) => {
    const v = c / 255;
    return v <= 0.03928 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4;
  };
  const luminance = ([r, g, b]) => 0.2126 * channel(r) + 0.7152 * channel(g) + 0.0722 * channel(b);
  const contrast = (x, y) => {
    const [hi, lo] = [luminance(x), luminance(y)].sort((p, q) => q - p);
    return (hi + 0.05) / (lo + 0.05);
  };
  const over = ([r, g, b, a], [R, G, B]) => [r * a + R * (1 - a), g * a + G * (1 - a), b * a + B * (1 - a), 1];
  const backdrop = (el) => {
    const layers = [];
    for (let node = el; node; node = node.parentElement) {
      const cs = getComputedStyle(node);
      if (cs.backgroundImage !== 'none' || node.style?.background || node.style?.backgroundColor) return null;
      const c = parse(cs.backgroundColor);
      if (c && c[3] > 0) layers.push(c);
      if (c && c[3] >= 1) break;
    }
    const bottom = layers.pop();
    if (!bottom || bottom[3] < 1) return null;
    return layers.reduceRight((under, layer) => over(layer, under), bottom);
  };
  const describe = (el) => `${el.tagName.toLowerCase()}${el.id ? `#${el.id}` : ''}${[...el.classList].map((c) => `.${c}`).join('')}${el.dataset.testid ? `[${el.dataset.testid}]` : ''}`;
  const visible = (el) => {
    const r = el.getBoundingClientRect();
    if (r.width < 1 || r.height < 1) return false;
    for (let n = el; n; n = n.parentElement) {
      const cs = getComputedStyle(n);
      if (cs.visibility === 'hidden' || cs.display === 'none' || Number(cs.opacity) < 1) return false;
      if (n.classList.contains('visually-hidden') || n.matches(':disabled')) return false;
    }
    return true;
  };

  window.colourTools = {
    parse,
    luminance,
    contrast,
    backdrop,
    /** The page's background and text colour: what the body shows. */
    page() {
      const bg = backdrop(document.body);
      const fg = parse(getComputedStyle(document.body).color);
      return { bg, fg, bgLuminance: luminance(bg), contrast: contrast(fg, bg) };
    },
    /** Every visible element with text of its own whose colour contrasts less than `min` with what is behind it. */
    unreadable(min) {
      const out = [];
      for (const el of document.body.querySelectorAll('*')) {
        if (el.closest('svg, canvas, video, option')) continue;
        const text = [...el.childNodes].filter((n) => n.nodeType === Node.TEXT_NODE).map((n) => n.textContent.trim()).join(' ');
        if (!text || !visible(el)) continue;
        const bg = backdrop(el);
        const fg = parse(getComputedStyle(el).color);
        // Transparent text is meant unseen (the grammar editor's textarea, under its highlighted copy).
        if (!bg || !fg || fg[3] === 0) continue;
        const ratio = contrast(over(fg, bg), bg);
        if (ratio < min) out.push(`${describe(el)} "${text.slice(0, 30)}": ${ratio.toFixed(2)} (${getComputedStyle(el).color} on rgb(${bg.slice(0, 3).map(Math.round).join(', ')}))`);
      }
      return out;
    },
    /** Every visible box whose own background is nearly white: a light panel left in a dark page. */
    lightBoxes() {
      const out = [];
      for (const el of document.body.querySelectorAll('*')) {
        if (el.closest('svg, canvas, video') || el.style.background || el.style.backgroundColor) continue;
        const c = parse(getComputedStyle(el).backgroundColor);
        if (!c || c[3] < 0.5 || !visible(el)) continue;
        if (luminance(c) > 0.6) out.push(`${describe(el)}: ${getComputedStyle(el).backgroundColor}`);
      }
      return out;
    },
    /** The focused element (inside a shadow root too) and its focus ring against what lies around it. */
    focusRing() {
      let el = document.activeElement;
      while (el?.shadowRoot?.activeElement) el = el.shadowRoot.activeElement;
      if (!el || el === document.body) return null;
      // In a video's own controls (its user-agent shadow root) the browser draws the rings.
      if (el.matches('video, audio') && !el.matches(':focus')) return { what: `${describe(el)} controls`, native: true };
      const cs = getComputedStyle(el);
      const inside = parseFloat(cs.outlineOffset) < 0;
      const around = backdrop(inside ? el : (el.parentElement ?? el));
      const ring = parse(cs.outlineColor);
      return {
        what: describe(el),
        style: cs.outlineStyle,
        width: parseFloat(cs.outlineWidth),
        contrast: around && ring ? contrast(ring, around) : null,
      };
    },
  };
}

/**
 * Once an utterance is selected, the timeline takes Tab on the page itself
 * for "next segment" (see the last test). To walk the browser's own focus
 * order whatever is selected, a capture listener keeps Tab from the page's
 * handlers.
 */
function keepTabForFocus() {
  window.addEventListener(
    'keydown',
    (e) => {
      if (e.key === 'Tab') e.stopImmediatePropagation();
    },
    true,
  );
}

async function openPage(browser, size, scheme, { keepTab = false } = {}) {
  const page = await browser.ctx.newPage();
  await page.addInitScript(installColourTools);
  if (keepTab) await page.addInitScript(keepTabForFocus);
  await page.setViewportSize(size);
  await page.emulateMedia({ colorScheme: scheme });
  return page;
}

/** The pages checked, each with how to tell it has drawn what matters. */
function pages({ server, sample, demo, gloveDemo, modelId }) {
  return [
    {
      name: 'the projects page',
      url: '/',
      ready: (page) => page.getByTestId('project-item').first().waitFor(),
    },
    {
      name: 'a project page',
      url: `/projects/${encodeURIComponent(sample.id)}`,
      ready: (page) => page.locator('h1').filter({ hasText: /Sample/ }).waitFor(),
    },
    {
      name: 'a demonstration page',
      url: `/demonstrations/${encodeURIComponent(demo.id)}`,
      ready: async (page) => {
        await page.getByTestId('timeline').waitFor();
        await videoDuration(page);
        await page.getByTestId('utterance-block').first().waitFor();
      },
    },
    {
      name: 'a glove demonstration page',
      url: `/demonstrations/${encodeURIComponent(gloveDemo.id)}`,
      ready: (page) => page.getByTestId('glove-force-heatmap').waitFor(),
    },
    {
      name: 'the model inspector',
      url: `/models/${encodeURIComponent(modelId)}`,
      ready: (page) => page.waitForFunction(() => document.querySelector('[data-testid="aog-graph"]')?.dataset.labelPx),
    },
  ].map((p) => ({ ...p, url: `${server.baseUrl}${p.url}` }));
}

/**
 * The mean luminance of what Cytoscape drew (its canvases' opaque pixels),
 * and how many there were: mostly node fills, so light in the light scheme and
 * dark in the dark one.
 */
const graphInk = (page) =>
  page.evaluate(() => {
    let sum = 0;
    let n = 0;
    for (const canvas of document.querySelectorAll('[data-testid="aog-graph"] canvas')) {
      if (!canvas.width || !canvas.height) continue;
      const data = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
      for (let i = 0; i < data.length; i += 16) {
        if (data[i + 3] < 250) continue;
        sum += window.colourTools.luminance([data[i], data[i + 1], data[i + 2]]);
        n++;
      }
    }
    return { mean: n ? sum / n : null, pixels: n };
  });

const SIZES = [
  { width: 1280, height: 720 },
  { width: 768, height: 1024 },
];

for (const size of SIZES) {
  const at = `${String(size.width)}×${String(size.height)}`;

  test(`at ${at} a dark preference gives dark, readable pages`, { timeout: 180_000 }, () =>
    studio.run(async (s) => {
      for (const p of pages(s)) {
        const page = await openPage(s.browser, size, 'dark');
        try {
          await page.goto(p.url);
          await p.ready(page);
          const look = await page.evaluate(() => window.colourTools.page());
          assert.ok(look.bgLuminance < 0.2, `${p.name}: the background rgb(${look.bg.join(', ')}) is not dark (luminance ${look.bgLuminance.toFixed(3)})`);
          assert.ok(look.contrast >= 7, `${p.name}: text on the background contrasts ${look.contrast.toFixed(2)}:1 (< 7)`);
          const unreadable = await page.evaluate(() => window.colourTools.unreadable(4.5));
          assert.deepEqual(unreadable, [], `${p.name}: text contrasting less than 4.5:1`);
          const light = await page.evaluate(() => window.colourTools.lightBoxes());
          assert.deepEqual(light, [], `${p.name}: light boxes on the dark page`);
          if (p.name === 'the model inspector') {
            const ink = await graphInk(page);
            assert.ok(ink.pixels > 100 && ink.mean < 0.25, `${p.name}: the graph is drawn light (mean luminance ${String(ink.mean)} over ${String(ink.pixels)} px)`);
          }
        } finally {
          await page.close();
        }
      }
    }),
  );

  test(`at ${at} a light preference keeps the light colours`, { timeout: 180_000 }, () =>
    studio.run(async (s) => {
      for (const p of pages(s)) {
        const page = await openPage(s.browser, size, 'light');
        try {
          await page.goto(p.url);
          await p.ready(page);
          const look = await page.evaluate(() => window.colourTools.page());
          // Today's light palette, unchanged: --bg #f4f5f7 under --fg #1d2330.
          assert.deepEqual(look.bg.slice(0, 3), [244, 245, 247], `${p.name}: the background`);
          assert.deepEqual(look.fg.slice(0, 3), [29, 35, 48], `${p.name}: the text`);
          if (p.name === 'the model inspector') {
            const ink = await graphInk(page);
            assert.ok(ink.pixels > 100 && ink.mean > 0.6, `${p.name}: the graph is drawn dark (mean luminance ${String(ink.mean)})`);
            // The preference changes while the graph is on screen: it is redrawn in the new colours.
            await page.emulateMedia({ colorScheme: 'dark' });
            await page.waitForFunction(() => matchMedia('(prefers-color-scheme: dark)').matches);
            await sleep(300);
            const dark = await graphInk(page);
            assert.ok(dark.mean < 0.25, `${p.name}: after the switch to dark the graph's mean luminance is ${String(dark.mean)}`);
          }
        } finally {
          await page.close();
        }
      }
    }),
  );

  for (const scheme of ['light', 'dark']) {
    test(`at ${at} in the ${scheme} scheme whatever Tab reaches shows a focus ring`, { timeout: 180_000 }, () =>
      studio.run(async (s) => {
        const [projects, , demonstration] = pages(s);
        for (const p of [
          { ...projects, tabs: 15 },
          { ...demonstration, tabs: 40 },
        ]) {
          const page = await openPage(s.browser, size, scheme, { keepTab: true });
          try {
            await page.goto(p.url);
            await p.ready(page);
            const seen = [];
            for (let i = 0; i < p.tabs; i++) {
              await page.keyboard.press('Tab');
              const ring = await page.evaluate(() => window.colourTools.focusRing());
              if (!ring) continue;
              seen.push(ring.what);
              if (ring.native) continue;
              const where = `${p.name}, Tab ${String(i + 1)}: ${ring.what}`;
              assert.notEqual(ring.style, 'none', `${where} has no outline`);
              assert.ok(ring.width >= 2, `${where}: the outline is ${String(ring.width)} px wide`);
              if (ring.contrast !== null) assert.ok(ring.contrast >= 3, `${where}: the ring contrasts ${ring.contrast.toFixed(2)}:1 with what is around it`);
            }
            assert.ok(new Set(seen).size >= Math.min(5, p.tabs / 3), `${p.name}: Tab reached only ${JSON.stringify(seen)}`);
          } finally {
            await page.close();
          }
        }
      }),
    );
  }
}

test(
  'on the demonstration page Tab moves the focus on from a link and from the video resizer',
  { timeout: 60_000 },
  () =>
    studio.run(async (s) => {
      const [, , demonstration] = pages(s);
      const page = await openPage(s.browser, SIZES[0], 'light');
      try {
        await page.goto(demonstration.url);
        await demonstration.ready(page);
        for (const from of [page.locator('.breadcrumbs a').first(), page.getByTestId('video-resizer')]) {
          await from.focus();
          await page.keyboard.press('Tab');
          assert.equal(await from.evaluate((el) => el === document.activeElement), false, 'Tab left the focus where it was');
        }
      } finally {
        await page.close();
      }
    }),
);
