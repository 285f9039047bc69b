// Importing transcripts through the demonstration page: a WebVTT file and an
// ELAN file land as utterances (and an ELAN label tier as labels); a malformed
// file is refused with its line and adds nothing.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { test } from 'node:test';
import { apiJson } from '../lib/server.mjs';
import { useStudio } from '../lib/studio.mjs';

const VTT = 'WEBVTT\n\n00:01.000 --> 00:02.000\n<v Ann>fold the right sleeve\n\n00:03.000 --> 00:04.500\nnow the left one\n';
const EAF = `<?xml version="1.0" encoding="UTF-8"?>
<ANNOTATION_DOCUMENT FORMAT="3.0" VERSION="3.0">
  <HEADER TIME_UNITS="milliseconds"/>
  <TIME_ORDER>
    <TIME_SLOT TIME_SLOT_ID="ts1" TIME_VALUE="5000"/>
    <TIME_SLOT TIME_SLOT_ID="ts2" TIME_VALUE="6000"/>
  </TIME_ORDER>
  <TIER TIER_ID="speech" LINGUISTIC_TYPE_REF="utt" PARTICIPANT="Ann">
    <ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID="a1" TIME_SLOT_REF1="ts1" TIME_SLOT_REF2="ts2">
      <ANNOTATION_VALUE>fold it in half</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>
  </TIER>
  <TIER TIER_ID="primitive" LINGUISTIC_TYPE_REF="utt">
    <ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID="a2" TIME_SLOT_REF1="ts1" TIME_SLOT_REF2="ts2">
      <ANNOTATION_VALUE>FOLD [PART: bottom]</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>
  </TIER>
  <LINGUISTIC_TYPE LINGUISTIC_TYPE_ID="utt" TIME_ALIGNABLE="true"/>
</ANNOTATION_DOCUMENT>
`;

let dir;
const studio = useStudio({
  setUp: () => {
    dir = fs.mkdtempSync(path.join(os.tmpdir(), 'taskstudio-transcripts-'));
  },
  tearDown: () => {
    if (dir) fs.rmSync(dir, { recursive: true, force: true });
  },
});

test('import a WebVTT and an ELAN file through the UI', { timeout: 120_000 }, () =>
  studio.run(async ({ server, browser }) => {
    const project = await apiJson(server, 'POST', '/api/v1/projects', { name: `Transcripts ${Date.now()}`, description: '' });
    const demo = await apiJson(server, 'POST', `/api/v1/projects/${encodeURIComponent(project.id)}/demonstrations`, { name: 'imported', teacher: 'ann' });
    const files = { vtt: path.join(dir, 'speech.vtt'), eaf: path.join(dir, 'speech.eaf'), bad: path.join(dir, 'broken.srt') };
    fs.writeFileSync(files.vtt, VTT);
    fs.writeFileSync(files.eaf, EAF);
    fs.writeFileSync(files.bad, '1\n00:00:01,000 --> 00:00:02,000\nfine\n\n2\n00:00:03,000 -> 00:00:04,000\nbroken\n');

    const page = await browser.ctx.newPage();
    await page.goto(`${server.baseUrl}/demonstrations/${encodeURIComponent(demo.id)}`);
    const form = page.getByRole('form', { name: 'Import a transcript' });
    await form.waitFor();

    // A malformed file: the line, and nothing imported.
    await form.getByTestId('transcript-file').setInputFiles(files.bad);
    await form.getByTestId('transcript-import').click();
    const error = form.getByTestId('transcript-error');
    await error.waitFor();
    assert.match(await error.textContent(), /broken\.srt.*line 6/);
    assert.equal(await page.getByTestId('utterance-row').count(), 0);

    await form.getByTestId('transcript-file').setInputFiles(files.vtt);
    await form.getByTestId('transcript-import').click();
    await form.getByTestId('transcript-result').filter({ hasText: 'Imported 2 utterances' }).waitFor();
    await page.getByTestId('utterance-row').nth(1).waitFor();

    await form.getByTestId('transcript-file').setInputFiles(files.eaf);
    await form.getByTestId('transcript-import').click();
    await form.getByTestId('transcript-result').filter({ hasText: 'Imported 1 utterance and 1 label' }).waitFor();
    await page.getByTestId('utterance-row').nth(2).waitFor();
    assert.deepEqual(await page.getByTestId('utterance-text').allTextContents(), [
      'fold the right sleeve',
      'now the left one',
      'fold it in half',
    ]);

    // Stored on the server, not just shown.
    await page.reload();
    await page.getByTestId('utterance-row').nth(2).waitFor();
    const labels = await apiJson(server, 'GET', `/api/v1/demonstrations/${encodeURIComponent(demo.id)}/labels`);
    assert.deepEqual(
      labels.items.map((l) => [l.tier, l.start, l.end, l.value, l.source]),
      [['primitive', 5000, 6000, 'FOLD [PART: bottom]', 'imported:eaf']],
    );
    await page.close();
  }));
