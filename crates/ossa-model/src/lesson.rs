//! Guided lessons of the rotation lab, as data: a small JSON format (`assets/lessons/*.json`)
//! that a teacher can write, parsed and checked here, without any UI.
//!
//! A lesson is a list of steps. Each step has a sentence, an optional one-click setup (which page
//! of the lab, which chart, which angles, which interpolation keys) and a `done_when` check that
//! the app evaluates every frame against [`Facts`] (what the lab shows at that moment):
//!
//! ```json
//! {"id": "gimbal-lock", "title": "Gimbal lock", "document": "builtin:gimbal",
//!  "steps": [{"text": "Make the x and z sliders do the same thing.",
//!             "setup": {"tab": "gimbal", "chart": "ZYX", "euler_deg": [0, 30, 0]},
//!             "done_when": {"kind": "reachable_directions", "equals": 2, "within_deg": 0.5}}]}
//! ```

use glam::DQuat;
use serde::Deserialize;

use crate::joint::Chart;
use crate::rotation::{self, EulerOrder};

/// The lab pages a step may show, as lesson files name them.
pub const TABS: [&str; 5] = [
    "gimbal",
    "representations",
    "interpolation",
    "algebra",
    "lesson",
];
/// The most steps a lesson may have.
pub const MAX_STEPS: usize = 64;
/// The most interpolation keys a setup may give.
pub const MAX_KEYS: usize = 6;

/// A lesson: a title and its steps.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lesson {
    /// A short name (`gimbal-lock`), used by `ossa lab --lesson`.
    pub id: String,
    /// The title shown above the steps.
    pub title: String,
    /// A document the lesson needs (`builtin:gimbal`), opened when the lesson starts.
    #[serde(default)]
    pub document: Option<String>,
    /// The steps, in order.
    pub steps: Vec<Step>,
}

/// One step of a lesson.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// A short heading.
    #[serde(default)]
    pub title: String,
    /// The sentence: what to look at and what to do.
    pub text: String,
    /// The state the step's "Set up" button puts the lab in.
    #[serde(default)]
    pub setup: Setup,
    /// When the step counts as done.
    pub done_when: Check,
}

/// A state of the lab to set up with one click (every field optional).
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Setup {
    /// The lab page to show.
    pub tab: Option<String>,
    /// The joint's chart: an Euler order (`ZYX`, `zxz`), `quaternion` or `rotation_vector`.
    pub chart: Option<String>,
    /// The joint's Euler angles in degrees (letter order of the chart's order).
    pub euler_deg: Option<[f64; 3]>,
    /// The comparator's keys as intrinsic ZYX Euler angles in degrees.
    pub keys_zyx_deg: Option<Vec<[f64; 3]>>,
    /// The comparator's shortest-arc toggle.
    pub shortest_arc: Option<bool>,
}

/// A condition on [`Facts`].
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Check {
    /// The student pressed "Done" (a step to read or discuss).
    Acknowledged,
    /// The three Euler angles reach this many independent directions (2 in lock), counting
    /// angles within `within_deg` of lock as locked.
    ReachableDirections {
        /// 3 or 2.
        equals: usize,
        /// How near lock counts as lock, degrees (exact lock when absent).
        #[serde(default)]
        within_deg: Option<f64>,
    },
    /// The joint is on this chart (an Euler order, `euler` for any, `quaternion`,
    /// `rotation_vector`).
    Chart {
        /// The chart's name.
        is: String,
    },
    /// The lab shows this page.
    Tab {
        /// The page's name (one of [`TABS`]).
        is: String,
    },
    /// The bone turned at least this much about the missing axis of the gimbal challenge.
    MissingAxisTurned {
        /// Degrees.
        min_deg: f64,
    },
    /// A typed matrix that is not a rotation waits for its repair.
    MatrixNotRotation,
    /// q₁q₂ and q₂q₁ are different rotations on the algebra page.
    ProductsDiffer,
    /// The comparator's first two keys are at least this far apart.
    KeysApart {
        /// Degrees.
        min_deg: f64,
    },
    /// The comparator goes the long way round (shortest arc off, keys in opposite hemispheres).
    LongWay,
    /// The comparator's shortest-arc toggle is in this state.
    ShortestArc {
        /// On or off.
        is: bool,
    },
    /// The comparator shows this method (`euler`, `matrix`, `nlerp`, `slerp`, `squad`, …).
    MethodShown {
        /// The method's name.
        name: String,
    },
    /// Every one of these holds.
    All {
        /// The conditions.
        of: Vec<Check>,
    },
}

