//! Reproducible scenario generation, and the Table 1 setups as generated.
//!
//! Robots start on a lattice of points in the layout's start zone (`S`),
//! 0.75 m apart, picked in a seeded random order, with random headings.
//! Targets lie uniformly on the floor reachable from the start zone, outside
//! the start zone and doorways, at least 0.3 m from walls and 1 m from each
//! other (and from positions to avoid). Everything comes from one
//! `ChaCha8Rng` seeded by the caller: same seed, same scenario.

use std::fmt::Write as _;
use std::sync::Arc;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::SimError;
use crate::geometry::{Point, Pose};
use crate::layout::{CellKind, Layout, LayoutPlaces};
use crate::robot::RADIUS;
use crate::scenario::{BUILTIN_LAYOUTS, Scenario};

/// The spacing of the start lattice, m.
const START_SPACING: f64 = 0.75;
/// A target's least distance to a wall face, m.
const TARGET_CLEARANCE: f64 = 0.3;
/// The least distance between two targets, m.
const TARGET_SPACING: f64 = 1.0;

/// A layout on which a scenario cannot be generated: a fault found only
/// when robots and targets are placed, not by the layout's loader.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GenerateError {
    /// The start zone has fewer places than robots.
    #[error(
        "the start zone has room for {holds} robot{} ({START_SPACING} m apart, clear of walls), not {robots}",
        if *holds == 1 { "" } else { "s" }
    )]
    StartZone { holds: usize, robots: usize },
    /// No floor for targets is reachable from the start zone.
    #[error("no floor outside the start zone and doorways is reachable from the start zone")]
    NoFloor,
    /// The reachable floor has no room for that many targets.
    #[error(
        "cannot place {targets} targets {TARGET_SPACING} m apart and {TARGET_CLEARANCE} m from walls \
         on the {floor} m² of floor reachable from the start zone (placed {placed} in {TARGET_TRIES} tries)"
    )]
    Targets {
        targets: usize,
        placed: usize,
        /// The reachable floor's area, m².
        floor: f64,
    },
}

impl GenerateError {
    /// The error as a fault of the layout file `file` whose text is `text`
    /// (`places` from [`crate::layout::parse_layout_places`] on it): labelled
    /// on the start zone, or on the plan.
    pub fn located(&self, file: &str, text: &str, places: &LayoutPlaces) -> SimError {
        let message = self.to_string();
        match self {
            GenerateError::StartZone { .. } if !places.start.is_empty() => {
                let start = &places.start;
                if start.len() > MAX_START_LABELS {
                    // One label over the whole zone rather than a label a line.
                    let whole = start[0].start..start[start.len() - 1].end;
                    return SimError::at(file, text, whole, message);
                }
                let mut e = SimError::at(file, text, start[0].clone(), message);
                e.also = start[1..].into();
                e
            }
            _ => SimError::at(file, text, places.plan.clone(), message),
        }
    }
}

/// The most runs of `S` labelled one by one in a start zone error.
const MAX_START_LABELS: usize = 8;

/// How many random spots are tried for the targets of one scenario.
const TARGET_TRIES: usize = 100_000;

/// Generates the robots' start poses and the target positions of one
/// scenario. `avoid` lists positions no target may come within 1 m of.
pub fn generate(
    layout: &Layout,
    robots: usize,
    targets: usize,
    avoid: &[Point],
    rng: &mut ChaCha8Rng,
) -> Result<(Vec<Pose>, Vec<Point>), GenerateError> {
    let starts = start_lattice(layout);
    if starts.len() < robots {
        return Err(GenerateError::StartZone {
            holds: starts.len(),
            robots,
        });
    }
    let mut order: Vec<usize> = (0..starts.len()).collect();
    let mut poses = Vec::with_capacity(robots);
    for k in 0..robots {
        let pick = rng.random_range(k..order.len());
        order.swap(k, pick);
        let p = starts[order[k]];
        let heading = rng.random_range(-180.0..180.0f64).round();
        poses.push(Pose::new(round2(p.x), round2(p.y), heading.to_radians()));
    }
    let cells: Vec<(usize, usize)> = reachable_floor(layout);
    if cells.is_empty() {
        return Err(GenerateError::NoFloor);
    }
    let mut spots: Vec<Point> = Vec::with_capacity(targets);
    let mut tries = 0;
    while spots.len() < targets {
        tries += 1;
        if tries > TARGET_TRIES {
            return Err(GenerateError::Targets {
                targets,
                placed: spots.len(),
                floor: cells.len() as f64 * layout.cell * layout.cell,
            });
        }
        let (i, j) = cells[rng.random_range(0..cells.len())];
        let p = Point::new(
            round2((i as f64 + rng.random::<f64>()) * layout.cell),
            round2((j as f64 + rng.random::<f64>()) * layout.cell),
        );
        let (ci, cj) = layout.cell_of(p);
        if (ci, cj) != (i as isize, j as isize)
            || layout.disc_hits_wall(p, TARGET_CLEARANCE)
            || spots
                .iter()
                .chain(avoid)
                .any(|q| (q - p).norm() < TARGET_SPACING)
        {
            continue;
        }
        spots.push(p);
    }
    Ok((poses, spots))
}

