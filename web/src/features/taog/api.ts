// The temporal And-Or graph's own calls: a glove demonstration's channels and
// hand, and the import of a grammar the authors' jAOG learned.
import { api, route, type ModelSummary, type Schemas } from '../../api/client';

/** GET /demonstrations/{id}/glove: a glove demonstration's channels and hand over time. */
export type GloveData = Schemas['GloveView'];
export type GloveChannels = Schemas['GloveChannels'];
export type GloveHand = Schemas['GloveHand'];

export const taogRoutes = {
  getGlove: route('get', '/api/v1/demonstrations/{id}/glove'),
  importJaog: route('post', '/api/v1/projects/{id}/taog/import'),
} as const;

export const taogApi = {
  /** A glove demonstration's pose and force channels and its hand skeleton per frame (404: no glove_pose stream). */
  getGlove(demonstrationId: string): Promise<GloveData> {
    return api.request(taogRoutes.getGlove, { params: { id: demonstrationId } });
  },
  /** Imports jAOG's grammar and/or corpus (and id names) as the project's next `taog` model. */
  importJaog(projectId: string, files: { grammar?: string; corpus?: string; names?: string }): Promise<ModelSummary> {
    return api.request(taogRoutes.importJaog, { params: { id: projectId }, json: files });
  },
};
