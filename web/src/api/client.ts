// The one typed client of the taskstudio HTTP API: the transport (URLs, headers,
// problem documents, paging) and the calls of the resources every feature shares
// (projects, demonstrations, media, streams, utterances, alignments, labels,
// jobs, models, accounts). A method's own calls live in its feature folder
// (`features/<method>/api.ts`) and go through `api.request`. The types come from
// `schema.d.ts`, which `npm run gen:api` generates from `openapi.json` (the
// document the backend serves).
import type { components, paths } from './schema';

export type Schemas = components['schemas'];
export type Project = Schemas['Project'];
export type NewProject = Schemas['NewProject'];
export type ProjectPatch = Schemas['ProjectPatch'];
export type ProjectPage = Schemas['ProjectPage'];
export type Demonstration = Schemas['Demonstration'];
export type NewDemonstration = Schemas['NewDemonstration'];
export type DemonstrationPatch = Schemas['DemonstrationPatch'];
export type DemonstrationPage = Schemas['DemonstrationPage'];
export type Media = Schemas['Media'];
export type StreamSummary = Schemas['StreamSummary'];
export type StreamData = Schemas['StreamData'];
export type Utterance = Schemas['Utterance'];
export type NewUtterance = Schemas['NewUtterance'];
export type UtterancePatch = Schemas['UtterancePatch'];
export type UtterancePage = Schemas['UtterancePage'];
export type UtteranceSource = Utterance['source'];
export type ProposalDecision = Schemas['ProposalDecision'];
export type ProposalsDecided = Schemas['ProposalsDecided'];
export type Event = Schemas['Event'];
export type EventPage = Schemas['EventPage'];
export type Problem = Schemas['Problem'];
export type TranscriptImport = Schemas['TranscriptImport'];
export type Job = Schemas['Job'];
export type JobRequest = Schemas['JobRequest'];
/** A job of one kind: its settings and its result typed by the kind. */
export type JobOf<K extends Job['kind']> = Extract<Job, { kind: K }>;
/** A job apart from its kind, settings and result. */
export type JobState = Omit<JobOf<'compute-peaks'>, 'kind' | 'config' | 'result'>;
export type JobList = Schemas['JobList'];
export type Alignment = Schemas['Alignment'];
export type NewAlignment = Schemas['NewAlignment'];
export type AlignmentPatch = Schemas['AlignmentPatch'];
export type AlignmentPage = Schemas['AlignmentPage'];
export type Label = Schemas['Label'];
export type LabelPage = Schemas['LabelPage'];
export type LabelPatch = Schemas['LabelPatch'];
export type Peaks = Schemas['Peaks'];
export type UndoResult = Schemas['UndoResult'];
export type Me = Schemas['Me'];
export type Member = Schemas['Member'];
export type MemberList = Schemas['MemberList'];
export type Role = Schemas['Role'];
export type TranscriptFormatName = 'auto' | 'vtt' | 'srt' | 'eaf' | 'textgrid';
/** The bodies PUT /demonstrations/{id}/streams/{name} reads. */
export type StreamContentType = 'text/csv' | 'application/json';
// models
export type ModelSummary = Schemas['ModelSummary'];
export type ModelPage = Schemas['ModelPage'];
export type ModelView = Schemas['ModelView'];
export type ModelExportFormat = 'json' | 'pcfg' | 'dot';
export type GraphDiff = Schemas['GraphDiff'];

type NullableKeys<T> = { [K in keyof T]-?: null extends T[K] ? K : never }[keyof T];
/**
 * A request body: fields that may be null may also be left out (serde reads a missing
 * `Option` as `None`), whether or not the generated document lists them as required.
 */
export type Body<T> = Omit<T, NullableKeys<T>> & Partial<Pick<T, NullableKeys<T>>>;

export type MediaKind = 'video' | 'audio';
export type HttpMethod = 'get' | 'put' | 'post' | 'patch' | 'delete';

type PathsWith<M extends HttpMethod> = {
  [P in keyof paths]: paths[P] extends Record<M, object> ? P : never;
}[keyof paths];

export interface Route<M extends HttpMethod = HttpMethod, P extends string = string> {
  method: M;
  path: P;
}

/** A route whose (method, path) must exist in the generated `paths` type. */
export function route<M extends HttpMethod, P extends PathsWith<M>>(method: M, path: P): Route<M, P> {
  return { method, path };
}

