//! Foot plants: when a contact joint stands on the floor.
//!
//! Per joint and frame three signals, all as fractions of the skeleton's height `H` so that units
//! do not matter ([`FootSignals`]): the height above *that joint's own* floor (its lowest point
//! over the clip, or a floor the user sets), the horizontal speed (H/s) and the horizontal
//! acceleration (H/s²), both from central differences over a window of ±`derivative_window`
//! seconds, so that capture jitter at high frame rates does not look like motion.
//!
//! A frame *seeds* a plant when the joint is low, slow **and** not accelerating
//! (`height_on`, `speed_on`, `acceleration_on`); a plant is a run of frames that are low and slow
//! by the looser `height_off`, `speed_off` (hysteresis, grown both ways from its seeds) lasting at
//! least `min_duration` seconds. The speed gate is loose (0.15 H/s ≈ 25 cm/s for a person): a
//! skating foot slides at a few cm/s, a swinging one at metres per second; low speed alone also
//! holds at the top of a swing or while a foot hovers before landing, which the height gate and the
//! acceleration gate (a swing's turning points accelerate hard) reject.

use std::ops::RangeInclusive;

use glam::{Vec2, Vec3};
use serde::{Deserialize, Serialize};

use super::feet::Foot;
use super::motion::WorldPositions;
use super::{MocapError, check_setting};
use crate::skeleton::Skeleton;

/// One plant: joint `foot` stands still from frame `start` to frame `end` (inclusive) at
/// `position`.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    /// The contact joint (bone index).
    pub foot: usize,
    /// First planted frame (0-based).
    pub start: usize,
    /// Last planted frame (inclusive).
    pub end: usize,
    /// Where the joint stands: its mean position over the plant, at its floor's height.
    pub position: Vec3,
    /// How sure detection is, 0 to 1 (1 for plants the user made).
    pub confidence: f32,
}

impl Plant {
    /// The planted frames.
    pub fn frames(&self) -> RangeInclusive<usize> {
        self.start..=self.end
    }

    /// Frames from `f` to the plant (0 inside it).
    pub fn distance(&self, f: usize) -> usize {
        if f < self.start {
            self.start - f
        } else {
            f.saturating_sub(self.end)
        }
    }
}

/// Detection thresholds: heights as fractions of the skeleton's height H, speeds in H/s,
/// accelerations in H/s², times in seconds.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PlantSettings {
    /// A plant starts only below this height above the joint's floor.
    pub height_on: f64,
    /// A plant lasts while below this height (≥ `height_on`).
    pub height_off: f64,
    /// A plant starts only below this horizontal speed.
    pub speed_on: f64,
    /// A plant lasts while below this horizontal speed (≥ `speed_on`).
    pub speed_off: f64,
    /// A plant starts only below this horizontal acceleration.
    pub acceleration_on: f64,
    /// Shorter runs are not plants.
    pub min_duration: f64,
    /// Half-width of the central differences for speed and acceleration.
    pub derivative_window: f64,
    /// The floor's height (world, file units) for every joint; `None`: each joint's lowest point.
    pub floor: Option<f64>,
}

impl Default for PlantSettings {
    fn default() -> Self {
        PlantSettings {
            height_on: 0.025,
            height_off: 0.04,
            speed_on: 0.15,
            speed_off: 0.3,
            acceleration_on: 3.0,
            min_duration: 0.1,
            derivative_window: 0.025,
            floor: None,
        }
    }
}

impl PlantSettings {
    /// Refuses thresholds out of range (naming the setting).
    pub fn validate(&self) -> Result<(), MocapError> {
        check_setting("height_on", self.height_on, 1e-6, 1.0, "1e-6 to 1")?;
        let h = self.height_on;
        check_setting("height_off", self.height_off, h, 1.0, "height_on to 1")?;
        check_setting("speed_on", self.speed_on, 1e-6, 100.0, "1e-6 to 100")?;
        let s = self.speed_on;
        check_setting("speed_off", self.speed_off, s, 100.0, "speed_on to 100")?;
        check_setting(
            "acceleration_on",
            self.acceleration_on,
            1e-6,
            1e6,
            "1e-6 to 1e6",
        )?;
        check_setting("min_duration", self.min_duration, 0.0, 60.0, "0 to 60 s")?;
        check_setting(
            "derivative_window",
            self.derivative_window,
            0.0,
            1.0,
            "0 to 1 s",
        )?;
        if let Some(floor) = self.floor {
            check_setting("floor", floor, -1e12, 1e12, "a finite height")?;
        }
        Ok(())
    }

    /// The derivative half-width in frames (at least 1).
    pub fn window_frames(&self, frame_time: f64) -> usize {
        ((self.derivative_window / frame_time).round() as usize).max(1)
    }
}

/// One joint's signals over a clip, as fractions of the skeleton's height (per second for the
/// speed, per second² for the acceleration): what detection reads and what the UI plots.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FootSignals {
    /// The floor under this joint (world height, file units).
    pub floor: f64,
    /// Height above the floor per frame (H).
    pub height: Vec<f64>,
    /// Horizontal speed per frame (H/s).
    pub speed: Vec<f64>,
    /// Horizontal acceleration per frame (H/s²).
    pub acceleration: Vec<f64>,
}

