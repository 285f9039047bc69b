//! Teleoperated demonstrations in the corridor world: the paper's behaviours
//! (§IV-B: straight then left, straight then right, in place left and
//! right, to the intersection; and to the end of the corridor), driven as a
//! person with a joystick would, with Twist commands (v, ω) at 45 Hz.
//!
//! Ours where the paper is silent (design note §8): a unicycle with
//! v ≤ 0.5 m/s and |ω| ≤ 0.6 rad/s; commands as a joystick gives them (the
//! stick pushed to full in a fraction of a second, held with some jitter,
//! released where the base's braking ends at the goal), the base following
//! them within its acceleration limits; a heading a few
//! degrees off at the start, corrected in short bursts of |ω| ≤ 0.15 rad/s
//! every few seconds (the "course corrections" the paper drops, §IV-B); and
//! idle stretches (v = ω = 0) before and after.

use rand::Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;

use super::lidar::{Scanner, cast};
use super::map::{CorridorMap, Pose};
use crate::random::normal;

/// Command rows per second (the Movo's Twist messages, §IV-B).
pub const ACTION_HZ: f64 = 45.0;
const DT: f64 = 1.0 / ACTION_HZ;

/// What a demonstration shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Behaviour {
    StraightLeft,
    StraightRight,
    InPlaceLeft,
    InPlaceRight,
    ToIntersection,
    ToEnd,
}

impl Behaviour {
    pub const ALL: [Self; 6] = [
        Self::StraightLeft,
        Self::StraightRight,
        Self::InPlaceLeft,
        Self::InPlaceRight,
        Self::ToIntersection,
        Self::ToEnd,
    ];

    pub fn key(self) -> &'static str {
        match self {
            Self::StraightLeft => "straight-left",
            Self::StraightRight => "straight-right",
            Self::InPlaceLeft => "in-place-left",
            Self::InPlaceRight => "in-place-right",
            Self::ToIntersection => "to-intersection",
            Self::ToEnd => "to-end",
        }
    }

    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|b| b.key() == key)
    }

    /// Whether the behaviour can be shown in a map: a turn needs its branch,
    /// "to the intersection" a junction, "to the end" a wall ahead.
    pub fn fits(self, map: &CorridorMap) -> bool {
        let j = map.layout.junction;
        match self {
            Self::StraightLeft => j.is_some_and(|j| j.left > 0.0),
            Self::StraightRight => j.is_some_and(|j| j.right > 0.0),
            Self::ToIntersection => j.is_some(),
            Self::ToEnd => j.is_none(),
            Self::InPlaceLeft | Self::InPlaceRight => true,
        }
    }
}

/// The skill a command row belongs to (the simulator's truth).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Skill {
    Idle,
    Straight,
    Left,
    Right,
}

impl Skill {
    pub fn key(self) -> &'static str {
        match self {
            Self::Idle => "idle",
            Self::Straight => "straight",
            Self::Left => "left",
            Self::Right => "right",
        }
    }
}

/// One skill's stretch of rows [start, end), and what the robot faces at
/// its end: `straight-intersection`, `straight-wall`, `straight-open`,
/// `left-wall`, `left-open`, `right-wall` or `right-open` (open: nothing
/// within [`OPEN_BEYOND`] straight ahead).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    pub skill: Skill,
    pub start: usize,
    pub end: usize,
    pub terminal: String,
}

/// Metres of free space ahead that make a segment's end "open".
pub const OPEN_BEYOND: f64 = 10.0;

/// A driven demonstration: a pose and a command per row, and the truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Drive {
    pub behaviour: Behaviour,
    /// The pose at each row, before its command is applied.
    pub poses: Vec<Pose>,
    /// (v, ω) per row: m/s and rad/s.
    pub actions: Vec<[f64; 2]>,
    pub skills: Vec<Skill>,
    /// The non-idle skills' stretches in order.
    pub segments: Vec<Segment>,
}