fn round2(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}

/// Candidate start positions: a lattice over the start zone, clear of walls.
fn start_lattice(layout: &Layout) -> Vec<Point> {
    let (w, h) = layout.size();
    let mut out = Vec::new();
    let mut y = START_SPACING / 2.0;
    while y < h {
        let mut x = START_SPACING / 2.0;
        while x < w {
            let p = Point::new(round2(x), round2(y));
            let (i, j) = layout.cell_of(p);
            if layout.cell_kind(i, j) == CellKind::Start && !layout.disc_hits_wall(p, RADIUS + 0.05)
            {
                out.push(p);
            }
            x += START_SPACING;
        }
        y += START_SPACING;
    }
    out
}

/// Floor cells (not start, not doorway) reachable from the start zone.
fn reachable_floor(layout: &Layout) -> Vec<(usize, usize)> {
    let (cols, rows) = (layout.cols, layout.rows);
    let mut seen = vec![false; cols * rows];
    let mut stack: Vec<(usize, usize)> = layout.cells_where(|c| c == CellKind::Start).collect();
    for &(i, j) in &stack {
        seen[j * cols + i] = true;
    }
    while let Some((i, j)) = stack.pop() {
        for (di, dj) in [(1isize, 0isize), (-1, 0), (0, 1), (0, -1)] {
            let (ni, nj) = (i as isize + di, j as isize + dj);
            if layout.cell_kind(ni, nj).is_solid() || seen[nj as usize * cols + ni as usize] {
                continue;
            }
            seen[nj as usize * cols + ni as usize] = true;
            stack.push((ni as usize, nj as usize));
        }
    }
    layout
        .cells_where(|c| c == CellKind::Floor)
        .filter(|&(i, j)| seen[j * cols + i])
        .collect()
}

/// How one built-in setup of Table 1 is generated.
#[derive(Clone, Copy, Debug)]
pub struct SetupSpec {
    pub id: &'static str,
    pub purpose: &'static str,
    /// The layout's file name in `examples/layouts/`.
    pub layout: &'static str,
    pub robots: usize,
    pub targets: usize,
    pub scenarios: usize,
    pub max_steps: usize,
    pub seed: u64,
    /// How the targets are chosen.
    pub targets_from: TargetsFrom,
}

/// Where a setup's target positions come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TargetsFrom {
    /// Fresh positions.
    New,
    /// Fresh positions at least 1 m from every target of setup 1.
    NotInSetup1,
    /// Setup 1's positions, scenario by scenario (only robots change).
    Setup1,
}