/// What the lab shows this frame: everything a check reads.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Facts {
    /// The lab page shown (lower case).
    pub tab: String,
    /// The lab joint's chart.
    pub chart: Option<Chart>,
    /// The lab joint's coordinates.
    pub coords: Vec<f64>,
    /// The lab joint's rotation.
    pub rotation: Option<DQuat>,
    /// Degrees turned about the missing axis since the challenge started.
    pub missing_axis_turned_deg: f64,
    /// A typed non-rotation matrix is pending.
    pub typed_matrix_pending: bool,
    /// q₁q₂ ≠ q₂q₁ on the algebra page.
    pub products_differ: bool,
    /// How many comparator keys there are.
    pub comparator_keys: usize,
    /// The angle between the first two keys, radians.
    pub comparator_angle: Option<f64>,
    /// The comparator goes the long way round.
    pub comparator_long_way: bool,
    /// The comparator's shortest-arc toggle.
    pub shortest_arc: bool,
    /// The names of the methods the comparator shows.
    pub methods_shown: Vec<String>,
    /// The student pressed "Done" on this step.
    pub acknowledged: bool,
}

/// Why a lesson file was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LessonError {
    /// Not JSON of the lesson format.
    #[error("{source_name}: not a lesson: {message}")]
    Format {
        /// The file (or built-in name).
        source_name: String,
        /// serde_json's message (with line and column).
        message: String,
    },
    /// A value the format does not allow.
    #[error("{source_name}: step {step}: {message}")]
    Invalid {
        /// The file (or built-in name).
        source_name: String,
        /// The step, counted from 1 (0: the lesson itself).
        step: usize,
        /// What is wrong.
        message: String,
    },
}

/// The chart named `name`: an Euler order (`ZYX`, `zxz`), `quaternion` or `rotation_vector`.
pub fn parse_chart(name: &str) -> Option<Chart> {
    match name {
        "quaternion" => Some(Chart::Quaternion),
        "rotation_vector" => Some(Chart::RotationVector),
        other => EulerOrder::parse(other).map(|order| Chart::Euler { order }),
    }
}

impl Lesson {
    /// Parses and checks a lesson from JSON `text`; `source_name` names it in errors.
    pub fn from_json(text: &str, source_name: &str) -> Result<Lesson, LessonError> {
        let lesson: Lesson = serde_json::from_str(text).map_err(|e| LessonError::Format {
            source_name: source_name.to_string(),
            message: e.to_string(),
        })?;
        lesson.validate(source_name)?;
        Ok(lesson)
    }

    /// Checks the step count, tab and chart names, angles and key counts.
    fn validate(&self, source_name: &str) -> Result<(), LessonError> {
        let invalid = |step: usize, message: String| LessonError::Invalid {
            source_name: source_name.to_string(),
            step,
            message,
        };
        if self.steps.is_empty() || self.steps.len() > MAX_STEPS {
            return Err(invalid(
                0,
                format!("needs 1 to {MAX_STEPS} steps, has {}", self.steps.len()),
            ));
        }
        for (i, step) in self.steps.iter().enumerate() {
            step.validate().map_err(|m| invalid(i + 1, m))?;
        }
        Ok(())
    }
}

impl Step {
    /// What is wrong with the step, if anything.
    fn validate(&self) -> Result<(), String> {
        let s = &self.setup;
        if let Some(tab) = &s.tab
            && !TABS.contains(&tab.as_str())
        {
            return Err(format!("unknown tab '{tab}' (known: {})", TABS.join(", ")));
        }
        let chart = s
            .chart
            .as_deref()
            .map(|c| parse_chart(c).ok_or(c))
            .transpose();
        let chart = chart.map_err(|c| format!("unknown chart '{c}'"))?;
        if let Some(angles) = s.euler_deg {
            if angles.iter().any(|a| !a.is_finite()) {
                return Err("euler_deg must be finite".into());
            }
            if chart.is_some_and(|c| !matches!(c, Chart::Euler { .. })) {
                return Err("euler_deg needs an Euler chart".into());
            }
        }
        if let Some(keys) = &s.keys_zyx_deg
            && (keys.len() < 2
                || keys.len() > MAX_KEYS
                || keys.iter().flatten().any(|a| !a.is_finite()))
        {
            return Err(format!("keys_zyx_deg needs 2 to {MAX_KEYS} finite keys"));
        }
        self.done_when.validate()
    }
}

