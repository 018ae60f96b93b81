//! Setups and scenarios (Table 1 of the paper): the setup file format, its
//! loader, and the built-in setups kept in `examples/setups/`.
//!
//! # File format
//!
//! A setup file is TOML naming its layout (a path relative to the setup
//! file) and listing its scenarios, each with the robots' start poses
//! (`[x, y, heading]`: metres, metres, degrees counter-clockwise from east)
//! and the target positions (`[x, y]`, metres):
//!
//! ```toml
//! id = "1"
//! purpose = "learning"
//! layout = "../layouts/8rooms.toml"
//! max_steps = 1000
//!
//! [[scenario]]
//! robots = [[1.2, 5.3, 90.0], [2.0, 5.3, -45.0]]
//! targets = [[3.1, 2.2], [10.6, 11.5]]
//! ```
//!
//! Every robot must start on the floor clear of walls and other robots; every
//! target must lie on the floor. The built-in files are generated from a seed
//! by [`crate::generate`] and checked against it by `sim/tests/setups.rs`.

use std::path::Path;
use std::sync::Arc;

use serde::Deserialize;

use crate::error::SimError;
use crate::geometry::{Point, Pose};
use crate::layout::{Layout, parse_layout};
use crate::robot::RADIUS;

/// One episode's starting state: a layout, where the robots start and where
/// the targets are.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// A readable name, e.g. `setup 1 scenario 3` (scenarios count from 0, as
    /// in configurations, `srmc sim --scenario` and reports).
    pub name: String,
    pub layout: Arc<Layout>,
    pub robots: Vec<Pose>,
    pub targets: Vec<Point>,
    /// `t_max` of equation (2).
    pub max_steps: usize,
}

impl Scenario {
    /// A hash of everything that decides how the scenario simulates (its
    /// layout, start poses, targets and step limit; not its name): what a
    /// learning checkpoint is keyed by, so that it never resumes on other
    /// scenarios.
    pub fn digest(&self) -> u64 {
        let mut bytes = Vec::new();
        self.layout.digest_into(&mut bytes);
        let counts = [self.robots.len(), self.targets.len(), self.max_steps];
        let numbers = self
            .robots
            .iter()
            .flat_map(|r| [r.position.x, r.position.y, r.heading])
            .chain(self.targets.iter().flat_map(|t| [t.x, t.y]));
        for c in counts {
            bytes.extend_from_slice(&(c as u64).to_le_bytes());
        }
        for x in numbers {
            bytes.extend_from_slice(&x.to_bits().to_le_bytes());
        }
        srm_runtime::hash(&bytes)
    }
}

/// A hash of the [`Scenario::digest`]s of `scenarios`, in order.
pub fn digest_of(scenarios: &[Scenario]) -> u64 {
    let bytes: Vec<u8> = scenarios
        .iter()
        .flat_map(|s| s.digest().to_le_bytes())
        .collect();
    srm_runtime::hash(&bytes)
}

/// A setup of Table 1: its scenarios share a purpose and usually a layout.
#[derive(Clone, Debug, PartialEq)]
pub struct Setup {
    pub id: String,
    pub purpose: String,
    /// The seed the scenarios were generated from, if the file records it.
    pub seed: Option<u64>,
    pub scenarios: Vec<Scenario>,
}

/// The layout files shipped in `examples/layouts/`, by file name.
pub const BUILTIN_LAYOUTS: &[(&str, &str)] = &[
    (
        "5rooms.toml",
        include_str!("../../examples/layouts/5rooms.toml"),
    ),
    (
        "6rooms.toml",
        include_str!("../../examples/layouts/6rooms.toml"),
    ),
    (
        "8rooms.toml",
        include_str!("../../examples/layouts/8rooms.toml"),
    ),
    (
        "8rooms_narrow.toml",
        include_str!("../../examples/layouts/8rooms_narrow.toml"),
    ),
    (
        "10rooms.toml",
        include_str!("../../examples/layouts/10rooms.toml"),
    ),
    (
        "12rooms.toml",
        include_str!("../../examples/layouts/12rooms.toml"),
    ),
    (
        "16rooms.toml",
        include_str!("../../examples/layouts/16rooms.toml"),
    ),
    (
        "30rooms.toml",
        include_str!("../../examples/layouts/30rooms.toml"),
    ),
];

