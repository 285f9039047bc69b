// The viser companion (python/taskstudio-viser): started headless on a
// studio demonstration, its page in Chromium receives a scene that holds the
// flag robot (a demonstration with a joints stream) or the glove's hand (the
// glove sample), with the time slider and the label tiers.
import assert from 'node:assert/strict';
import { execFileSync, spawn } from 'node:child_process';
import path from 'node:path';
import { test } from 'node:test';
import { apiJson, freePort } from '../lib/server.mjs';
import { useStudio } from '../lib/studio.mjs';
import { robotPython as python } from '../lib/meshcat.mjs';

const studio = useStudio();

/** Starts the companion on `demoId`; resolves once it says where it shows it. */
async function startViser(server, demoId) {
  const port = await freePort();
  const child = spawn(python, ['-m', 'taskstudio_viser', '--studio', server.baseUrl, '--demonstration', demoId, '--port', String(port)], {
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  let output = '';
  await new Promise((resolve, reject) => {
    const timer = setTimeout(() => {
      child.kill('SIGTERM');
      reject(new Error(`taskstudio-viser did not start in 60 s:\n${output}`));
    }, 60_000);
    const keep = (chunk) => {
      output += chunk.toString();
      if (output.includes('showing demonstration')) {
        clearTimeout(timer);
        resolve();
      }
    };
    child.stdout.on('data', keep);
    child.stderr.on('data', keep);
    child.on('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`taskstudio-viser exited (${String(code)}):\n${output}`));
    });
  });
  return { url: `http://127.0.0.1:${String(port)}`, stop: () => child.kill('SIGTERM'), output: () => output };
}

/** The scene node names in viser's WebSocket frames (compressed msgpack, decoded by lib/viser_frames.py). */
function nodeNames(frames) {
  const decoder = path.resolve(import.meta.dirname, '../lib/viser_frames.py');
  const out = execFileSync(python, [decoder], { input: frames.map((f) => f.toString('base64')).join('\n') });
  return out.toString().split('\n').filter(Boolean);
}

/** Opens viser's page and waits until its WebSocket has carried a scene node named `node`. */
async function sceneHolds(browser, url, node) {
  const page = await browser.ctx.newPage();
  const frames = [];
  page.on('websocket', (ws) => {
    ws.on('framereceived', ({ payload }) => {
      if (typeof payload !== 'string') frames.push(Buffer.from(payload));
    });
  });
  try {
    await page.goto(url);
    const deadline = Date.now() + 30_000;
    let names = [];
    while (!names.includes(node)) {
      assert.ok(Date.now() < deadline, `no scene node ${node} arrived; nodes: ${names.join(', ')}`);
      await page.waitForTimeout(250);
      names = nodeNames(frames);
    }
    await page.getByText('Time (ms)').first().waitFor({ timeout: 30_000 });
    return { page, names };
  } catch (e) {
    await page.close();
    throw e;
  }
}

test('a demonstration with a joints stream opens in viser with the flag robot, the slider and its labels', { timeout: 180_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const project = await apiJson(server, 'POST', '/api/v1/projects', { name: 'robot in viser' });
    const demo = await apiJson(server, 'POST', `/api/v1/projects/${encodeURIComponent(project.id)}/demonstrations`, {
      name: 'red up true',
    });
    const t = [0, 100, 200, 300, 400, 500];
    await apiJson(server, 'PUT', `/api/v1/demonstrations/${encodeURIComponent(demo.id)}/streams/joints`, {
      name: 'joints',
      kind: 'joints',
      dim: 2,
      t_ms: t,
      values: t.map((_, k) => [-0.8 + (1.6 * k) / 5, -0.8]),
    });
    await apiJson(server, 'POST', `/api/v1/demonstrations/${encodeURIComponent(demo.id)}/labels`, {
      tier: 'words',
      start: 0,
      end: 300,
      value: 'red up true',
    });
    const viser = await startViser(server, demo.id);
    try {
      const { page, names } = await sceneHolds(browser, viser.url, '/robot/left_arm/flag');
      for (const part of ['/robot/torso', '/robot/head', '/robot/right_arm/link']) assert.ok(names.includes(part), `${part} in ${names.join(', ')}`);
      await page.getByText('red up true').first().waitFor({ timeout: 10_000 });
      await page.close();
    } finally {
      viser.stop();
    }
  }),
);

test('the glove sample opens in viser with its hand', { timeout: 180_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const projects = await apiJson(server, 'GET', '/api/v1/projects');
    const glove = projects.items.find((p) => p.name.startsWith('Glove'));
    assert.ok(glove, 'the glove sample is loaded');
    const demos = await apiJson(server, 'GET', `/api/v1/projects/${encodeURIComponent(glove.id)}/demonstrations`);
    const viser = await startViser(server, demos.items[0].id);
    try {
      const { page, names } = await sceneHolds(browser, viser.url, '/hand/bones');
      assert.ok(names.includes('/hand/joints'), names.join(', '));
      await page.close();
    } finally {
      viser.stop();
    }
  }),
);