/// The teleoperator's habits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Driver {
    pub top_speed: f64,
    pub turn_rate: f64,
    /// How long the stick takes to go from rest to full or back (uniform in the range, seconds).
    pub stick_ramp: (f64, f64),
    /// The base's own limits on how fast it follows the commands (m/s², rad/s²).
    pub robot_acceleration: f64,
    pub robot_turn_acceleration: f64,
    /// Standard deviation of the commanded speed.
    pub speed_jitter: f64,
    /// Seconds between course corrections (uniform in the range).
    pub correction_every: (f64, f64),
    pub correction_length: (f64, f64),
    pub max_correction: f64,
    /// How far off the corridor's axis the start heading may be (radians).
    pub start_heading_error: f64,
    /// Seconds of standing still before and after (uniform in the range).
    pub idle: (f64, f64),
    /// How far off 90° a turn may end (radians).
    pub turn_error: f64,
}

impl Default for Driver {
    fn default() -> Self {
        Self {
            top_speed: 0.45,
            turn_rate: 0.5,
            stick_ramp: (0.15, 0.3),
            robot_acceleration: 0.5,
            robot_turn_acceleration: 1.5,
            speed_jitter: 0.03,
            correction_every: (3.0, 8.0),
            correction_length: (0.1, 0.4),
            max_correction: 0.15,
            start_heading_error: 0.05,
            idle: (0.5, 1.5),
            turn_error: 0.08,
        }
    }
}

/// The recording: commands as the operator sent them, and the base's
/// motion, which follows them within its acceleration limits.
struct Recorder {
    pose: Pose,
    /// The base's actual speeds.
    v: f64,
    omega: f64,
    poses: Vec<Pose>,
    actions: Vec<[f64; 2]>,
    skills: Vec<Skill>,
}

fn toward(from: f64, to: f64, step: f64) -> f64 {
    if (to - from).abs() <= step {
        to
    } else {
        from + step * (to - from).signum()
    }
}

impl Recorder {
    /// Records a command (idle when it is zero) and moves the base one row.
    fn step(&mut self, driver: &Driver, v: f64, omega: f64, skill: Skill) {
        let skill = if v == 0.0 && omega == 0.0 {
            Skill::Idle
        } else {
            skill
        };
        self.poses.push(self.pose);
        self.actions.push([v, omega]);
        self.skills.push(skill);
        self.v = toward(self.v, v, driver.robot_acceleration * DT);
        self.omega = toward(self.omega, omega, driver.robot_turn_acceleration * DT);
        let p = &mut self.pose;
        p.x += self.v * p.theta.cos() * DT;
        p.y += self.v * p.theta.sin() * DT;
        p.theta += self.omega * DT;
    }

    fn idle(&mut self, driver: &Driver, seconds: f64) {
        for _ in 0..(seconds * ACTION_HZ).round() as usize {
            self.step(driver, 0.0, 0.0, Skill::Idle);
        }
    }

    /// Drives along the heading `axis` to the point `target`: the stick
    /// pushed forward, released where the base's braking ends there.
    fn straight(&mut self, driver: &Driver, axis: f64, target: (f64, f64), rng: &mut impl Rng) {
        let (ax, ay) = (axis.cos(), axis.sin());
        let ramp = rng.random_range(driver.stick_ramp.0..driver.stick_ramp.1);
        let mut stick: f64 = 0.0;
        let mut released = false;
        let mut next_correction =
            rng.random_range(driver.correction_every.0..driver.correction_every.1);
        let mut correcting = 0.0;
        let mut t = 0.0;
        for _ in 0..20_000 {
            let remaining = (target.0 - self.pose.x) * ax + (target.1 - self.pose.y) * ay;
            if !released && remaining <= self.v * self.v / (2.0 * driver.robot_acceleration) + 0.01
            {
                released = true;
            }
            stick = toward(
                stick,
                if released { 0.0 } else { driver.top_speed },
                driver.top_speed * DT / ramp,
            );
            if released && stick == 0.0 && self.v == 0.0 {
                break;
            }
            // Course corrections: a short burst against the heading and sideways errors.
            let omega = if released {
                0.0
            } else if correcting > 0.0 {
                correcting -= DT;
                let lateral = (self.pose.x - target.0) * -ay + (self.pose.y - target.1) * ax;
                let heading = wrap(axis - self.pose.theta);
                (2.0 * heading - 0.8 * lateral).clamp(-driver.max_correction, driver.max_correction)
            } else {
                if t >= next_correction {
                    correcting =
                        rng.random_range(driver.correction_length.0..driver.correction_length.1);
                    next_correction =
                        t + rng.random_range(driver.correction_every.0..driver.correction_every.1);
                }
                0.0
            };
            let commanded = if stick > 0.0 {
                (stick + driver.speed_jitter * normal(rng)).clamp(0.02, 0.5)
            } else {
                0.0
            };
            self.step(driver, commanded, omega, Skill::Straight);
            t += DT;
        }
    }