/// The setup files shipped in `examples/setups/`: id and file text.
pub const BUILTIN_SETUPS: &[(&str, &str)] = &[
    ("1", include_str!("../../examples/setups/setup1.toml")),
    ("2", include_str!("../../examples/setups/setup2.toml")),
    ("3-15", include_str!("../../examples/setups/setup3-15.toml")),
    ("3-20", include_str!("../../examples/setups/setup3-20.toml")),
    ("3-25", include_str!("../../examples/setups/setup3-25.toml")),
    ("3-30", include_str!("../../examples/setups/setup3-30.toml")),
    ("3-35", include_str!("../../examples/setups/setup3-35.toml")),
    ("4a", include_str!("../../examples/setups/setup4a.toml")),
    ("4b", include_str!("../../examples/setups/setup4b.toml")),
    ("4c", include_str!("../../examples/setups/setup4c.toml")),
    ("5a", include_str!("../../examples/setups/setup5a.toml")),
    ("5b", include_str!("../../examples/setups/setup5b.toml")),
    ("5c", include_str!("../../examples/setups/setup5c.toml")),
    ("6", include_str!("../../examples/setups/setup6.toml")),
];

/// The ids [`builtin_setup`] accepts: those of [`BUILTIN_SETUPS`], and `3`
/// for all of setup 3's robot counts together.
pub fn builtin_setup_ids() -> impl Iterator<Item = &'static str> {
    // `3`, all five robot counts, stands before its parts.
    BUILTIN_SETUPS.iter().flat_map(|&(id, _)| {
        let whole = (id == "3-15").then_some("3");
        whole.into_iter().chain(std::iter::once(id))
    })
}

/// A built-in setup of Table 1 by id: `1`, `2`, `3-15` .. `3-35` (or `3` for
/// all five robot counts, 30 scenarios), `4a` .. `4c`, `5a` .. `5c`, `6`.
/// Works from any directory: the files are compiled in.
pub fn builtin_setup(id: &str) -> Result<Setup, SimError> {
    if id == "3" {
        let mut all = Setup {
            id: "3".into(),
            purpose: String::new(),
            seed: None,
            scenarios: Vec::new(),
        };
        for (sub, _) in BUILTIN_SETUPS.iter().filter(|(s, _)| s.starts_with("3-")) {
            let s = builtin_setup(sub)?;
            all.purpose = s.purpose;
            all.seed = s.seed;
            all.scenarios.extend(s.scenarios);
        }
        return Ok(all);
    }
    let Some(&(_, text)) = BUILTIN_SETUPS.iter().find(|(s, _)| *s == id) else {
        let ids: Vec<_> = builtin_setup_ids().collect();
        return Err(SimError::new(
            &format!("setup {id}"),
            format!("no such built-in setup; choose one of {}", ids.join(", ")),
        ));
    };
    parse_setup(&format!("examples/setups/setup{id}.toml"), text, &|name| {
        let file = Path::new(name)
            .file_name()
            .and_then(|f| f.to_str())
            .unwrap_or(name);
        match BUILTIN_LAYOUTS.iter().find(|(f, _)| *f == file) {
            Some(&(f, text)) => parse_layout(&format!("examples/layouts/{f}"), text),
            None => Err(SimError::new(name, "no such built-in layout")),
        }
    })
}

/// A built-in layout by name (`8rooms`, `30rooms`, ... or the file name).
pub fn builtin_layout(name: &str) -> Result<Layout, SimError> {
    let file = if name.ends_with(".toml") {
        name.to_string()
    } else {
        format!("{name}.toml")
    };
    match BUILTIN_LAYOUTS.iter().find(|(f, _)| *f == file) {
        Some(&(f, text)) => parse_layout(&format!("examples/layouts/{f}"), text),
        None => {
            let names: Vec<_> = BUILTIN_LAYOUTS
                .iter()
                .map(|(f, _)| f.trim_end_matches(".toml"))
                .collect();
            Err(SimError::new(
                name,
                format!(
                    "no such built-in layout; choose one of {}",
                    names.join(", ")
                ),
            ))
        }
    }
}

