// The stochastic action grammar in the studio: its grammar and confusion pages,
// and on a demonstration with detector streams the recognition panel, its
// tiers in the timeline and what the recognition taught (for the dialogue).
import type { Method } from '../method';
import { ConfusionPage } from './ConfusionPage';
import { GrammarPage } from './GrammarPage';
import { Main, Provider, Tiers } from './panels';

export const scfgMethod: Method = {
  kind: 'scfg',
  modelHref: (m) => `/projects/${encodeURIComponent(m.project_id)}/grammar?model=${encodeURIComponent(m.id)}`,
  projectPages: [
    { path: 'grammar', label: 'Action grammar', testId: 'grammar-link', Page: GrammarPage },
    { path: 'confusion', label: 'Confusion matrix', testId: 'confusion-page-link', Page: ConfusionPage },
  ],
  // The low-level detectors' likelihoods are what the grammar parses.
  appliesTo: (demo) => demo.streams.some((s) => s.name === 'detectors'),
  Provider,
  Main,
  Tiers,
};
