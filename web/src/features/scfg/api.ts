// The stochastic action grammar's own calls: check and save a grammar, a
// demonstration's recognition, the project's confusion matrix and the
// sentence-action associations learned from recognitions.
import { api, route, type ModelSummary, type Schemas } from '../../api/client';

export type ScfgCheck = Schemas['ScfgCheck'];
export type Diagnostic = Schemas['Diagnostic'];
export type Recognition = Schemas['Recognition'];
export type ScfgTree = Schemas['ScfgTree'];
export type PathSegment = Schemas['PathSegment'];
export type Confusion = Schemas['Confusion'];
export type Association = Schemas['Association'];

export const scfgRoutes = {
  checkScfg: route('post', '/api/v1/scfg/check'),
  createGrammar: route('post', '/api/v1/projects/{id}/grammars'),
  getRecognition: route('get', '/api/v1/demonstrations/{id}/recognition'),
  getConfusion: route('get', '/api/v1/projects/{id}/confusion'),
  getAssociations: route('get', '/api/v1/projects/{id}/associations'),
} as const;

export const scfgApi = {
  /** Every error and warning of a draft action grammar, with line and column. */
  checkScfg(text: string, normalise = false): Promise<ScfgCheck> {
    return api.request(scfgRoutes.checkScfg, { json: { text, normalise } });
  },
  /** Saves a grammar as the project's next `scfg` model (400 with line and column on errors). */
  createGrammar(projectId: string, text: string, parentId: string | null, normalise = false): Promise<ModelSummary> {
    return api.request(scfgRoutes.createGrammar, { params: { id: projectId }, json: { text, normalise, parent_id: parentId } });
  },
  /** The demonstration's newest recognition (by the model, when given). */
  getRecognition(demonstrationId: string, modelId?: string): Promise<Recognition> {
    return api.request(scfgRoutes.getRecognition, { params: { id: demonstrationId }, query: { model_id: modelId } });
  },
  getConfusion(projectId: string, modelId: string, tier?: string): Promise<Confusion> {
    return api.request(scfgRoutes.getConfusion, { params: { id: projectId }, query: { model_id: modelId, tier } });
  },
  async getAssociations(projectId: string, modelId: string): Promise<Association[]> {
    const list = await api.request<Schemas['AssociationList']>(scfgRoutes.getAssociations, { params: { id: projectId }, query: { model_id: modelId } });
    return list.items;
  },
};
