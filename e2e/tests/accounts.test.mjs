// Accounts in the browser: once users exist the studio asks to sign in, shows
// who is signed in, a viewer's edit is refused with a clear message, the
// project's members are listed, and signing out returns to the sign-in form.
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { test } from 'node:test';
import { serverBin } from '../lib/server.mjs';
import { useStudio } from '../lib/studio.mjs';

const studio = useStudio();

function addUser(name, password, admin = false) {
  const args = ['user', 'add', name, '--password-stdin', '--data-dir', studio.server.dataDir];
  if (admin) args.push('--admin');
  execFileSync(serverBin, args, { input: `${password}\n`, stdio: ['pipe', 'pipe', 'pipe'] });
}

async function api(method, path, { cookie, body } = {}) {
  const res = await fetch(studio.server.baseUrl + path, {
    method,
    headers: { 'Content-Type': 'application/json', ...(cookie ? { Cookie: cookie } : {}) },
    body: body === undefined ? undefined : JSON.stringify(body),
  });
  return res;
}

test('sign in, a viewer cannot edit, sign out', { timeout: 120_000 }, () =>
  studio.run(async ({ server, browser }) => {
    // Open mode first: the projects list answers without signing in.
    assert.equal((await api('GET', '/api/v1/projects')).status, 200);
    addUser('ada', 'ada-password', true);
    addUser('vic', 'vic-password');
    assert.equal((await api('GET', '/api/v1/projects')).status, 401);
    const login = await api('POST', '/api/v1/auth/login', { body: { username: 'ada', password: 'ada-password' } });
    assert.equal(login.status, 200);
    const cookie = login.headers.get('set-cookie').split(';')[0];
    const projects = await (await api('GET', '/api/v1/projects', { cookie })).json();
    const sample = projects.items.find((p) => /Sample/.test(p.name));
    const put = await api('PUT', `/api/v1/projects/${sample.id}/members/vic`, { cookie, body: { role: 'viewer' } });
    assert.equal(put.status, 200);

    const page = await browser.ctx.newPage();
    await page.goto(server.baseUrl);
    await page.getByTestId('login-form').waitFor();
    await page.getByLabel('User name').fill('vic');
    await page.getByLabel('Password').fill('wrong-password');
    await page.getByRole('button', { name: 'Sign in' }).click();
    await page.getByTestId('login-error').filter({ hasText: 'wrong user name or password' }).waitFor();
    await page.getByLabel('Password').fill('vic-password');
    await page.getByRole('button', { name: 'Sign in' }).click();
    await page.getByTestId('account-name').filter({ hasText: 'vic' }).waitFor();
    assert.equal(await page.getByTestId('teacher-name').count(), 0, 'no free-text name with accounts');

    // The viewer sees the sample, its members, and is refused an edit.
    await page.getByRole('link', { name: sample.name }).click();
    await page.getByTestId('members-panel').getByText('vic').waitFor();
    assert.equal(await page.getByTestId('member-name').count(), 0, 'a viewer manages no members');
    await page.getByTestId('grammar-check').filter({ hasText: 'Parses' }).waitFor();
    const text = await page.getByTestId('grammar-text').inputValue();
    await page.getByTestId('grammar-text').fill(`${text}\n`);
    await page.getByTestId('grammar-save').click();
    await page.getByTestId('error').filter({ hasText: 'Not allowed' }).waitFor();
    assert.match(await page.getByTestId('error').first().textContent(), /viewer of this project may not/);

    await page.getByTestId('sign-out').click();
    await page.getByTestId('login-form').waitFor();
    await page.close();
  }),
);
