// The logic-words robot's calls: what the project's robot knows, drawing it
// in the project's 3D scene, and running a typed instruction through its LSTM.
import { api, route, type Schemas } from '../../api/client';

export type RobotView = Schemas['RobotView'];
export type RobotRunView = Schemas['RobotRunView'];
export type ArmJoints = Schemas['ArmJoints'];

export const rnnRoutes = {
  getRobot: route('get', '/api/v1/projects/{id}/robot'),
  poseRobot: route('post', '/api/v1/projects/{id}/robot/pose'),
  runRobot: route('post', '/api/v1/projects/{id}/robot/run'),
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
};

/** Both joints at `step` (the last step past the end). */
export function jointsAt(run: RobotRunView, step: number): [number, number] {
  const j = run.joints[Math.min(step, run.joints.length - 1)] ?? [];
  return [j[0] ?? 0, j[1] ?? 0];
}