/** Every (method, path) this client calls; a feature's own are in its `api.ts`. A unit test checks them all against openapi.json. */
export const routes = {
  listProjects: route('get', '/api/v1/projects'),
  createProject: route('post', '/api/v1/projects'),
  getProject: route('get', '/api/v1/projects/{id}'),
  listDemonstrations: route('get', '/api/v1/projects/{id}/demonstrations'),
  createDemonstration: route('post', '/api/v1/projects/{id}/demonstrations'),
  getDemonstration: route('get', '/api/v1/demonstrations/{id}'),
  getMedia: route('get', '/api/v1/demonstrations/{id}/media/{kind}'),
  putMedia: route('put', '/api/v1/demonstrations/{id}/media/{kind}'),
  putStream: route('put', '/api/v1/demonstrations/{id}/streams/{name}'),
  listUtterances: route('get', '/api/v1/demonstrations/{id}/utterances'),
  createUtterance: route('post', '/api/v1/demonstrations/{id}/utterances'),
  updateUtterance: route('patch', '/api/v1/utterances/{id}'),
  deleteUtterance: route('delete', '/api/v1/utterances/{id}'),
  decideProposals: route('post', '/api/v1/demonstrations/{id}/proposals'),
  listEvents: route('get', '/api/v1/demonstrations/{id}/events'),
  getStream: route('get', '/api/v1/demonstrations/{id}/streams/{name}'),
  getPeaks: route('get', '/api/v1/demonstrations/{id}/media/{kind}/peaks'),
  getThumbnail: route('get', '/api/v1/demonstrations/{id}/media/video/thumbnail'),
  listAlignments: route('get', '/api/v1/demonstrations/{id}/alignments'),
  createAlignment: route('post', '/api/v1/demonstrations/{id}/alignments'),
  updateAlignment: route('patch', '/api/v1/alignments/{id}'),
  listLabels: route('get', '/api/v1/demonstrations/{id}/labels'),
  updateLabel: route('patch', '/api/v1/labels/{id}'),
  undo: route('post', '/api/v1/demonstrations/{id}/undo'),
  redo: route('post', '/api/v1/demonstrations/{id}/redo'),
  importTranscript: route('post', '/api/v1/demonstrations/{id}/transcripts'),
  createJob: route('post', '/api/v1/jobs'),
  listJobs: route('get', '/api/v1/jobs'),
  getJob: route('get', '/api/v1/jobs/{id}'),
  cancelJob: route('post', '/api/v1/jobs/{id}/cancel'),
  jobEvents: route('get', '/api/v1/jobs/{id}/events'),
  // models
  listModels: route('get', '/api/v1/models'),
  getModel: route('get', '/api/v1/models/{id}'),
  deleteModel: route('delete', '/api/v1/models/{id}'),
  exportModel: route('get', '/api/v1/models/{id}/export'),
  diffModels: route('get', '/api/v1/models/{id}/diff'),
  // exports and imports
  exportProject: route('get', '/api/v1/projects/{id}/export'),
  exportDemonstration: route('get', '/api/v1/demonstrations/{id}/export'),
  getRecording: route('get', '/api/v1/demonstrations/{id}/recording.rrd'),
  importProject: route('post', '/api/v1/projects/import'),
  login: route('post', '/api/v1/auth/login'),
  logout: route('post', '/api/v1/auth/logout'),
  me: route('get', '/api/v1/auth/me'),
  listMembers: route('get', '/api/v1/projects/{id}/members'),
  putMember: route('put', '/api/v1/projects/{id}/members/{username}'),
  deleteMember: route('delete', '/api/v1/projects/{id}/members/{username}'),
} as const;


/** What a project can be imported from. */
export type ImportFormat = 'bundle' | 'lerobot' | 'labelstudio';

/** The answer to POST /projects/import (201). */
export type ProjectImport = Schemas['ProjectImport'];

export type Query = Record<string, string | number | null | undefined>;

/** Fills `{name}` placeholders and appends the non-empty query parameters. */
export function buildUrl(path: string, params: Record<string, string> = {}, query: Query = {}): string {
  const filled = path.replace(/\{(\w+)\}/g, (_, name: string) => {
    const value = params[name];
    if (value === undefined) throw new Error(`missing path parameter ${name} for ${path}`);
    return encodeURIComponent(value);
  });
  const search = new URLSearchParams();
  for (const [k, v] of Object.entries(query)) {
    if (v !== undefined && v !== null && v !== '') search.set(k, String(v));
  }
  const qs = search.toString();
  return qs ? `${filled}?${qs}` : filled;
}

