// Exporting a project or one demonstration: pick a format, follow the link. The
// server names the file (Content-Disposition), so the link's `download` is empty.
import { useId, useState } from 'react';
import { api, routes } from '../api/client';

export type ExportScope = 'project' | 'demonstration';
export type ExportFormat = 'bundle' | 'lerobot' | 'eaf' | 'textgrid' | 'vtt' | 'srt' | 'rrd' | 'csv' | 'jsonl';

interface FormatInfo {
  value: ExportFormat;
  label: string;
  /** What the file holds (one demonstration's file for the per-demonstration formats). */
  description: string;
  /** A per-demonstration format: a project export is one file per demonstration, as a .tar. */
  perDemonstration: boolean;
}

const FORMATS: readonly FormatInfo[] = [
  {
    value: 'bundle',
    label: 'taskstudio bundle',
    description: 'The whole project in the studio’s own format, as a .tar that “Import a bundle” reads back.',
    perDemonstration: false,
  },
  { value: 'lerobot', label: 'LeRobot v3.0', description: 'A LeRobot v3.0 dataset folder, as a .tar.', perDemonstration: false },
  { value: 'eaf', label: 'ELAN (.eaf)', description: 'An ELAN annotation document: the utterances and the label tiers.', perDemonstration: true },
  { value: 'textgrid', label: 'Praat TextGrid', description: 'A Praat TextGrid: the utterances and the label tiers.', perDemonstration: true },
  { value: 'vtt', label: 'WebVTT', description: 'The utterances as WebVTT subtitles.', perDemonstration: true },
  { value: 'srt', label: 'SRT', description: 'The utterances as SRT subtitles.', perDemonstration: true },
  { value: 'rrd', label: 'Rerun recording (.rrd)', description: 'A Rerun 0.36 recording, for the Rerun viewer.', perDemonstration: true },
  {
    value: 'csv',
    label: 'CSV tables',
    description: 'Four CSV tables (states, utterances, alignments, labels), as a .tar.',
    perDemonstration: false,
  },
  {
    value: 'jsonl',
    label: 'JSON Lines tables',
    description: 'Four JSON Lines tables (states, utterances, alignments, labels), as a .tar.',
    perDemonstration: false,
  },
];

const ROUTES = {
  project: routes.exportProject,
  demonstration: routes.exportDemonstration,
} as const;

/** The formats a scope offers, each with its one-line description for that scope. */
// eslint-disable-next-line react-refresh/only-export-components -- a pure helper the tests and RerunViewer use
export function exportFormats(scope: ExportScope): { value: ExportFormat; label: string; description: string }[] {
  return FORMATS.filter((f) => scope === 'project' || f.perDemonstration).map((f) => ({
    value: f.value,
    label: f.label,
    description: scope === 'project' && f.perDemonstration ? `${f.description} One file per demonstration, as a .tar.` : f.description,
  }));
}

/**
 * The URL of an export (relative to the page, like the rest of the API): e.g.
 * `/api/v1/projects/{id}/export?format=lerobot`. A format the scope does not offer throws.
 */
// eslint-disable-next-line react-refresh/only-export-components -- a pure helper the tests and RerunViewer use
export function exportUrl(scope: ExportScope, id: string, format: ExportFormat): string {
  if (!exportFormats(scope).some((f) => f.value === format)) {
    throw new Error(`a ${scope} has no ${format} export`);
  }
  return api.url(ROUTES[scope], { id }, { format });
}

interface Props {
  scope: ExportScope;
  /** The project's or the demonstration's id. */
  id: string;
}

export function ExportMenu({ scope, id }: Props) {
  const formats = exportFormats(scope);
  const selectId = useId();
  const descriptionId = useId();
  const [format, setFormat] = useState<ExportFormat>(formats[0]?.value ?? 'eaf');
  const current = formats.find((f) => f.value === format);
  const what = scope === 'project' ? 'project' : 'demonstration';

  return (
    <form
      className="card export-menu"
      aria-label={`Export the ${what}`}
      onSubmit={(e) => {
        e.preventDefault();
      }}
    >
      <h2>Export</h2>
      <label htmlFor={selectId}>Format</label>
      <select
        id={selectId}
        value={format}
        aria-describedby={descriptionId}
        data-testid="export-format"
        onChange={(e) => {
          setFormat(e.target.value as ExportFormat);
        }}
      >
        {formats.map((f) => (
          <option key={f.value} value={f.value}>
            {f.label}
          </option>
        ))}
      </select>
      <p className="muted" id={descriptionId} data-testid="export-description">
        {current?.description}
      </p>
      <a href={exportUrl(scope, id, format)} download="" data-testid="export-download">
        Download
      </a>
    </form>
  );
}
