// The logic-words robot's calls: what the project's robot knows, drawing it
// in the project's 3D scene, and running a typed instruction through its LSTM.
import { api, route, type Schemas } from '../../api/client';

export type RobotView = Schemas['RobotView'];
export type RobotTask = Schemas['RobotTask'];
export type RobotRun = Schemas['RobotRun'];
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
  /** The project's newest rnn model of each task (or null), their vocabularies and arrangements. */
  getRobot(projectId: string): Promise<RobotView> {
    return api.request(rnnRoutes.getRobot, { params: { id: projectId } });
  },
  /** Draws the flag robot holding `flags` (left-right), arms at `joints`; or the bell robot before `bells`. */
  poseRobot(projectId: string, pose: { flags?: string; joints?: ArmJoints; bells?: string }): Promise<void> {
    return api.request(rnnRoutes.poseRobot, { params: { id: projectId }, json: pose });
  },
  /** Runs an instruction closed-loop; 400 names an unknown word. */
  runRobot(projectId: string, run: RobotRun): Promise<RobotRunView> {
    return api.request(rnnRoutes.runRobot, { params: { id: projectId }, json: run });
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

/** Every joint at `step` (the last step past the end): 2 for the flag task, 10 for the bell task. */
export function jointsAt(run: RobotRunView, step: number): number[] {
  return run.joints[Math.min(step, run.joints.length - 1)] ?? [];
}

/** The bell robot's joints per arm (§4.2), in the order of a step's values. */
export const BELL_JOINTS = ['shoulder pitch', 'shoulder roll', 'elbow roll', 'elbow yaw', 'wrist yaw'];
