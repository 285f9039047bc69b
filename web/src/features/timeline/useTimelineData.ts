// What the timeline shows besides the utterances: the key-state times, the
// alignments, the label tiers and the waveform peaks of a demonstration.
import { useCallback, useState } from 'react';
import { api, type Alignment, type Demonstration, type Label } from '../../api/client';
import { useLoaded } from '../../shared/hooks/useLoaded';

export interface TimelineData {
  stateTimes: number[];
  alignments: Alignment[];
  labels: Label[];
  peaks: number[];
  reloadAlignments: () => Promise<void>;
  reloadLabels: () => Promise<void>;
  error: unknown;
}

export function useTimelineData(demo: Demonstration | null): TimelineData {
  const [stateTimes, setStateTimes] = useState<number[]>([]);
  const [alignments, setAlignments] = useState<Alignment[]>([]);
  const [labels, setLabels] = useState<Label[]>([]);
  const [peaks, setPeaks] = useState<number[]>([]);
  const [error, setError] = useState<unknown>(null);
  const id = demo?.id ?? null;
  const hasStates = demo?.streams.some((s) => s.name === 'states') ?? false;
  // The waveform comes from the audio file, else from the video's audio track.
  const peaksFrom = demo?.audio ? 'audio' : demo?.video?.probe?.has_audio ? 'video' : null;

  const reloadAlignments = useCallback(async () => {
    if (id) setAlignments(await api.listAllAlignments(id));
  }, [id]);

  const reloadLabels = useCallback(async () => {
    if (id) setLabels(await api.listAllLabels(id));
  }, [id]);

  // Each part on its own, so a slow waveform does not hold up the tiers.
  useLoaded(id && hasStates ? () => api.getStream(id, 'states') : null, [id, hasStates], {
    onLoaded: (s) => {
      setStateTimes(s.t_ms);
    },
    onError: setError,
  });
  useLoaded(id ? () => api.listAllAlignments(id) : null, [id], { onLoaded: setAlignments, onError: setError });
  useLoaded(id ? () => api.listAllLabels(id) : null, [id], { onLoaded: setLabels, onError: setError });
  useLoaded(id && peaksFrom ? () => api.getPeaks(id, peaksFrom) : null, [id, peaksFrom], {
    onLoaded: (p) => {
      setPeaks(p.peaks);
    },
    onError: setError,
  });

  return { stateTimes, alignments, labels, peaks, reloadAlignments, reloadLabels, error };
}