impl FootSignals {
    /// The signals of `bone` over `positions`; `height` is the skeleton's height, `window` the
    /// derivative half-width in frames, `floor` as in [`PlantSettings::floor`].
    pub fn of(
        positions: &WorldPositions,
        bone: usize,
        frame_time: f64,
        height: f64,
        window: usize,
        floor: Option<f64>,
    ) -> FootSignals {
        let n = positions.frames();
        let at = |f: usize| positions.at(f, bone);
        let floor = floor
            .unwrap_or_else(|| f64::from((0..n).map(|f| at(f).y).fold(f32::INFINITY, f32::min)));
        let span = |f: usize| (f.saturating_sub(window), (f + window).min(n - 1));
        let velocity: Vec<Vec2> = (0..n)
            .map(|f| {
                let (a, b) = span(f);
                let d = at(b) - at(a);
                Vec2::new(d.x, d.z) / ((b - a).max(1) as f32 * frame_time as f32)
            })
            .collect();
        let acceleration = (0..n)
            .map(|f| {
                let (a, b) = span(f);
                let dv = velocity[b] - velocity[a];
                f64::from(dv.length()) / ((b - a).max(1) as f64 * frame_time) / height
            })
            .collect();
        FootSignals {
            floor,
            height: (0..n)
                .map(|f| (f64::from(at(f).y) - floor) / height)
                .collect(),
            speed: velocity
                .iter()
                .map(|v| f64::from(v.length()) / height)
                .collect(),
            acceleration,
        }
    }
}

/// Finds the plants of `feet` in a motion: validate, then run.
#[derive(Clone, Debug)]
pub struct PlantDetectionJob<'a> {
    /// The skeleton (its height sets the scale).
    pub skeleton: &'a Skeleton,
    /// World positions of every bone at every frame.
    pub positions: &'a WorldPositions,
    /// Seconds between frames.
    pub frame_time: f64,
    /// The contact joints to look at.
    pub feet: &'a [Foot],
    /// Thresholds.
    pub settings: PlantSettings,
}

impl PlantDetectionJob<'_> {
    /// Refuses input the job cannot run on, saying what is wrong.
    pub fn validate(&self) -> Result<(), MocapError> {
        self.settings.validate()?;
        check_setting("frame_time", self.frame_time, 1e-6, 10.0, "1e-6 to 10 s")?;
        if self.positions.bones != self.skeleton.len() {
            return Err(MocapError::Layout {
                expected: self.skeleton.len(),
                found: self.positions.bones,
            });
        }
        if self.positions.frames() < 2 {
            return Err(MocapError::TooFewFrames(self.positions.frames()));
        }
        if self.feet.is_empty() {
            return Err(MocapError::NoFeet);
        }
        if let Some(f) = self.feet.iter().find(|f| f.bone >= self.skeleton.len()) {
            return Err(MocapError::UnknownBone(f.name.clone()));
        }
        Ok(())
    }

    /// The plants of every foot, foot by foot (in `feet` order), each in frame order.
    pub fn run(&self) -> Result<Vec<Plant>, MocapError> {
        self.validate()?;
        let height = super::skeleton_height(self.skeleton);
        let window = self.settings.window_frames(self.frame_time);
        let mut plants = Vec::new();
        for foot in self.feet {
            let signals = FootSignals::of(
                self.positions,
                foot.bone,
                self.frame_time,
                height,
                window,
                self.settings.floor,
            );
            self.plants_of(foot.bone, &signals, &mut plants);
        }
        Ok(plants)
    }

    /// Appends the plants of joint `bone` with `signals` to `out`.
    fn plants_of(&self, bone: usize, signals: &FootSignals, out: &mut Vec<Plant>) {
        let s = &self.settings;
        let n = signals.height.len();
        let seed = |f: usize| {
            signals.height[f] < s.height_on
                && signals.speed[f] < s.speed_on
                && signals.acceleration[f] < s.acceleration_on
        };
        let low_and_slow =
            |f: usize| signals.height[f] < s.height_off && signals.speed[f] < s.speed_off;
        let mut f = 0;
        while f < n {
            if !low_and_slow(f) {
                f += 1;
                continue;
            }
            let start = f;
            while f < n && low_and_slow(f) {
                f += 1;
            }
            let end = f - 1;
            let long = (end - start + 1) as f64 * self.frame_time >= s.min_duration;
            if long && (start..=end).any(seed) {
                out.push(self.plant(bone, start, end, signals));
            }
        }
    }

    /// The plant of `bone` over `start..=end`: its mean position on its floor, and a confidence
    /// from how far inside the thresholds the frames lie and how long the plant is.
    fn plant(&self, bone: usize, start: usize, end: usize, signals: &FootSignals) -> Plant {
        let s = &self.settings;
        let count = (end - start + 1) as f64;
        let mean = (start..=end)
            .map(|f| self.positions.at(f, bone).as_dvec3())
            .sum::<glam::DVec3>()
            / count;
        let margin: f64 = (start..=end)
            .map(|f| {
                let h = 1.0 - signals.height[f] / s.height_off;
                let v = 1.0 - signals.speed[f] / s.speed_off;
                h.min(v).clamp(0.0, 1.0)
            })
            .sum::<f64>()
            / count;
        let length = (count * self.frame_time / (2.0 * s.min_duration).max(1e-9)).min(1.0);
        Plant {
            foot: bone,
            start,
            end,
            position: Vec3::new(mean.x as f32, signals.floor as f32, mean.z as f32),
            confidence: (margin.sqrt() * length) as f32,
        }
    }
}
