// The model calls the inspector and the models page use beyond list/get
// (delete, export, diff), gathered in one place so a server without them can
// be served by setting an entry to null: the UI then leaves that feature out
// (or says it is not available) instead of failing.
import { api, type ModelExportFormat } from '../../../api/client';

export interface ModelApi {
  deleteModel: ((id: string) => Promise<void>) | null;
  exportUrl: ((id: string, format: ModelExportFormat) => string) | null;
  exportText: ((id: string, format: ModelExportFormat) => Promise<string>) | null;
  diff: ((id: string, against: string) => Promise<unknown>) | null;
}

export const modelApi: ModelApi = {
  deleteModel: (id) => api.deleteModel(id),
  exportUrl: (id, format) => api.modelExportUrl(id, format),
  exportText: (id, format) => api.exportModel(id, format),
  diff: (id, against) => api.diffModels(id, against),
};