/// Reads a setup file and the layout it names (relative to the setup file).
pub fn load_setup(path: impl AsRef<Path>) -> Result<Setup, SimError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| SimError::new(&file, format!("cannot read the setup: {e}")))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    parse_setup(&file, &text, &|name| {
        crate::layout::load_layout(dir.join(name))
    })
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SetupFile {
    id: String,
    #[serde(default)]
    purpose: String,
    layout: toml::Spanned<String>,
    max_steps: toml::Spanned<i64>,
    #[serde(default)]
    seed: Option<u64>,
    #[serde(default)]
    scenario: Vec<toml::Spanned<ScenarioFile>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    robots: Vec<toml::Spanned<[f64; 3]>>,
    targets: Vec<toml::Spanned<[f64; 2]>>,
}

/// Parses the text of a setup file; `load` reads the layout it names.
pub fn parse_setup(
    file: &str,
    text: &str,
    load: &dyn Fn(&str) -> Result<Layout, SimError>,
) -> Result<Setup, SimError> {
    let err = |at: usize, msg: String| SimError::at_char(file, text, at, msg);
    let raw: SetupFile = toml::from_str(text).map_err(|e| SimError::toml(file, text, &e))?;
    let layout = Arc::new(load(raw.layout.get_ref()).map_err(|e| {
        if e.location.is_some() {
            e
        } else {
            err(
                raw.layout.span().start,
                format!("layout {}: {}", e.file, e.message),
            )
        }
    })?);
    let max_steps = *raw.max_steps.get_ref();
    if !(1..=10_000_000).contains(&max_steps) {
        return Err(err(
            raw.max_steps.span().start,
            "`max_steps` must be between 1 and 10000000".into(),
        ));
    }
    if raw.scenario.is_empty() {
        return Err(err(0, "the setup has no `[[scenario]]`".into()));
    }
    let mut scenarios = Vec::with_capacity(raw.scenario.len());
    for (k, s) in raw.scenario.iter().enumerate() {
        let at = s.span().start;
        let s = s.get_ref();
        if s.robots.is_empty() || s.targets.is_empty() {
            return Err(err(
                at,
                "a scenario needs at least one robot and one target".into(),
            ));
        }
        let mut robots: Vec<Pose> = Vec::with_capacity(s.robots.len());
        for r in &s.robots {
            let [x, y, h] = *r.get_ref();
            let pose = Pose::new(x, y, h.to_radians());
            if !(x.is_finite() && y.is_finite() && h.is_finite())
                || layout.disc_hits_wall(pose.position, RADIUS)
            {
                return Err(err(
                    r.span().start,
                    format!("this robot does not fit on the floor here (radius {RADIUS} m)"),
                ));
            }
            if robots
                .iter()
                .any(|o| (o.position - pose.position).norm() < 2.0 * RADIUS)
            {
                return Err(err(
                    r.span().start,
                    "this robot overlaps another robot".into(),
                ));
            }
            robots.push(pose);
        }
        let mut targets = Vec::with_capacity(s.targets.len());
        for t in &s.targets {
            let [x, y] = *t.get_ref();
            let p = Point::new(x, y);
            let (i, j) = layout.cell_of(p);
            if !(x.is_finite() && y.is_finite()) || layout.cell_kind(i, j).is_solid() {
                return Err(err(
                    t.span().start,
                    "this target is not on the floor".into(),
                ));
            }
            targets.push(p);
        }
        scenarios.push(Scenario {
            name: format!("setup {} scenario {k}", raw.id),
            layout: layout.clone(),
            robots,
            targets,
            max_steps: max_steps as usize,
        });
    }
    Ok(Setup {
        id: raw.id,
        purpose: raw.purpose,
        seed: raw.seed,
        scenarios,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const LAYOUT: &str =
        "name = \"box\"\ncell = 0.5\nplan = '''\n########\n#SSS...#\n#......#\n########\n'''\n";

    fn parse(text: &str) -> Result<Setup, SimError> {
        parse_setup("s.toml", text, &|_| parse_layout("box.toml", LAYOUT))
    }

    fn with(scenario: &str) -> String {
        format!("id = \"x\"\nlayout = \"box.toml\"\nmax_steps = 100\n\n[[scenario]]\n{scenario}")
    }

    #[test]
    fn a_digest_is_what_simulates_not_the_name() {
        let setup = builtin_setup("1").unwrap();
        let a = &setup.scenarios[0];
        assert_eq!(
            a.digest(),
            builtin_setup("1").unwrap().scenarios[0].digest()
        );
        let renamed = Scenario {
            name: "mine".into(),
            ..a.clone()
        };
        assert_eq!(renamed.digest(), a.digest());
        assert_ne!(setup.scenarios[1].digest(), a.digest());
        let mut moved = a.clone();
        moved.targets[0].x += 0.01;
        assert_ne!(moved.digest(), a.digest());
        let mut shorter = a.clone();
        shorter.max_steps -= 1;
        assert_ne!(shorter.digest(), a.digest());
        let narrow = builtin_setup("4b").unwrap().scenarios[0].clone();
        let other_layout = Scenario {
            layout: narrow.layout,
            ..a.clone()
        };
        assert_ne!(other_layout.digest(), a.digest());
    }

    #[test]
    fn a_setup_file_gives_scenarios_in_world_units() {
        let s = parse(&with("robots = [[1.0, 1.2, 90]]\ntargets = [[3.0, 0.8]]\n")).unwrap();
        assert_eq!(s.id, "x");
        let sc = &s.scenarios[0];
        assert_eq!(sc.name, "setup x scenario 0");
        assert_eq!(sc.max_steps, 100);
        assert_eq!(
            sc.robots,
            vec![Pose::new(1.0, 1.2, std::f64::consts::FRAC_PI_2)]
        );
        assert_eq!(sc.targets, vec![Point::new(3.0, 0.8)]);
    }

    #[test]
    fn bad_setups_get_located_errors() {
        let e = |t: &str| parse(t).unwrap_err().to_string();
        assert_eq!(
            e(&with("robots = [[0.6, 1.2, 0]]\ntargets = [[3.0, 0.8]]\n")),
            "s.toml:6:11: this robot does not fit on the floor here (radius 0.3 m)"
        );
        assert_eq!(
            e(&with(
                "robots = [[1.0, 1.0, 0], [1.5, 1.0, 0]]\ntargets = [[3.0, 0.8]]\n"
            )),
            "s.toml:6:26: this robot overlaps another robot"
        );
        assert_eq!(
            e(&with("robots = [[1.0, 1.0, 0]]\ntargets = [[0.2, 0.8]]\n")),
            "s.toml:7:12: this target is not on the floor"
        );
        assert_eq!(
            e(&with("robots = []\ntargets = [[3.0, 0.8]]\n")),
            "s.toml:5:1: a scenario needs at least one robot and one target"
        );
        assert!(e(&with("robots = [[1.0, 1.0]]\ntargets = []\n")).starts_with("s.toml:6:11:"));
        assert_eq!(
            e("id = \"x\"\nlayout = \"box.toml\"\nmax_steps = 0\n"),
            "s.toml:3:13: `max_steps` must be between 1 and 10000000"
        );
        assert_eq!(
            e("id = \"x\"\nlayout = \"box.toml\"\nmax_steps = 5\n"),
            "s.toml:1:1: the setup has no `[[scenario]]`"
        );
        let missing = parse_setup(
            "s.toml",
            &with("robots = [[1.0, 1.0, 0]]\ntargets = [[3.0, 0.8]]\n"),
            &|n| Err(SimError::new(n, "cannot read the layout: not found")),
        );
        assert_eq!(
            missing.unwrap_err().to_string(),
            "s.toml:2:10: layout box.toml: cannot read the layout: not found"
        );
    }

    #[test]
    fn unknown_builtin_setups_list_the_choices() {
        let e = builtin_setup("7").unwrap_err().to_string();
        assert!(
            e.starts_with("setup 7: no such built-in setup; choose one of 1, 2, 3, 3-15"),
            "{e}"
        );
    }
}
