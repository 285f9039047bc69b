// What the meshcat tests share: a studio whose server listens for meshcat
// clients on a free ZeroMQ port, and running a meshcat-python script against
// it with the Python of `make robot-venv` (meshcat 0.3.2, viser, the companion).
import assert from 'node:assert/strict';
import { execFile } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { promisify } from 'node:util';
import { freePort } from './server.mjs';
import { useStudio } from './studio.mjs';

export const robotPython = process.env.TASKSTUDIO_ROBOT_PYTHON ?? path.resolve(import.meta.dirname, '../../target/robot-venv/bin/python');

/** `useStudio` with `serve --meshcat-zmq` on a free port; `studio.zmqUrl` is its endpoint once started. */
export function useMeshcatStudio() {
  const endpoint = { url: '' };
  const studio = useStudio({
    serverArgs: async () => {
      endpoint.url = `tcp://127.0.0.1:${String(await freePort())}`;
      return ['--meshcat-zmq', endpoint.url];
    },
  });
  Object.defineProperty(studio, 'zmqUrl', { get: () => endpoint.url });
  return studio;
}

/** Runs the Python `lines` with the endpoint as sys.argv[1]; resolves with what it printed. */
export async function runMeshcatClient(lines, zmqUrl) {
  assert.ok(fs.existsSync(robotPython), `no Python with meshcat at ${robotPython} (make robot-venv)`);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'meshcat-'));
  try {
    const script = path.join(dir, 'client.py');
    fs.writeFileSync(script, [...lines, ''].join('\n'));
    const { stdout } = await promisify(execFile)(robotPython, [script, zmqUrl], { timeout: 60_000 });
    return stdout;
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
}
