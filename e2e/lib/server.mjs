// Starts a real taskstudio server for one test file, on a free port with its own data directory (a copy of a first start).
import { spawn } from 'node:child_process';
import crypto from 'node:crypto';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const e2eDir = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');

export const serverBin = path.resolve(e2eDir, process.env.TASKSTUDIO_BIN ?? '../target/debug/taskstudio');
export const webDir = path.resolve(e2eDir, process.env.TASKSTUDIO_WEB_DIR ?? '../web/dist');

export function freePort() {
  return new Promise((resolve, reject) => {
    const srv = net.createServer();
    srv.unref();
    srv.on('error', reject);
    srv.listen(0, '127.0.0.1', () => {
      const { port } = srv.address();
      srv.close(() => resolve(port));
    });
  });
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/**
 * Spawns `taskstudio serve` on a data directory holding what a first start
 * leaves (the samples) and waits until GET /healthz answers 200 (up to 60 s).
 * Returns { baseUrl, dataDir, logs(), stop() }; stop() sends SIGTERM and waits for the exit.
 * `args` are more of `serve`'s options.
 */
export async function startServer({ timeoutMs = 60_000, args = [] } = {}) {
  if (!fs.existsSync(serverBin)) {
    throw new Error(`no server binary at ${serverBin} (build it with cargo, or set TASKSTUDIO_BIN)`);
  }
  if (!fs.existsSync(path.join(webDir, 'index.html'))) {
    throw new Error(`no built UI at ${webDir} (run npm run build in web/, or set TASKSTUDIO_WEB_DIR)`);
  }
  const template = await firstStartTemplate(timeoutMs);
  const dataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'taskstudio-e2e-'));
  fs.cpSync(template, dataDir, { recursive: true });
  fs.rmSync(path.join(dataDir, 'complete'));
  try {
    return await spawnServer(dataDir, args, timeoutMs);
  } catch (e) {
    fs.rmSync(dataDir, { recursive: true, force: true });
    throw e;
  }
}

const templatePrefix = 'taskstudio-e2e-first-start-';

/** What a first start depends on besides its binary: the tools that render the samples. */
const FIRST_START_ENV = ['TASKSTUDIO_NO_SAMPLE', 'TASKSTUDIO_FFMPEG', 'TASKSTUDIO_FFPROBE', 'TASKSTUDIO_ESPEAK', 'TASKSTUDIO_DATABASE_URL', 'PATH'];

/**
 * A data directory as the server's first start leaves it, made once per server
 * binary (its path, size and time, and the environment that finds ffmpeg and
 * espeak-ng) and copied for every test file: writing the samples renders and
 * probes some fifty clips, about 25 s a start in a debug build. The file that
 * finds none makes it through the real first start, removing the templates
 * of earlier builds of the same binary; a folder `complete` is written into
 * last marks a finished one. They live in the temporary folder until then.
 */
async function firstStartTemplate(timeoutMs) {
  const { size, mtimeMs } = fs.statSync(serverBin);
  const hash = (text) => crypto.createHash('sha256').update(text).digest('hex').slice(0, 12);
  const family = `${templatePrefix}${hash(serverBin)}-`;
  const environment = FIRST_START_ENV.map((k) => `${k}=${process.env[k] ?? ''}`).join('\n');
  const dir = path.join(os.tmpdir(), `${family}${hash(`${String(size)} ${String(mtimeMs)}\n${environment}`)}`);
  if (fs.existsSync(path.join(dir, 'complete'))) return dir;
  for (const old of fs.readdirSync(os.tmpdir())) {
    if (old.startsWith(family) && path.join(os.tmpdir(), old) !== dir) fs.rmSync(path.join(os.tmpdir(), old), { recursive: true, force: true });
  }
  const fresh = fs.mkdtempSync(path.join(os.tmpdir(), 'taskstudio-e2e-'));
  try {
    const server = await spawnServer(fresh, [], timeoutMs);
    await server.stop({ keepData: true });
    // The server's own leftovers: a copy starts with an empty scratch folder.
    fs.rmSync(path.join(fresh, 'scratch'), { recursive: true, force: true });
    fs.writeFileSync(path.join(fresh, 'complete'), '');
    fs.renameSync(fresh, dir);
  } catch (e) {
    fs.rmSync(fresh, { recursive: true, force: true });
    // Another run made it meanwhile: use that one.
    if (fs.existsSync(path.join(dir, 'complete'))) return dir;
    throw e;
  }
  return dir;
}

async function spawnServer(dataDir, more, timeoutMs) {
  const port = await freePort();
  const args = ['serve', '--addr', `127.0.0.1:${port}`, '--data-dir', dataDir, '--web-dir', webDir, ...more];
  const child = spawn(serverBin, args, { stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env } });
  let output = '';
  const keep = (chunk) => {
    output += chunk.toString();
    if (output.length > 200_000) output = output.slice(-100_000);
  };
  child.stdout.on('data', keep);
  child.stderr.on('data', keep);
  let exited = null;
  const exit = new Promise((resolve) => {
    child.on('exit', (code, signal) => {
      exited = { code, signal };
      resolve(exited);
    });
  });
  const baseUrl = `http://127.0.0.1:${port}`;
  const server = {
    baseUrl,
    dataDir,
    logs: () => output,
    /** Stops the server; `keepData` leaves its data directory for a later look (the caller removes it). */
    async stop({ keepData = false } = {}) {
      if (!exited) {
        child.kill('SIGTERM');
        const timer = setTimeout(() => child.kill('SIGKILL'), 10_000);
        await exit;
        clearTimeout(timer);
      }
      if (!keepData) fs.rmSync(dataDir, { recursive: true, force: true });
    },
  };
  const deadline = Date.now() + timeoutMs;
  let last = 'no answer yet';
  while (Date.now() < deadline) {
    if (exited) {
      throw new Error(`${serverBin} ${args.join(' ')} exited (${JSON.stringify(exited)}) before /healthz answered:\n${output}`);
    }
    try {
      const res = await fetch(`${baseUrl}/healthz`);
      if (res.status === 200) return server;
      last = `HTTP ${res.status}`;
    } catch (e) {
      last = e.message;
    }
    await sleep(250);
  }
  await server.stop();
  throw new Error(`/healthz did not answer 200 within ${timeoutMs} ms (last: ${last}):\n${output}`);
}

/** JSON request against the server's API; throws with the body on a non-2xx answer. */
export async function apiJson(server, method, urlPath, body, headers = {}) {
  const res = await fetch(server.baseUrl + urlPath, {
    method,
    headers: { Accept: 'application/json', ...(body !== undefined ? { 'Content-Type': 'application/json' } : {}), ...headers },
    body: body !== undefined ? JSON.stringify(body) : undefined,
  });
  const text = await res.text();
  if (!res.ok) throw new Error(`${method} ${urlPath} → ${res.status}: ${text}`);
  return text ? JSON.parse(text) : null;
}
