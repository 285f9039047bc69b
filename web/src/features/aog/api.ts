// The And-Or graph's own calls: parses of a demonstration and the dialogues
// that correct them. Its models and jobs go through the shared client.
import { api, route, type Body, type Schemas } from '../../api/client';

export type ParseView = Schemas['ParseView'];
export type ParseList = Schemas['ParseList'];
/** An And-Or graph's parse (a recognition has no trees). */
export type AogParseView = Extract<ParseView, { trees: unknown }>;
export type AogParse = Schemas['AogParse'];
export type ParseNode = Schemas['ParseNode'];
export type DialogueView = Schemas['DialogueView'];
export type DialogueList = Schemas['DialogueList'];
export type NewDialogue = Schemas['NewDialogue'];
export type TurnResult = Schemas['TurnResult'];
export type DialogueTurn = Schemas['DialogueTurn'];
export type TurnEdit = Schemas['TurnEdit'];
export type StepView = Schemas['StepView'];
export type QuestionView = Schemas['QuestionView'];
export type Granularity = Schemas['Granularity'];

export const aogRoutes = {
  listParses: route('get', '/api/v1/parses'),
  getParse: route('get', '/api/v1/parses/{id}'),
  listDialogues: route('get', '/api/v1/dialogues'),
  createDialogue: route('post', '/api/v1/dialogues'),
  getDialogue: route('get', '/api/v1/dialogues/{id}'),
  sendTurn: route('post', '/api/v1/dialogues/{id}/turns'),
} as const;

export const aogApi = {
  /** A demonstration's parses, newest first, without their trees. */
  listParses(demonstrationId: string, limit?: number): Promise<ParseList> {
    return api.request(aogRoutes.listParses, { query: { demonstration_id: demonstrationId, limit } });
  },
  getParse(id: string): Promise<ParseView> {
    return api.request(aogRoutes.getParse, { params: { id } });
  },
  /** A demonstration's dialogues, newest first. */
  listDialogues(demonstrationId: string, limit?: number): Promise<DialogueList> {
    return api.request(aogRoutes.listDialogues, { query: { demonstration_id: demonstrationId, limit } });
  },
  createDialogue(body: Body<NewDialogue>): Promise<DialogueView> {
    return api.request(aogRoutes.createDialogue, { json: body });
  },
  getDialogue(id: string): Promise<DialogueView> {
    return api.request(aogRoutes.getDialogue, { params: { id } });
  },
  /** The teacher's answer; the studio's reply, the edits it made and the dialogue after them. */
  sendTurn(dialogueId: string, text: string): Promise<TurnResult> {
    return api.request(aogRoutes.sendTurn, { params: { id: dialogueId }, json: { text } });
  },
};
