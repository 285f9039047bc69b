// The logic-words robot's calls: what the project's robot knows, drawing it
// in the project's 3D scene, and running a typed instruction through its LSTM.
import { api, route, type Schemas } from '../../api/client';

export type RobotView = Schemas['RobotView'];
export type RobotRunView = Schemas['RobotRunView'];
export type ArmJoints = Schemas['ArmJoints'];
export type RecordingView = Schemas['RecordingView'];
export type StreamSummary = Schemas['StreamSummary'];

export const rnnRoutes = {
  getRobot: route('get', '/api/v1/projects/{id}/robot'),
  poseRobot: route('post', '/api/v1/projects/{id}/robot/pose'),
  runRobot: route('post', '/api/v1/projects/{id}/robot/run'),
  startRecording: route('post', '/api/v1/projects/{id}/scene/recording'),
  getRecording: route('get', '/api/v1/projects/{id}/scene/recording'),
  stopRecording: route('delete', '/api/v1/projects/{id}/scene/recording'),
} as const;

export const rnnApi = {
  /** The project's newest rnn model (or null), the vocabulary and the flag arrangements. */
  getRobot(projectId: string): Promise<RobotView> {
    return api.request(rnnRoutes.getRobot, { params: { id: projectId } });
  },
  /** Draws the robot holding `flags` (left-right) in the project's scene, arms at `joints`. */
  poseRobot(projectId: string, flags: string, joints?: ArmJoints): Promise<void> {
    return api.request(rnnRoutes.poseRobot, { params: { id: projectId }, json: { flags, joints } });
  },
  /** Runs an instruction closed-loop; 400 names an unknown word. */
  runRobot(projectId: string, instruction: string, flags: string, start?: ArmJoints): Promise<RobotRunView> {
    return api.request(rnnRoutes.runRobot, { params: { id: projectId }, json: { instruction, flags, start } });
  },
  /** Starts recording the project's scene (what meshcat clients draw) into a demonstration's stream; 409 while one runs. */
  startRecording(projectId: string, demonstrationId: string, stream?: string): Promise<RecordingView> {
    return api.request(rnnRoutes.startRecording, { params: { id: projectId }, json: { demonstration_id: demonstrationId, stream } });
  },
  /** The recording under way (404 when none). */
  getRecording(projectId: string): Promise<RecordingView> {
    return api.request(rnnRoutes.getRecording, { params: { id: projectId } });
  },
  /** Stops and stores the recording; 400 when nothing moved. */
  stopRecording(projectId: string): Promise<StreamSummary> {
    return api.request(rnnRoutes.stopRecording, { params: { id: projectId } });
  },
};

/** Both joints at `step` (the last step past the end). */
export function jointsAt(run: RobotRunView, step: number): [number, number] {
  const j = run.joints[Math.min(step, run.joints.length - 1)] ?? [];
  return [j[0] ?? 0, j[1] ?? 0];
}
