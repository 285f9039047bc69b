// The body of GET /api/v1/demonstrations/{id}/glove, written by hand until the
// server's OpenAPI document lists it: a glove demonstration's channels over time
// and the hand skeleton the pose puts in the room, frame by frame.

/** Named channels over the frames: `values[channel][t]`. */
export interface GloveChannels {
  names: string[];
  values: number[][];
}

export interface GloveHand {
  /** `points[t][p] = [x, y, z]`, metres, room frame: 0 wrist, 1..15 phalanx joints, 16..20 fingertips. */
  points: number[][][];
  /** Point-index pairs drawn as bones. */
  bones: [number, number][];
  /** Per bone: the index into `force.names` of the sensor on it, or null. */
  bone_sensor: (number | null)[];
  /** The 16 force indices of palm_r0c0..palm_r3c3, row-major. */
  palm_sensors: number[];
}

export interface GloveData {
  /** Frame times, ms. */
  t_ms: number[];
  /** Euler angles, radians (48 channels). */
  pose: GloveChannels;
  /** Normalised force, 0..1 (26 channels). */
  force: GloveChannels;
  hand: GloveHand;
}
