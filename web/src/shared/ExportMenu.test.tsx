// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen } from '@testing-library/react';
import { afterEach, describe, expect, it } from 'vitest';
import { ExportMenu, exportFormats, exportUrl } from './ExportMenu';

afterEach(() => {
  cleanup();
});

describe('exportUrl', () => {
  it('builds the project and demonstration export URLs with an encoded id', () => {
    expect(exportUrl('project', 'p1', 'lerobot')).toBe('/api/v1/projects/p1/export?format=lerobot');
    expect(exportUrl('project', 'a/b c', 'bundle')).toBe('/api/v1/projects/a%2Fb%20c/export?format=bundle');
    expect(exportUrl('demonstration', 'd1', 'rrd')).toBe('/api/v1/demonstrations/d1/export?format=rrd');
  });

  it('refuses a format the scope does not offer', () => {
    expect(() => exportUrl('demonstration', 'd1', 'bundle')).toThrow(/no bundle export/);
    expect(() => exportUrl('demonstration', 'd1', 'csv')).toThrow();
  });
});

describe('exportFormats', () => {
  it('offers all nine formats for a project, the per-demonstration ones as a .tar', () => {
    const formats = exportFormats('project');
    expect(formats.map((f) => f.value)).toEqual(['bundle', 'lerobot', 'eaf', 'textgrid', 'vtt', 'srt', 'rrd', 'csv', 'jsonl']);
    for (const f of formats.filter((x) => ['eaf', 'textgrid', 'vtt', 'srt', 'rrd'].includes(x.value))) {
      expect(f.description).toMatch(/one file per demonstration, as a \.tar/i);
    }
    expect(formats.find((f) => f.value === 'bundle')?.description).not.toMatch(/per demonstration/i);
  });

  it('offers the five single-file formats for a demonstration', () => {
    const formats = exportFormats('demonstration');
    expect(formats.map((f) => f.value)).toEqual(['eaf', 'textgrid', 'vtt', 'srt', 'rrd']);
    for (const f of formats) expect(f.description).not.toMatch(/per demonstration/i);
  });
});

describe('ExportMenu', () => {
  it('points the download link at the chosen format and describes it', () => {
    render(<ExportMenu scope="project" id="p1" />);
    const select = screen.getByTestId<HTMLSelectElement>('export-format');
    const link = screen.getByTestId<HTMLAnchorElement>('export-download');
    expect(screen.getByLabelText('Format')).toBe(select);
    expect(select.options).toHaveLength(9);
    expect(link.getAttribute('href')).toBe('/api/v1/projects/p1/export?format=bundle');
    expect(link.hasAttribute('download')).toBe(true);

    fireEvent.change(select, { target: { value: 'lerobot' } });
    expect(link.getAttribute('href')).toBe('/api/v1/projects/p1/export?format=lerobot');
    expect(screen.getByTestId('export-description').textContent).toMatch(/LeRobot v3\.0/);
    expect(select.getAttribute('aria-describedby')).toBe(screen.getByTestId('export-description').id);

    fireEvent.change(select, { target: { value: 'vtt' } });
    expect(screen.getByTestId('export-description').textContent).toMatch(/one file per demonstration/i);
  });

  it('on a demonstration, starts at ELAN and offers only its formats', () => {
    render(<ExportMenu scope="demonstration" id="d1" />);
    const select = screen.getByTestId<HTMLSelectElement>('export-format');
    expect([...select.options].map((o) => o.value)).toEqual(['eaf', 'textgrid', 'vtt', 'srt', 'rrd']);
    expect(screen.getByTestId('export-download').getAttribute('href')).toBe('/api/v1/demonstrations/d1/export?format=eaf');
    fireEvent.change(select, { target: { value: 'textgrid' } });
    expect(screen.getByTestId('export-download').getAttribute('href')).toBe('/api/v1/demonstrations/d1/export?format=textgrid');
  });
});