/** The ETag of a versioned resource: its revision, quoted. */
export function etagOf(item: { revision: number }): string {
  return `"${item.revision}"`;
}

/** A non-2xx answer (or a network failure, status 0) with the server's problem document when it sent one. */
export class ApiError extends Error {
  readonly status: number;
  readonly problem: Problem | null;

  constructor(status: number, problem: Problem | null, fallback: string) {
    super(problem?.detail ?? fallback);
    this.name = 'ApiError';
    this.status = status;
    this.problem = problem;
  }

  get isConflict(): boolean {
    return this.status === 412;
  }

  get currentRevision(): number | null {
    return this.problem?.current_revision ?? null;
  }
}

function parseProblem(text: string): Problem | null {
  try {
    const value: unknown = JSON.parse(text);
    if (value && typeof value === 'object' && 'detail' in value && typeof value.detail === 'string') {
      return value as Problem;
    }
  } catch {
    // not JSON
  }
  return null;
}

function errorFromText(status: number, statusText: string, text: string): ApiError {
  const problem = parseProblem(text);
  const fallback = `${status} ${statusText}`.trim() + (text && !problem ? `: ${text.slice(0, 200)}` : '');
  return new ApiError(status, problem, fallback);
}

export interface RequestOptions {
  params?: Record<string, string>;
  query?: Query;
  /** A JSON body (serialised here) or a raw body sent as is with `contentType`. */
  json?: unknown;
  body?: Blob | string;
  contentType?: string;
  ifMatch?: string;
  /** The Accept header (JSON or a problem document unless given). */
  accept?: string;
}

export interface ClientOptions {
  baseUrl?: string;
  /** Sent as `X-Actor`, recorded in the history. */
  actor?: string | null;
  fetch?: typeof fetch;
}

/** Every item of a paged list, following `next_cursor` to the end. */
async function allPages<T>(fetchPage: (cursor: string | null) => Promise<{ items: T[]; next_cursor?: string | null }>): Promise<T[]> {
  const all: T[] = [];
  let cursor: string | null = null;
  do {
    const page = await fetchPage(cursor);
    all.push(...page.items);
    cursor = page.next_cursor ?? null;
  } while (cursor);
  return all;
}

export type UploadProgress = (loaded: number, total: number) => void;

export class ApiClient {
  private readonly baseUrl: string;
  private readonly fetchFn: typeof fetch;
  actor: string | null;
  /** Told of every 401, so the app can ask the teacher to sign in again. */
  onUnauthorized: (() => void) | null = null;
  /** Told when a change went through without a name (the history records "anonymous"). */
  onAnonymousEdit: (() => void) | null = null;

  constructor(options: ClientOptions = {}) {
    this.baseUrl = options.baseUrl ?? '';
    this.actor = options.actor ?? null;
    this.fetchFn = options.fetch ?? ((input, init) => fetch(input, init));
  }

  url(r: Route, params: Record<string, string> = {}, query: Query = {}): string {
    return this.baseUrl + buildUrl(r.path, params, query);
  }

  private headers(opts: RequestOptions): Headers {
    const h = new Headers({ Accept: opts.accept ?? 'application/json, application/problem+json' });
    if (opts.json !== undefined) h.set('Content-Type', 'application/json');
    else if (opts.contentType) h.set('Content-Type', opts.contentType);
    if (opts.ifMatch) h.set('If-Match', opts.ifMatch);
    if (this.actor) h.set('X-Actor', this.actor);
    return h;
  }

  /** The answer's body as text; a non-2xx answer or a network failure rejects with an ApiError. */
  async requestText(r: Route, opts: RequestOptions = {}): Promise<string> {
    let response: Response;
    try {
      response = await this.fetchFn(this.url(r, opts.params, opts.query), {
        method: r.method.toUpperCase(),
        headers: this.headers(opts),
        body: opts.json !== undefined ? JSON.stringify(opts.json) : opts.body,
      });
    } catch (e) {
      throw new ApiError(0, null, `network error: ${e instanceof Error ? e.message : String(e)}`);
    }
    const text = await response.text();
    if (response.status === 401 && r !== routes.login && r !== routes.me) this.onUnauthorized?.();
    if (!response.ok) throw errorFromText(response.status, response.statusText, text);
    if (r.method !== 'get' && !this.actor && r !== routes.login && r !== routes.logout) this.onAnonymousEdit?.();
    return text;
  }

