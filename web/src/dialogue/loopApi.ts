// The calls of the learning loop on the demonstration page: models, parses,
// dialogues and the jobs that make them, through the typed client. The
// generated schema leaves parse bodies and edits as bare objects; the shapes
// the contract gives them (../parse/types) are put on here, in one place.
import { api, type Job, type JobRequest, type ModelSummary } from '../api/client';
import { readMetrics } from '../inspector/model';
import type { DialogueView, Granularity, ParseSummary, ParseView, TurnResult } from '../parse/types';

export type { ModelSummary };

/** A job's settings (the generated schema types `config` as an empty object). */
function jobConfig(config: Record<string, unknown>): JobRequest['config'] {
  return config as unknown as JobRequest['config'];
}

export const loopApi = {
  /** A project's models, newest first. */
  async listModels(projectId: string): Promise<ModelSummary[]> {
    // Only And-Or graphs parse and correct; grammars (`scfg`) have their own page.
    return (await api.listModels(projectId, { limit: 100 })).items.filter((m) => m.kind === 'aog');
  },
  getModel(id: string): Promise<ModelSummary> {
    return api.getModel(id);
  },
  async getParse(id: string): Promise<ParseView> {
    return (await api.getParse(id)) as unknown as ParseView;
  },
  async listParses(demonstrationId: string): Promise<ParseSummary[]> {
    return (await api.listParses(demonstrationId, 20)).items as unknown as ParseSummary[];
  },
  startParse(demonstrationId: string, modelId: string): Promise<Job> {
    return api.createJob({ kind: 'parse', demonstration_id: demonstrationId, config: jobConfig({ model_id: modelId }) });
  },
  startLearning(projectId: string, parentModelId: string): Promise<Job> {
    return api.createJob({ kind: 'learn-aog', project_id: projectId, config: jobConfig({ parent_model_id: parentModelId }) });
  },
  async createDialogue(demonstrationId: string, modelId: string, granularity: Granularity): Promise<DialogueView> {
    return (await api.createDialogue({ demonstration_id: demonstrationId, model_id: modelId, granularity })) as unknown as DialogueView;
  },
  async getDialogue(id: string): Promise<DialogueView> {
    return (await api.getDialogue(id)) as unknown as DialogueView;
  },
  async listDialogues(demonstrationId: string): Promise<DialogueView[]> {
    return (await api.listDialogues(demonstrationId, 50)).items as unknown as DialogueView[];
  },
  async sendTurn(dialogueId: string, text: string): Promise<TurnResult> {
    return (await api.sendTurn(dialogueId, text)) as unknown as TurnResult;
  },
};

/** The parse a succeeded parse job made. */
export function parseIdOf(job: Job): string | null {
  const r = job.result as { parse_id?: unknown } | null;
  return typeof r?.parse_id === 'string' ? r.parse_id : null;
}

/** "v3 · 12 nodes" */
export function modelText(m: ModelSummary): string {
  const metrics = readMetrics(m.metrics);
  const parts = [`v${String(m.version)}`];
  if (metrics.nodes !== null) parts.push(`${String(metrics.nodes)} nodes`);
  if (metrics.demonstrations !== null) parts.push(`${String(metrics.demonstrations)} demonstrations`);
  return parts.join(' · ');
}
