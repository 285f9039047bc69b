// Loads one model (with its graph view) by id.
import { useMemo } from 'react';
import { api, type ModelView } from '../../../api/client';
import { useLoaded } from '../../../shared/hooks/useLoaded';
import { toAogGraph, type AogGraph } from './model';

export interface LoadedModel {
  model: ModelView | null;
  graph: AogGraph | null;
  error: unknown;
}

export function useModel(id: string): LoadedModel {
  const { data: model, error } = useLoaded(() => api.getModel(id), [id]);
  const graph = useMemo(() => (model ? toAogGraph(model) : null), [model]);
  return { model, graph, error };
}