impl Check {
    /// What is wrong with the check, if anything.
    fn validate(&self) -> Result<(), String> {
        match self {
            Check::ReachableDirections { equals, within_deg } => {
                if !(1..=3).contains(equals) {
                    return Err(format!(
                        "reachable_directions equals {equals}: must be 1 to 3"
                    ));
                }
                if within_deg.is_some_and(|d| !(d.is_finite() && (0.0..=45.0).contains(&d))) {
                    return Err("within_deg must be between 0 and 45".into());
                }
                Ok(())
            }
            Check::Chart { is } if is != "euler" && parse_chart(is).is_none() => {
                Err(format!("unknown chart '{is}'"))
            }
            Check::Tab { is } if !TABS.contains(&is.as_str()) => Err(format!("unknown tab '{is}'")),
            Check::MissingAxisTurned { min_deg } | Check::KeysApart { min_deg }
                if !min_deg.is_finite() =>
            {
                Err("min_deg must be finite".into())
            }
            Check::All { of } => of.iter().try_for_each(Check::validate),
            _ => Ok(()),
        }
    }

    /// Whether the check asks for a "Done" press (alone or among others).
    pub fn asks_acknowledgement(&self) -> bool {
        match self {
            Check::Acknowledged => true,
            Check::All { of } => of.iter().any(Check::asks_acknowledgement),
            _ => false,
        }
    }

    /// Whether the check holds for `facts`.
    pub fn holds(&self, facts: &Facts) -> bool {
        match self {
            Check::Acknowledged => facts.acknowledged,
            Check::ReachableDirections { equals, within_deg } => {
                reachable_directions(facts, *within_deg) == Some(*equals)
            }
            Check::Chart { is } => match (facts.chart, parse_chart(is)) {
                (Some(Chart::Euler { .. }), _) if is == "euler" => true,
                (Some(c), Some(wanted)) => c == wanted,
                _ => false,
            },
            Check::Tab { is } => facts.tab == *is,
            Check::MissingAxisTurned { min_deg } => facts.missing_axis_turned_deg >= *min_deg,
            Check::MatrixNotRotation => facts.typed_matrix_pending,
            Check::ProductsDiffer => facts.products_differ,
            Check::KeysApart { min_deg } => facts
                .comparator_angle
                .is_some_and(|a| a.to_degrees() >= *min_deg),
            Check::LongWay => facts.comparator_long_way,
            Check::ShortestArc { is } => facts.shortest_arc == *is,
            Check::MethodShown { name } => facts.methods_shown.iter().any(|m| m == name),
            Check::All { of } => of.iter().all(|c| c.holds(facts)),
        }
    }
}

/// How many independent directions the lab joint's angles reach: the rank of the Euler map's
/// Jacobian on an Euler chart (angles within `within_deg` of lock count as locked), 3 on charts
/// without lock, `None` without a joint.
pub fn reachable_directions(facts: &Facts, within_deg: Option<f64>) -> Option<usize> {
    match facts.chart? {
        Chart::Euler { order } => {
            let c = facts.coords.get(..3)?;
            let tolerance = within_deg.map_or(rotation::GIMBAL_LOCK_TOLERANCE, f64::to_radians);
            Some(rotation::reachable_directions(
                order,
                [c[0], c[1], c[2]],
                tolerance,
            ))
        }
        _ => Some(3),
    }
}

/// A lesson in progress: the step shown and which steps were done.
#[derive(Clone, Debug, PartialEq)]
pub struct LessonRun {
    /// The lesson.
    pub lesson: Lesson,
    /// The step shown (index).
    pub step: usize,
    /// Which steps were done (a done step stays done until reset).
    pub done: Vec<bool>,
    /// "Done" pressed on the shown step.
    pub acknowledged: bool,
}

impl LessonRun {
    /// The lesson at step 1, nothing done.
    pub fn new(lesson: Lesson) -> LessonRun {
        let n = lesson.steps.len();
        LessonRun {
            lesson,
            step: 0,
            done: vec![false; n],
            acknowledged: false,
        }
    }

    /// The step shown.
    pub fn current(&self) -> &Step {
        &self.lesson.steps[self.step.min(self.lesson.steps.len() - 1)]
    }

    /// Evaluates the shown step's check on `facts` (with this run's "Done" press); marks it done
    /// when it holds and returns whether it is done.
    pub fn update(&mut self, facts: &Facts) -> bool {
        let facts_ack;
        let facts = if self.acknowledged {
            facts_ack = Facts {
                acknowledged: true,
                ..facts.clone()
            };
            &facts_ack
        } else {
            facts
        };
        if self.current().done_when.holds(facts)
            && let Some(d) = self.done.get_mut(self.step)
        {
            *d = true;
        }
        self.is_done()
    }