/// Table 1 of the paper. Setups 3 and 4b keep setup 1's targets so that only
/// the robot count, or only the door width, changes.
pub const TABLE1: &[SetupSpec] = &[
    spec(
        "1",
        "learning",
        "8rooms.toml",
        10,
        10,
        6,
        1,
        TargetsFrom::New,
    ),
    spec(
        "2",
        "generalization: different target positions",
        "8rooms.toml",
        10,
        10,
        6,
        2,
        TargetsFrom::NotInSetup1,
    ),
    spec(
        "3-15",
        "generalization: 15 robots",
        "8rooms.toml",
        15,
        10,
        6,
        315,
        TargetsFrom::Setup1,
    ),
    spec(
        "3-20",
        "generalization: 20 robots",
        "8rooms.toml",
        20,
        10,
        6,
        320,
        TargetsFrom::Setup1,
    ),
    spec(
        "3-25",
        "generalization: 25 robots",
        "8rooms.toml",
        25,
        10,
        6,
        325,
        TargetsFrom::Setup1,
    ),
    spec(
        "3-30",
        "generalization: 30 robots",
        "8rooms.toml",
        30,
        10,
        6,
        330,
        TargetsFrom::Setup1,
    ),
    spec(
        "3-35",
        "generalization: 35 robots",
        "8rooms.toml",
        35,
        10,
        6,
        335,
        TargetsFrom::Setup1,
    ),
    spec(
        "4a",
        "generalization: 6-room layout",
        "6rooms.toml",
        10,
        10,
        6,
        41,
        TargetsFrom::New,
    ),
    spec(
        "4b",
        "generalization: 8 rooms, narrower doors",
        "8rooms_narrow.toml",
        10,
        10,
        6,
        42,
        TargetsFrom::Setup1,
    ),
    spec(
        "4c",
        "generalization: 10-room layout",
        "10rooms.toml",
        10,
        12,
        6,
        43,
        TargetsFrom::New,
    ),
    spec(
        "5a",
        "generalization: 12 rooms, 20 robots",
        "12rooms.toml",
        20,
        15,
        6,
        51,
        TargetsFrom::New,
    ),
    spec(
        "5b",
        "generalization: 16 rooms, 20 robots",
        "16rooms.toml",
        20,
        15,
        6,
        52,
        TargetsFrom::New,
    ),
    spec(
        "5c",
        "generalization: 30 rooms, 35 robots",
        "30rooms.toml",
        35,
        30,
        2,
        53,
        TargetsFrom::New,
    ),
    spec(
        "6",
        "hardware transfer (noise model on)",
        "5rooms.toml",
        5,
        4,
        5,
        6,
        TargetsFrom::New,
    ),
];

#[allow(clippy::too_many_arguments)]
const fn spec(
    id: &'static str,
    purpose: &'static str,
    layout: &'static str,
    robots: usize,
    targets: usize,
    scenarios: usize,
    seed: u64,
    targets_from: TargetsFrom,
) -> SetupSpec {
    SetupSpec {
        id,
        purpose,
        layout,
        robots,
        targets,
        scenarios,
        max_steps: 1000,
        seed,
        targets_from,
    }
}

/// The text of the setup file for `spec`, generated from its seed: what
/// `examples/setups/setup{id}.toml` holds.
pub fn setup_file(spec: &SetupSpec) -> Result<String, String> {
    let (layout, located) = builtin_layout_text(spec.layout)?;
    let generate = |robots, targets, avoid: &[Point], rng: &mut ChaCha8Rng| {
        generate(&layout, robots, targets, avoid, rng).map_err(&located)
    };
    let setup1 = if spec.targets_from == TargetsFrom::New {
        Vec::new()
    } else {
        setup1_targets()?
    };
    let all1: Vec<Point> = setup1.iter().flatten().copied().collect();
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let mut scenarios = Vec::with_capacity(spec.scenarios);
    for k in 0..spec.scenarios {
        scenarios.push(match spec.targets_from {
            TargetsFrom::New => generate(spec.robots, spec.targets, &[], &mut rng)?,
            TargetsFrom::NotInSetup1 => generate(spec.robots, spec.targets, &all1, &mut rng)?,
            TargetsFrom::Setup1 => {
                let targets = setup1
                    .get(k)
                    .cloned()
                    .ok_or("setup 1 has fewer scenarios")?;
                (generate(spec.robots, 0, &[], &mut rng)?.0, targets)
            }
        });
    }
    let comment = [
        format!("Setup {} of Table 1: {}.", spec.id, spec.purpose),
        "Generated from the seed below by `srm_sim::generate` (see sim/tests/setups.rs);"
            .to_string(),
        "regenerate with `SRM_WRITE_SETUPS=1 cargo test -p srm-sim --test setups`.".to_string(),
    ];
    let keys = SetupKeys {
        id: spec.id,
        purpose: spec.purpose,
        layout: &format!("../layouts/{}", spec.layout),
        max_steps: spec.max_steps,
        seed: spec.seed,
    };
    Ok(setup_text(&comment, &keys, &scenarios))
}

/// The robots' start poses and the target positions of one scenario.
pub type Placement = (Vec<Pose>, Vec<Point>);

