// The calls of the learning loop on the demonstration page: models, parses,
// dialogues and the jobs that make them, through the typed client.
import { api, type Job, type ModelSummary } from '../../../api/client';
import { readMetrics } from '../../models/inspector/model';
import { type AogParseView, type DialogueView, type Granularity, type ParseView, type TurnResult, aogApi } from '../api';

export type { ModelSummary };

/** An And-Or graph's parse; a recognition (an action grammar's) is refused. */
function aogParse(p: ParseView): AogParseView {
  if ('trees' in p) return p;
  throw new Error(`parse ${p.id} is an action recognition, not an And-Or graph parse`);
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
  async getParse(id: string): Promise<AogParseView> {
    return aogParse(await aogApi.getParse(id));
  },
  async listParses(demonstrationId: string): Promise<AogParseView[]> {
    // The listing's default kind is `aog`.
    return (await aogApi.listParses(demonstrationId, 20)).items.map(aogParse);
  },
  startParse(demonstrationId: string, modelId: string): Promise<Job> {
    return api.createJob({ kind: 'parse', demonstration_id: demonstrationId, config: { model_id: modelId } });
  },
  startLearning(projectId: string, parentModelId: string): Promise<Job> {
    return api.createJob({ kind: 'learn-aog', project_id: projectId, config: { parent_model_id: parentModelId } });
  },
  createDialogue(demonstrationId: string, modelId: string, granularity: Granularity): Promise<DialogueView> {
    return aogApi.createDialogue({ demonstration_id: demonstrationId, model_id: modelId, granularity });
  },
  getDialogue(id: string): Promise<DialogueView> {
    return aogApi.getDialogue(id);
  },
  async listDialogues(demonstrationId: string): Promise<DialogueView[]> {
    return (await aogApi.listDialogues(demonstrationId, 50)).items;
  },
  sendTurn(dialogueId: string, text: string): Promise<TurnResult> {
    return aogApi.sendTurn(dialogueId, text);
  },
};

/** The parse a succeeded parse job made. */
export function parseIdOf(job: Job): string | null {
  return job.kind === 'parse' && 'parse_id' in job.result ? job.result.parse_id : null;
}

/** "v3 · 12 nodes" */
export function modelText(m: ModelSummary): string {
  const metrics = readMetrics(m.metrics);
  const parts = [`v${String(m.version)}`];
  if (metrics.nodes !== null) parts.push(`${String(metrics.nodes)} nodes`);
  if (metrics.demonstrations !== null) parts.push(`${String(metrics.demonstrations)} demonstrations`);
  return parts.join(' · ');
}