    /// Whether the shown step is done.
    pub fn is_done(&self) -> bool {
        self.done.get(self.step).copied().unwrap_or(false)
    }

    /// To the next step (stays on the last); returns whether it moved.
    pub fn next_step(&mut self) -> bool {
        let moved = self.step + 1 < self.lesson.steps.len();
        if moved {
            self.step += 1;
            self.acknowledged = false;
        }
        moved
    }

    /// To the previous step; returns whether it moved.
    pub fn previous_step(&mut self) -> bool {
        let moved = self.step > 0;
        if moved {
            self.step -= 1;
            self.acknowledged = false;
        }
        moved
    }

    /// Back to step 1 with nothing done.
    pub fn reset(&mut self) {
        self.step = 0;
        self.acknowledged = false;
        self.done.iter_mut().for_each(|d| *d = false);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_step(check: &str) -> String {
        format!(
            r#"{{"id": "t", "title": "T", "steps": [{{"text": "Do it.", "setup": {{"tab": "gimbal", "chart": "ZYX"}}, "done_when": {check}}}]}}"#
        )
    }

    #[test]
    fn a_lesson_parses_and_its_check_follows_the_facts() {
        let text = one_step(r#"{"kind": "reachable_directions", "equals": 2}"#);
        let lesson = Lesson::from_json(&text, "t.json").expect("valid");
        let mut run = LessonRun::new(lesson);
        let mut facts = Facts {
            chart: Some(Chart::Euler {
                order: EulerOrder::ZYX,
            }),
            coords: vec![0.3, 0.4, 0.1],
            ..Facts::default()
        };
        assert!(!run.update(&facts), "away from lock: 3 directions");
        facts.coords[1] = std::f64::consts::FRAC_PI_2;
        assert!(run.update(&facts), "in lock: 2 directions");
        facts.coords[1] = 0.4;
        assert!(run.update(&facts), "a done step stays done");
        run.reset();
        assert!(!run.update(&facts));
    }

    #[test]
    fn near_lock_counts_within_the_given_degrees() {
        let lesson = Lesson::from_json(
            &one_step(r#"{"kind": "reachable_directions", "equals": 2, "within_deg": 1.0}"#),
            "t",
        )
        .expect("valid");
        let facts = |deg: f64| Facts {
            chart: Some(Chart::Euler {
                order: EulerOrder::ZYX,
            }),
            coords: vec![0.0, deg.to_radians(), 0.0],
            ..Facts::default()
        };
        let check = &lesson.steps[0].done_when;
        assert!(check.holds(&facts(89.8)));
        assert!(!check.holds(&facts(85.0)));
        // A quaternion chart never locks.
        let q = Facts {
            chart: Some(Chart::Quaternion),
            ..facts(90.0)
        };
        assert!(!check.holds(&q));
    }

    #[test]
    fn bad_lessons_are_refused_with_the_place() {
        let e = Lesson::from_json("{", "x.json").expect_err("not JSON");
        assert!(e.to_string().starts_with("x.json: not a lesson"), "{e}");
        let e = Lesson::from_json(&one_step(r#"{"kind": "tab", "is": "kitchen"}"#), "x.json")
            .expect_err("bad tab");
        assert_eq!(e.to_string(), "x.json: step 1: unknown tab 'kitchen'");
        let e = Lesson::from_json(&one_step(r#"{"kind": "nonsense"}"#), "x.json")
            .expect_err("bad kind");
        assert!(e.to_string().contains("unknown variant"), "{e}");
        let empty = r#"{"id": "t", "title": "T", "steps": []}"#;
        assert!(Lesson::from_json(empty, "x").is_err());
    }

    #[test]
    fn next_previous_and_acknowledge() {
        let text = r#"{"id": "t", "title": "T", "steps": [
            {"text": "a", "done_when": {"kind": "acknowledged"}},
            {"text": "b", "done_when": {"kind": "all", "of": [{"kind": "shortest_arc", "is": false}, {"kind": "long_way"}]}}]}"#;
        let mut run = LessonRun::new(Lesson::from_json(text, "t").expect("valid"));
        let facts = Facts::default();
        assert!(!run.update(&facts));
        run.acknowledged = true;
        assert!(run.update(&facts));
        assert!(run.next_step() && !run.next_step());
        assert!(!run.update(&facts));
        let long = Facts {
            comparator_long_way: true,
            ..Facts::default()
        };
        assert!(run.update(&long));
        assert!(run.previous_step() && run.is_done() && !run.previous_step());
    }
}
