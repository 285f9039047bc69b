//! The glove's hand: a right hand as a kinematic chain of the wrist and 15
//! phalanges (§V-A(a): "15 IMUs … measure the rotations between individual
//! phalanxes. Hand pose is reconstructed using forward kinematics").
//!
//! Joints, in the order of every [`super::GloveDemo::euler`] row: 0 is the
//! wrist, then finger by finger ([`FINGERS`]: thumb, index, middle, ring,
//! little) the proximal, middle and distal phalanx ([`SEGMENTS`]), so
//! phalanx `s` of finger `f` is joint `1 + 3f + s` ([`joint`]). A proximal
//! phalanx's parent is the wrist, every other phalanx's the one before it.
//!
//! Each IMU reports its joint's rotation relative to its parent as Euler
//! angles (roll, pitch, yaw) in radians, composed as
//! `R = Rz(yaw) · Ry(pitch) · Rx(roll)` ([`euler_matrix`]); the wrist's
//! angles are relative to the fixed frame of the room.
//!
//! The wrist frame: x points from the wrist towards the fingers, y towards
//! the thumb, z out of the back of the hand, so the palm faces −z. A
//! phalanx's own frame has x along the bone and z out of its back, so its
//! palm-side normal is −z and a positive pitch curls it towards the palm.
//! In the rest pose (all angles zero) each finger is straight, fixed to the
//! palm at [`FINGER_BASES_M`] with the mounting rotation [`mount`] (the
//! fingers splayed a little, the thumb turned towards them).

/// A rotation matrix, row by row.
pub type Mat3 = [[f64; 3]; 3];
/// A point or direction.
pub type Vec3 = [f64; 3];

/// The wrist and the 15 phalanges.
pub const JOINTS: usize = 16;
/// The fingers, in joint order.
pub const FINGERS: [&str; 5] = ["thumb", "index", "middle", "ring", "little"];
/// The phalanges of a finger, from the palm out.
pub const SEGMENTS: [&str; 3] = ["proximal", "middle", "distal"];
/// The Euler angles of a joint, in the order of a row.
pub const AXES: [&str; 3] = ["roll", "pitch", "yaw"];

/// Where each finger's proximal joint sits in the wrist frame (metres): an
/// adult right hand.
pub const FINGER_BASES_M: [Vec3; 5] = [
    [0.030, 0.035, -0.010],
    [0.090, 0.025, 0.0],
    [0.095, 0.005, 0.0],
    [0.090, -0.015, 0.0],
    [0.080, -0.033, 0.0],
];

/// The lengths of each finger's proximal, middle and distal phalanx (m).
pub const BONE_LENGTHS_M: [[f64; 3]; 5] = [
    [0.045, 0.032, 0.028],
    [0.045, 0.025, 0.020],
    [0.050, 0.030, 0.022],
    [0.047, 0.028, 0.020],
    [0.038, 0.020, 0.018],
];

/// The fixed rotation from the wrist frame to a finger's proximal joint, as
/// Euler angles: the fingers splayed by yaw (index +0.08 rad … little
/// −0.16 rad), the thumb yawed 0.7 rad and rolled 1.0 rad towards the palm.
pub const MOUNT_EULER: [Vec3; 5] = [
    [1.0, 0.0, 0.7],
    [0.0, 0.0, 0.08],
    [0.0, 0.0, 0.0],
    [0.0, 0.0, -0.08],
    [0.0, 0.0, -0.16],
];

/// The joint of phalanx `segment` (0 proximal, 1 middle, 2 distal) of
/// finger `finger` (0 thumb … 4 little).
pub fn joint(finger: usize, segment: usize) -> usize {
    1 + 3 * finger + segment
}

/// A joint's parent: none for the wrist, the wrist for a proximal phalanx,
/// otherwise the phalanx before it.
pub fn parent(j: usize) -> Option<usize> {
    match j {
        0 => None,
        j if (j - 1) % 3 == 0 => Some(0),
        j => Some(j - 1),
    }
}

/// `wrist` or `<finger>_<segment>`, e.g. `index_distal`.
pub fn joint_name(j: usize) -> String {
    if j == 0 {
        "wrist".into()
    } else {
        format!("{}_{}", FINGERS[(j - 1) / 3], SEGMENTS[(j - 1) % 3])
    }
}

/// `Rz(yaw) · Ry(pitch) · Rx(roll)`.
pub fn euler_matrix([roll, pitch, yaw]: Vec3) -> Mat3 {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

pub const IDENTITY: Mat3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// `a · b`.
pub fn mat_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    out
}

/// `aᵀ`.
pub fn transpose(a: &Mat3) -> Mat3 {
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = a[j][i];
        }
    }
    out
}

/// `a · v`.
pub fn apply(a: &Mat3, v: Vec3) -> Vec3 {
    [0, 1, 2].map(|i| a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2])
}

/// The dot product.
pub fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// A finger's mounting rotation ([`MOUNT_EULER`]).
pub fn mount(finger: usize) -> Mat3 {
    euler_matrix(MOUNT_EULER[finger])
}

/// The hand reconstructed from one frame of IMU angles, in the wrist frame.
#[derive(Debug, Clone, PartialEq)]
pub struct HandPose {
    /// Each joint's orientation (its frame's axes as columns); the wrist's
    /// is the identity.
    pub orientation: [Mat3; JOINTS],
    /// Where each phalanx starts (its joint; the wrist at the origin), m.
    pub position: [Vec3; JOINTS],
    /// Each finger's tip, m.
    pub tips: [Vec3; 5],
    /// The wrist's orientation in the room (from its own angles).
    pub wrist_in_room: Mat3,
}

/// Forward kinematics: each phalanx's orientation is the product of the
/// rotations along its chain, `mount(f) · R(proximal) · R(middle) · …`,
/// and each joint sits at the end of the bone before it.
pub fn forward_kinematics(euler: &[[f64; 3]; JOINTS]) -> HandPose {
    let mut orientation = [IDENTITY; JOINTS];
    let mut position = [[0.0; 3]; JOINTS];
    let mut tips = [[0.0; 3]; 5];
    for f in 0..5 {
        let mut r = mount(f);
        let mut p = FINGER_BASES_M[f];
        for (s, &length) in BONE_LENGTHS_M[f].iter().enumerate() {
            let j = joint(f, s);
            r = mat_mul(&r, &euler_matrix(euler[j]));
            orientation[j] = r;
            position[j] = p;
            let bone = apply(&r, [length, 0.0, 0.0]);
            p = [p[0] + bone[0], p[1] + bone[1], p[2] + bone[2]];
        }
        tips[f] = p;
    }
    HandPose {
        orientation,
        position,
        tips,
        wrist_in_room: euler_matrix(euler[0]),
    }
}

/// The hand with every angle zero.
pub fn rest_pose() -> HandPose {
    forward_kinematics(&[[0.0; 3]; JOINTS])
}

/// A phalanx's axis (along the bone) in the wrist frame.
pub fn bone_axis(orientation: &Mat3) -> Vec3 {
    apply(orientation, [1.0, 0.0, 0.0])
}

/// A phalanx's palm-side normal in the wrist frame.
pub fn palm_side_normal(orientation: &Mat3) -> Vec3 {
    apply(orientation, [0.0, 0.0, -1.0])
}