/// `count` scenarios of `robots` robots and `targets` targets on `layout`,
/// one after another from one stream seeded by `seed` (as the built-in
/// setups with fresh targets are made).
pub fn scenarios(
    layout: &Layout,
    robots: usize,
    targets: usize,
    count: usize,
    seed: u64,
) -> Result<Vec<Placement>, GenerateError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|_| generate(layout, robots, targets, &[], &mut rng))
        .collect()
}

/// The keys of a setup file besides its scenarios.
pub struct SetupKeys<'a> {
    pub id: &'a str,
    pub purpose: &'a str,
    /// The layout file, relative to the setup file.
    pub layout: &'a str,
    pub max_steps: usize,
    /// The seed the scenarios were generated from.
    pub seed: u64,
}

/// The text of a setup file (the format of `crate::scenario`): the
/// `comment` lines (control characters escaped, as TOML comments cannot
/// hold them), the keys, then the scenarios.
pub fn setup_text(comment: &[String], keys: &SetupKeys, scenarios: &[Placement]) -> String {
    let mut out = String::new();
    for line in comment {
        out.push_str("# ");
        for c in line.chars() {
            if c.is_control() && c != '\t' {
                out.extend(c.escape_debug());
            } else {
                out.push(c);
            }
        }
        out.push('\n');
    }
    let _ = writeln!(
        out,
        "# Robots: [x m, y m, heading deg]; targets: [x m, y m]."
    );
    let quoted = |s: &str| toml::Value::String(s.to_string()).to_string();
    let _ = writeln!(
        out,
        "id = {}\npurpose = {}",
        quoted(keys.id),
        quoted(keys.purpose)
    );
    let _ = writeln!(
        out,
        "layout = {}\nmax_steps = {}\nseed = {}",
        quoted(keys.layout),
        keys.max_steps,
        keys.seed
    );
    for (robots, targets) in scenarios {
        let _ = writeln!(out, "\n[[scenario]]\nrobots = [");
        for r in robots {
            let _ = writeln!(
                out,
                "  [{:?}, {:?}, {:?}],",
                r.position.x,
                r.position.y,
                r.heading.to_degrees().round()
            );
        }
        let _ = writeln!(out, "]\ntargets = [");
        for t in targets {
            let _ = writeln!(out, "  [{:?}, {:?}],", t.x, t.y);
        }
        let _ = writeln!(out, "]");
    }
    out
}

/// A built-in layout, and how to report a generation fault on it: located in
/// its text, as `file:line:column: message`.
#[allow(clippy::type_complexity)]
fn builtin_layout_text(
    file: &str,
) -> Result<(Layout, impl Fn(GenerateError) -> String + use<>), String> {
    let text = BUILTIN_LAYOUTS
        .iter()
        .find(|(f, _)| *f == file)
        .map(|(_, t)| *t)
        .ok_or(format!("no layout {file}"))?;
    let (layout, places) =
        crate::layout::parse_layout_places(file, text).map_err(|e| e.to_string())?;
    let file = file.to_string();
    Ok((layout, move |e: GenerateError| {
        e.located(&file, text, &places).to_string()
    }))
}

/// Setup 1's targets, scenario by scenario, as generated.
fn setup1_targets() -> Result<Vec<Vec<Point>>, String> {
    let s1 = TABLE1[0];
    let (layout, located) = builtin_layout_text(s1.layout)?;
    let mut rng = ChaCha8Rng::seed_from_u64(s1.seed);
    (0..s1.scenarios)
        .map(|_| {
            generate(&layout, s1.robots, s1.targets, &[], &mut rng)
                .map(|(_, t)| t)
                .map_err(&located)
        })
        .collect()
}

/// A scenario generated on any layout (for `srmc sim --layout`): robots in
/// its start zone and targets on its floor, from `seed`. A fault is a fault
/// of the layout; [`GenerateError::located`] places it in the layout's text.
pub fn scenario(
    layout: Arc<Layout>,
    robots: usize,
    targets: usize,
    max_steps: usize,
    seed: u64,
) -> Result<Scenario, GenerateError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (r, t) = generate(&layout, robots, targets, &[], &mut rng)?;
    Ok(Scenario {
        name: format!("{} (generated)", layout.name),
        layout,
        robots: r,
        targets: t,
        max_steps,
    })
}