  /** One call: what a feature's `api.ts` builds its calls on. */
  async request<T>(r: Route, opts: RequestOptions = {}): Promise<T> {
    const text = await this.requestText(r, opts);
    // An empty body (204 No Content among them) is no value.
    if (text === '') return undefined as T;
    return JSON.parse(text) as T;
  }

  // Accounts
  /** Who is signed in: `{accounts: false}` in open single-user mode; 401 when accounts are on and nobody is. */
  me(): Promise<Me> {
    return this.request(routes.me);
  }
  login(username: string, password: string): Promise<Me> {
    return this.request(routes.login, { json: { username, password } });
  }
  logout(): Promise<void> {
    return this.request(routes.logout);
  }
  listMembers(projectId: string): Promise<MemberList> {
    return this.request(routes.listMembers, { params: { id: projectId } });
  }
  putMember(projectId: string, username: string, role: Role): Promise<MemberList> {
    return this.request(routes.putMember, { params: { id: projectId, username }, json: { role } });
  }
  deleteMember(projectId: string, username: string): Promise<MemberList> {
    return this.request(routes.deleteMember, { params: { id: projectId, username } });
  }

  // Projects
  listProjects(query: { q?: string; cursor?: string | null; limit?: number } = {}): Promise<ProjectPage> {
    return this.request(routes.listProjects, { query });
  }
  createProject(body: Body<NewProject>): Promise<Project> {
    return this.request(routes.createProject, { json: body });
  }
  getProject(id: string): Promise<Project> {
    return this.request(routes.getProject, { params: { id } });
  }

  // Demonstrations
  listDemonstrations(
    projectId: string,
    query: { teacher?: string; q?: string; cursor?: string | null; limit?: number } = {},
  ): Promise<DemonstrationPage> {
    return this.request(routes.listDemonstrations, { params: { id: projectId }, query });
  }
  /** All of a project's demonstrations, following the cursor to the end. */
  listAllDemonstrations(projectId: string): Promise<Demonstration[]> {
    return allPages((cursor) => this.listDemonstrations(projectId, { cursor, limit: 200 }));
  }
  createDemonstration(projectId: string, body: Body<NewDemonstration>): Promise<Demonstration> {
    return this.request(routes.createDemonstration, { params: { id: projectId }, json: body });
  }
  getDemonstration(id: string): Promise<Demonstration> {
    return this.request(routes.getDemonstration, { params: { id } });
  }

  /** The URL of a demonstration's media file (for `<video src>`; the server honours Range). */
  mediaUrl(demonstrationId: string, kind: MediaKind): string {
    return this.url(routes.getMedia, { id: demonstrationId, kind });
  }

  /** Uploads a media file as the raw body, reporting progress (XMLHttpRequest: fetch has no upload progress). */
  uploadMedia(demonstrationId: string, kind: MediaKind, file: Blob, onProgress?: UploadProgress): Promise<Demonstration> {
    const url = this.url(routes.putMedia, { id: demonstrationId, kind });
    return new Promise((resolve, reject) => {
      const xhr = new XMLHttpRequest();
      xhr.open('PUT', url);
      xhr.setRequestHeader('Content-Type', file.type || 'application/octet-stream');
      xhr.setRequestHeader('Accept', 'application/json, application/problem+json');
      if (this.actor) xhr.setRequestHeader('X-Actor', this.actor);
      xhr.upload.onprogress = (e) => {
        onProgress?.(e.loaded, e.lengthComputable ? e.total : file.size);
      };
      xhr.onload = () => {
        if (xhr.status >= 200 && xhr.status < 300) {
          onProgress?.(file.size, file.size);
          try {
            resolve(JSON.parse(xhr.responseText) as Demonstration);
          } catch {
            reject(new ApiError(xhr.status, null, 'the server answered the upload with something that is not JSON'));
          }
        } else {
          reject(errorFromText(xhr.status, xhr.statusText, xhr.responseText));
        }
      };
      xhr.onerror = () => {
        reject(new ApiError(0, null, 'network error during upload'));
      };
      xhr.onabort = () => {
        reject(new ApiError(0, null, 'upload aborted'));
      };
      xhr.send(file);
    });
  }

