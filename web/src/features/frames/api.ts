// A project's frame grammar: the grammar that reads the teacher's sentences
// as verb frames (get, save, check, try a sentence, parse every utterance again).
import { api, route, type Schemas } from '../../api/client';

export type GrammarView = Schemas['GrammarView'];
export type GrammarCheck = Schemas['GrammarCheck'];
export type TryResult = Schemas['TryResult'];
export type ApplyResult = Schemas['ApplyResult'];

export const framesRoutes = {
  getFrameGrammar: route('get', '/api/v1/projects/{id}/frame-grammar'),
  putFrameGrammar: route('put', '/api/v1/projects/{id}/frame-grammar'),
  checkFrameGrammar: route('post', '/api/v1/frame-grammar/check'),
  tryFrameGrammar: route('post', '/api/v1/projects/{id}/frame-grammar/try'),
  applyFrameGrammar: route('post', '/api/v1/projects/{id}/frame-grammar/apply'),
} as const;

export const framesApi = {
  getFrameGrammar(projectId: string): Promise<GrammarView> {
    return api.request(framesRoutes.getFrameGrammar, { params: { id: projectId } });
  },
  /** Saves the grammar (`null`: back to the default); a bad one rejects with its line and column. */
  putFrameGrammar(projectId: string, text: string | null): Promise<GrammarView> {
    return api.request(framesRoutes.putFrameGrammar, { params: { id: projectId }, json: { text } });
  },
  checkFrameGrammar(text: string): Promise<GrammarCheck> {
    return api.request(framesRoutes.checkFrameGrammar, { json: { text } });
  },
  tryFrameGrammar(projectId: string, sentence: string, grammar?: string): Promise<TryResult> {
    return api.request(framesRoutes.tryFrameGrammar, { params: { id: projectId }, json: { sentence, grammar: grammar ?? null } });
  },
  applyFrameGrammar(projectId: string): Promise<ApplyResult> {
    return api.request(framesRoutes.applyFrameGrammar, { params: { id: projectId } });
  },
};