    /// Turns in place by about a quarter turn (left: +1, right: −1).
    fn turn(&mut self, driver: &Driver, side: f64, rng: &mut impl Rng) {
        let goal = FRAC_PI_2 + driver.turn_error * (2.0 * rng.random::<f64>() - 1.0);
        let start = self.pose.theta;
        let skill = if side > 0.0 {
            Skill::Left
        } else {
            Skill::Right
        };
        let ramp = rng.random_range(driver.stick_ramp.0..driver.stick_ramp.1);
        let mut stick: f64 = 0.0;
        let mut released = false;
        for _ in 0..20_000 {
            let remaining = goal - (self.pose.theta - start) * side;
            if !released
                && remaining
                    <= self.omega * self.omega / (2.0 * driver.robot_turn_acceleration) + 0.005
            {
                released = true;
            }
            stick = toward(
                stick,
                if released { 0.0 } else { driver.turn_rate },
                driver.turn_rate * DT / ramp,
            );
            if released && stick == 0.0 && self.omega == 0.0 {
                break;
            }
            let commanded = if stick > 0.0 {
                (stick * (1.0 + 0.05 * normal(rng))).clamp(0.02, 0.6)
            } else {
                0.0
            };
            self.step(driver, 0.0, side * commanded, skill);
        }
    }
}