  /** Stores a stream from a CSV file (`t_ms,<dims…>` header, one row per sample). */
  putStreamCsv(demonstrationId: string, name: string, kind: string, csv: Blob | string): Promise<StreamSummary> {
    return this.request(routes.putStream, {
      params: { id: demonstrationId, name },
      query: { kind },
      body: csv,
      contentType: 'text/csv',
    });
  }

  /**
   * Stores (or replaces) a stream from a file sent as the raw body: a CSV (`t_ms,<dims…>`
   * header, one row per sample) or a StreamData JSON object. `kind` defaults on the server
   * to the JSON's `kind`, else the stream's name; a bad CSV rejects with the line in `problem.line`.
   */
  putStream(
    demonstrationId: string,
    name: string,
    file: Blob,
    kind?: string,
    contentType: StreamContentType = 'text/csv',
  ): Promise<StreamSummary> {
    return this.request(routes.putStream, {
      params: { id: demonstrationId, name },
      query: { kind },
      body: file,
      contentType,
    });
  }

  // Utterances
  listUtterances(
    demonstrationId: string,
    query: { from_ms?: number; to_ms?: number; speaker?: string; cursor?: string | null; limit?: number } = {},
  ): Promise<UtterancePage> {
    return this.request(routes.listUtterances, { params: { id: demonstrationId }, query });
  }
  /** All utterances of a demonstration, following the cursor to the end. */
  listAllUtterances(demonstrationId: string): Promise<Utterance[]> {
    return allPages((cursor) => this.listUtterances(demonstrationId, { cursor, limit: 500 }));
  }
  createUtterance(demonstrationId: string, body: Body<NewUtterance>): Promise<Utterance> {
    return this.request(routes.createUtterance, { params: { id: demonstrationId }, json: body });
  }
  /** PATCH with `If-Match`; a stale revision rejects with an ApiError whose `isConflict` is true. */
  updateUtterance(id: string, ifMatch: string, patch: Body<UtterancePatch>): Promise<Utterance> {
    return this.request(routes.updateUtterance, { params: { id }, json: patch, ifMatch });
  }
  deleteUtterance(id: string, ifMatch: string): Promise<void> {
    return this.request(routes.deleteUtterance, { params: { id }, ifMatch });
  }
  /** Accepts (keeps) or rejects (deletes) every proposed utterance of a demonstration at once. */
  decideProposals(demonstrationId: string, decision: ProposalDecision): Promise<ProposalsDecided> {
    return this.request(routes.decideProposals, { params: { id: demonstrationId }, json: { decision } });
  }

  /**
   * Imports a WebVTT, SRT, ELAN or TextGrid file on the server (one transaction:
   * a malformed file rejects with the line in `problem.line` and imports nothing).
   */
  importTranscript(
    demonstrationId: string,
    file: Blob,
    query: { format?: TranscriptFormatName; file_name?: string; tier?: string } = {},
  ): Promise<TranscriptImport> {
    return this.request(routes.importTranscript, {
      params: { id: demonstrationId },
      query,
      body: file,
      contentType: 'text/plain',
    });
  }

  /**
   * Imports a bundle or a LeRobot v3.0 dataset (.tar), or a Label Studio JSON export,
   * as a new project. A bad file rejects with the problem's detail (where it is bad).
   */
  importProject(file: Blob, format: ImportFormat = 'bundle', name?: string): Promise<ProjectImport> {
    return this.request(routes.importProject, {
      query: name ? { format, name } : { format },
      body: file,
      contentType: format === 'labelstudio' ? 'application/json' : 'application/x-tar',
    });
  }

