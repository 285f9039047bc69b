// What a method (an And-Or graph, an action grammar, a temporal grammar, …)
// gives the studio's pages. `methods.ts` lists them; the project page links
// their pages, the router mounts them, and the demonstration page mounts their
// panels: none of those pages names a method or a stream.
import type { ComponentType, ReactNode } from 'react';
import type { Demonstration, ModelSummary } from '../api/client';
import type { TimelineData } from './timeline/useTimelineData';
import type { TimelineAxis } from './timeline/axis';

export interface Method {
  /** The model kind the server gives this method's models. */
  kind: string;
  /** Where one of its models is shown (the models page links there). */
  modelHref?: (model: ModelSummary) => string;
  /** Pages of a project, at `/projects/:id/<path>`, linked from the project page. */
  projectPages: readonly ProjectPageEntry[];
  /**
   * Whether a project shows this method's pages: by default when it has one
   * of its models or a demonstration it applies to.
   */
  appliesToProject?: (project: ProjectHoldings) => boolean;
  /** Whether the demonstration has what this method's panels read (its streams). */
  appliesTo: (demo: Demonstration) => boolean;
  /**
   * Holds what the method's panels share (a model, a dialogue) for one
   * demonstration page. It wraps the whole page, whether or not the method
   * applies, so a stream imported later does not remount the page.
   */
  Provider?: ComponentType<{ page: DemonstrationContext; children: ReactNode }>;
  /** Drawn where the video is: a view of the demonstration's own streams. */
  Stage?: ComponentType<{ page: DemonstrationContext }>;
  /** In the wide column, under the timeline. */
  Main?: ComponentType<{ page: DemonstrationContext }>;
  /** At the top of the side column. */
  Side?: ComponentType<{ page: DemonstrationContext }>;
  /** More tiers of the timeline, on its time axis. */
  Tiers?: ComponentType<{ page: DemonstrationContext; axis: TimelineAxis }>;
}

/** What a project holds, as far as its page has loaded it. */
export interface ProjectHoldings {
  demonstrations: readonly Demonstration[];
  models: readonly ModelSummary[];
}

/** Whether a project's page links to the method's pages. */
export function methodAppliesToProject(m: Method, project: ProjectHoldings): boolean {
  if (m.appliesToProject) return m.appliesToProject(project);
  return project.models.some((x) => x.kind === m.kind) || project.demonstrations.some((d) => m.appliesTo(d));
}

export interface ProjectPageEntry {
  /** The route under `/projects/:id/`. */
  path: string;
  /** The link's text on the project page. */
  label: string;
  /** The link's `data-testid`. */
  testId: string;
  Page: ComponentType<{ projectId: string }>;
}

/** What the demonstration page tells a method's panels, and what they may ask of it. */
export interface DemonstrationContext {
  demo: Demonstration;
  /** The page's time: the video's, or a stream view's when there is no video. */
  currentMs: number;
  durationMs: number;
  timeline: TimelineData;
  /** The timeline editor is shown (the demonstration has a video): tiers go there. */
  inTimeline: boolean;
  /** Bumped after every change, for panels that show what changed. */
  version: number;
  /** Something was edited; `countChanged`: the demonstration's counts too. */
  changed: (countChanged: boolean) => void;
  /** Shows an error on the page (a panel's own errors stay in the panel). */
  showError: (error: unknown) => void;
  /** Moves the page's time (and the video's, when there is one). */
  moveTo: (ms: number) => void;
  /** Selects a span of the demonstration and brings its start into view. */
  focus: (startMs: number, endMs: number) => void;
  /** The page opened on a span of a deep link (which a panel should not move away from). */
  openedOnSpan: boolean;
  /** Undoes or redoes the teacher's last annotation edit, reloads the annotations, and says what happened. */
  undo: (direction: 'undo' | 'redo') => Promise<string>;
  /** What methods would tell the teacher in a dialogue (one remark per method at most). */
  remarks: readonly string[];
  /** Sets (or, with null, takes back) this method's remark. */
  remark: (kind: string, text: string | null) => void;
}