fn wrap(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

/// Drives `behaviour` in `map` from its start.
///
/// # Panics
/// If the behaviour does not fit the map ([`Behaviour::fits`]).
pub fn drive(
    map: &CorridorMap,
    behaviour: Behaviour,
    driver: &Driver,
    rng: &mut impl Rng,
) -> Drive {
    assert!(
        behaviour.fits(map),
        "{} cannot be driven in {}",
        behaviour.key(),
        map.layout.name
    );
    let mut start = map.start;
    start.theta += driver.start_heading_error * (2.0 * rng.random::<f64>() - 1.0);
    let mut r = Recorder {
        pose: start,
        v: 0.0,
        omega: 0.0,
        poses: Vec::new(),
        actions: Vec::new(),
        skills: Vec::new(),
    };
    let north = FRAC_PI_2;
    r.idle(driver, rng.random_range(driver.idle.0..driver.idle.1));
    match behaviour {
        Behaviour::StraightLeft
        | Behaviour::StraightRight
        | Behaviour::ToIntersection
        | Behaviour::ToEnd => {
            r.straight(driver, north, map.end, rng);
            match behaviour {
                Behaviour::StraightLeft => r.turn(driver, 1.0, rng),
                Behaviour::StraightRight => r.turn(driver, -1.0, rng),
                _ => {}
            }
        }
        Behaviour::InPlaceLeft => r.turn(driver, 1.0, rng),
        Behaviour::InPlaceRight => r.turn(driver, -1.0, rng),
    }
    r.idle(driver, rng.random_range(driver.idle.0..driver.idle.1));
    // The final pose stands as the last row's.
    let Recorder {
        poses,
        actions,
        skills,
        ..
    } = r;
    let segments = segments(map, &poses, &skills);
    Drive {
        behaviour,
        poses,
        actions,
        skills,
        segments,
    }
}

/// The non-idle stretches of `skills` and what each ends facing.
fn segments(map: &CorridorMap, poses: &[Pose], skills: &[Skill]) -> Vec<Segment> {
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..=skills.len() {
        if i == skills.len() || skills[i] != skills[start] {
            if skills[start] != Skill::Idle {
                // The pose the stretch's last command leads to.
                let end = poses.get(i).copied().unwrap_or(poses[i - 1]);
                out.push(Segment {
                    skill: skills[start],
                    start,
                    end: i,
                    terminal: terminal(map, skills[start], end),
                });
            }
            start = i;
        }
    }
    out
}

fn terminal(map: &CorridorMap, skill: Skill, pose: Pose) -> String {
    let ahead = cast(
        &map.grid,
        pose.x,
        pose.y,
        pose.theta,
        Scanner::default().max_range,
    );
    let at_junction =
        map.layout.junction.is_some() && (pose.x - map.end.0).hypot(pose.y - map.end.1) < 0.5;
    let facing = if skill == Skill::Straight && at_junction {
        "intersection"
    } else if ahead >= OPEN_BEYOND {
        "open"
    } else {
        "wall"
    };
    format!("{}-{facing}", skill.key())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::corridor::map::{Junction, Layout};
    use rand::SeedableRng;

    fn tee(left: f64, right: f64) -> CorridorMap {
        CorridorMap::new(Layout {
            name: "t".into(),
            width: 1.6,
            length: 9.0,
            junction: Some(Junction {
                left,
                right,
                ahead: 0.0,
            }),
        })
    }

    #[test]
    fn straight_then_left_ends_facing_the_branch() {
        let map = tee(3.0, 30.0);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let d = drive(&map, Behaviour::StraightLeft, &Driver::default(), &mut rng);
        let skills: Vec<Skill> = d.segments.iter().map(|s| s.skill).collect();
        assert_eq!(skills, vec![Skill::Straight, Skill::Left]);
        assert_eq!(d.segments[0].terminal, "straight-intersection");
        // A 3 m branch: a wall ahead.
        assert_eq!(d.segments[1].terminal, "left-wall");
        let end = *d.poses.last().unwrap();
        assert!(
            (end.x - map.end.0).hypot(end.y - map.end.1) < 0.3,
            "{end:?}"
        );
        assert!(
            (wrap(end.theta - std::f64::consts::PI)).abs() < 0.15,
            "{}",
            end.theta
        );
        // Every pose is clear of the walls.
        assert!(d.poses.iter().all(|p| map.grid.clear(p.x, p.y, 0.3)));
        assert_eq!(d.poses.len(), d.actions.len());
        // Idle at both ends.
        assert_eq!(d.skills[0], Skill::Idle);
        assert_eq!(*d.skills.last().unwrap(), Skill::Idle);
    }

    #[test]
    fn the_long_branch_is_open_and_right_turns_clockwise() {
        let map = tee(3.0, 30.0);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let d = drive(&map, Behaviour::StraightRight, &Driver::default(), &mut rng);
        assert_eq!(d.segments.last().unwrap().terminal, "right-open");
        assert!(d.actions.iter().all(|a| a[1] <= 0.15 + 1e-9));
    }

    #[test]
    fn in_place_turns_do_not_move_and_to_end_stops_at_the_wall() {
        let dead_end = CorridorMap::new(Layout {
            name: "e".into(),
            width: 1.9,
            length: 7.0,
            junction: None,
        });
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let d = drive(
            &dead_end,
            Behaviour::InPlaceLeft,
            &Driver::default(),
            &mut rng,
        );
        assert!(d.actions.iter().all(|a| a[0] == 0.0));
        assert_eq!(d.segments.len(), 1);
        assert_eq!(d.segments[0].terminal, "left-wall");
        let d = drive(&dead_end, Behaviour::ToEnd, &Driver::default(), &mut rng);
        assert_eq!(
            d.segments
                .iter()
                .map(|s| s.terminal.as_str())
                .collect::<Vec<_>>(),
            vec!["straight-wall"]
        );
        // 45 rows a second, about 4.7 m at under 0.5 m/s: at least 9 s.
        assert!(d.poses.len() as f64 / ACTION_HZ > 9.0);
        assert!(
            !Behaviour::ToEnd.fits(&tee(1.0, 0.0))
                && !Behaviour::StraightRight.fits(&tee(1.0, 0.0))
        );
    }

    #[test]
    fn course_corrections_happen_and_stay_small() {
        let map = CorridorMap::new(Layout {
            name: "long".into(),
            width: 2.3,
            length: 25.0,
            junction: None,
        });
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let d = drive(&map, Behaviour::ToEnd, &Driver::default(), &mut rng);
        let bursts = d
            .actions
            .windows(2)
            .filter(|w| w[0][1] == 0.0 && w[1][1] != 0.0)
            .count();
        assert!(bursts >= 3, "{bursts}");
        let driver = Driver::default();
        assert!(
            d.actions
                .iter()
                .all(|a| a[1].abs() <= driver.max_correction + 1e-12)
        );
        assert!(
            d.segments.len() == 1,
            "corrections are part of the straight skill"
        );
    }
}