  /** A stream's samples (times and vectors). */
  getStream(demonstrationId: string, name: string): Promise<StreamData> {
    return this.request(routes.getStream, { params: { id: demonstrationId, name } });
  }
  /** Waveform peaks of a demonstration's video or audio, computed by the server. */
  getPeaks(demonstrationId: string, kind: MediaKind, perSecond = 100): Promise<Peaks> {
    return this.request(routes.getPeaks, { params: { id: demonstrationId, kind }, query: { per_second: perSecond } });
  }
  /** The URL of a JPEG of the video at `tMs` (made and cached by the server). */
  thumbnailUrl(demonstrationId: string, tMs: number, width = 96): string {
    return this.url(routes.getThumbnail, { id: demonstrationId }, { t_ms: Math.round(tMs), width });
  }
  /** Every alignment of a demonstration. */
  listAllAlignments(demonstrationId: string): Promise<Alignment[]> {
    return allPages((cursor) =>
      this.request<AlignmentPage>(routes.listAlignments, { params: { id: demonstrationId }, query: { cursor, limit: 500 } }),
    );
  }
  createAlignment(demonstrationId: string, body: Body<NewAlignment>): Promise<Alignment> {
    return this.request(routes.createAlignment, { params: { id: demonstrationId }, json: body });
  }
  updateAlignment(id: string, ifMatch: string, patch: Body<AlignmentPatch>): Promise<Alignment> {
    return this.request(routes.updateAlignment, { params: { id }, json: patch, ifMatch });
  }
  /** Every label of a demonstration. */
  listAllLabels(demonstrationId: string): Promise<Label[]> {
    return allPages((cursor) =>
      this.request<LabelPage>(routes.listLabels, { params: { id: demonstrationId }, query: { cursor, limit: 500 } }),
    );
  }
  /** PATCH a label with `If-Match` from its revision; a stale one rejects with `isConflict`. */
  updateLabel(label: Pick<Label, 'id' | 'revision'>, patch: Body<LabelPatch>): Promise<Label> {
    return this.request(routes.updateLabel, { params: { id: label.id }, json: patch, ifMatch: etagOf(label) });
  }
  /** Undoes (or redoes) this client's actor's last edit on the demonstration's annotations. */
  undo(demonstrationId: string, direction: 'undo' | 'redo'): Promise<UndoResult> {
    return this.request(direction === 'undo' ? routes.undo : routes.redo, { params: { id: demonstrationId } });
  }

  // Jobs
  createJob(body: Body<JobRequest>): Promise<Job> {
    return this.request(routes.createJob, { json: body });
  }
  listJobs(query: { demonstration_id?: string; project_id?: string; limit?: number } = {}): Promise<JobList> {
    return this.request(routes.listJobs, { query });
  }
  getJob(id: string): Promise<Job> {
    return this.request(routes.getJob, { params: { id } });
  }
  cancelJob(id: string): Promise<Job> {
    return this.request(routes.cancelJob, { params: { id } });
  }
  /** The server-sent-event stream of one job (`job` events carrying the Job). */
  jobEventsUrl(id: string): string {
    return this.url(routes.jobEvents, { id });
  }

  // History
  listEvents(
    demonstrationId: string,
    query: { order?: 'asc' | 'desc'; cursor?: string | null; limit?: number } = {},
  ): Promise<EventPage> {
    return this.request(routes.listEvents, { params: { id: demonstrationId }, query });
  }

  // models
  listModels(projectId: string, query: { cursor?: string | null; limit?: number } = {}): Promise<ModelPage> {
    return this.request(routes.listModels, { query: { project_id: projectId, ...query } });
  }
  /** All of a project's models, following the cursor to the end. */
  listAllModels(projectId: string): Promise<ModelSummary[]> {
    return allPages((cursor) => this.listModels(projectId, { cursor, limit: 500 }));
  }
  /** A project's models of one kind (`aog`, `scfg`, `taog`), newest version first. */
  async listModelsOfKind(projectId: string, kind: string): Promise<ModelSummary[]> {
    const all = await this.listAllModels(projectId);
    return all.filter((m) => m.kind === kind).sort((a, b) => b.version - a.version);
  }
  /** One model with its body and, for an AoG, its graph view. */
  getModel(id: string): Promise<ModelView> {
    return this.request(routes.getModel, { params: { id } });
  }
  /** Soft delete: the model leaves the listings; what refers to it stays. */
  deleteModel(id: string): Promise<void> {
    return this.request(routes.deleteModel, { params: { id } });
  }
  /** The URL of a model's export (for a download link). */
  modelExportUrl(id: string, format: ModelExportFormat): string {
    return this.url(routes.exportModel, { id }, { format });
  }
  /** A model's export as text: the AoG JSON, the PCFG (NLTK's format) or DOT. */
  exportModel(id: string, format: ModelExportFormat): Promise<string> {
    return this.requestText(routes.exportModel, {
      params: { id },
      query: { format },
      accept: 'text/plain, application/json, application/problem+json',
    });
  }
  /** How model `id` differs from `against` ("before" values are `against`'s). */
  diffModels(id: string, against: string): Promise<GraphDiff> {
    return this.request(routes.diffModels, { params: { id }, query: { against } });
  }

}

/** The client the UI uses (same origin as the page). */
export const api = new ApiClient();
