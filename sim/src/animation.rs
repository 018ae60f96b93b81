//! An episode as an animated SVG (SMIL animation, which browsers play
//! without scripts): the floor plan and faint trajectories stay, the robots
//! move along them, each coloured by the rule it fired in each step, and
//! every target turns from missed to detected to cleared when that happens.
//! A bar along the top shows the time; the animation loops.
//!
//! Every animation shares one duration, so they stay in step: the episode's
//! simulated time divided by the playback speed. A robot's pose after step
//! `i` is shown at `i / steps` of it, in between linearly (headings turned
//! the short way).

use std::fmt::Write as _;

use crate::robot::RADIUS;
use crate::svg::{Frame, SCALE, begin, escape, floor_plan, robot_color};
use crate::world::World;

/// Room above the plan for the caption, the legend and the time bar, px.
const HEADER: f64 = 56.0;
/// The height of a line of the rules' legend below the plan, px.
const LEGEND_LINE: f64 = 18.0;
/// Colours of the most fired rules, in order (Tableau 10, without grey).
const PALETTE: [&str; 9] = [
    "#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f", "#edc948", "#b07aa1", "#ff9da7",
    "#9c755f",
];
/// The colour of the other rules, and of a step in which none fired.
const OTHER: &str = "#bab0ac";
const NONE: &str = "#ffffff";

/// Which rule each robot fired in each step, to colour the robots by.
pub struct Labels<'a> {
    /// The rules' names, by rule index.
    pub names: &'a [String],
    /// Per robot, per step from 0: the index of the rule that fired, if any.
    pub fired: &'a [Vec<Option<usize>>],
    /// Per robot, per step from 0: the range (m) and bearing (degrees, to
    /// the left) of the track the fired rule steered by, if any.
    pub witness: &'a [Vec<Option<(f64, f64)>>],
}

/// `world`'s episode, run with `SimConfig::trace` on, as an animated SVG
/// document played at `speed` times simulated time; robots coloured by the
/// rules of `labels`, or each in its own colour without them.
pub fn animate(world: &World, labels: Option<&Labels>, speed: f64) -> String {
    let colors = labels.map(rule_colors);
    let width = Frame::of(world, HEADER, 0.0).width;
    let entries = labels
        .zip(colors.as_deref())
        .map_or(Vec::new(), |(l, c)| legend_entries(l, c));
    let rows = legend_rows(&entries, width);
    let footer = if rows.is_empty() {
        0.0
    } else {
        (rows.len() + 1) as f64 * LEGEND_LINE + 8.0
    };
    let frame = Frame::of(world, HEADER, footer);
    let steps = world.t().max(1);
    let dur = format!("{:.3}s", steps as f64 * world.config().dt / speed);
    let time = |step: usize| (step as f64 / steps as f64).min(1.0);
    let mut s = String::new();
    begin(&mut s, world, &frame);
    let _ = writeln!(
        s,
        r##"<text x="8" y="38" font-size="12"><tspan fill="#d62828">○ not yet detected</tspan>  <tspan fill="#f08c00">● detected</tspan>  <tspan fill="#2a9d4b">● cleared</tspan>  — {} steps of {} s at {speed}×, looping</text>"##,
        world.t(),
        world.config().dt
    );
    rules_legend(&mut s, &frame, &rows, &entries);
    floor_plan(&mut s, world, &frame);
    let _ = writeln!(
        s,
        r##"<rect x="0" y="{:.0}" width="0" height="4" fill="#8a8a8a"><animate attributeName="width" from="0" to="{:.0}" dur="{dur}" repeatCount="indefinite"/></rect>"##,
        HEADER - 8.0,
        frame.width
    );
    let n = world.robots().len();
    // Each robot's position after every step, in pixels.
    let paths: Vec<Vec<[f64; 2]>> = (0..n)
        .map(|k| {
            world
                .trajectory(k)
                .map(|p| {
                    let (x, y) = frame.px(p.position);
                    [x, y]
                })
                .collect()
        })
        .collect();
    for (k, points) in paths.iter().enumerate() {
        let color = robot_color(k, n);
        // A faint line: a third of a pixel off is not seen.
        let path: Vec<String> = paced(points, 0.3)
            .into_iter()
            .map(|i| format!("{:.1},{:.1}", points[i][0], points[i][1]))
            .collect();
        let _ = writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{color}" stroke-width="1" stroke-opacity="0.25"/>"#,
            path.join(" ")
        );
    }
    targets(&mut s, world, &frame, &dur, &time);
    for (k, places) in paths.iter().enumerate() {
        let color = robot_color(k, n);
        // Screen angles turn clockwise; unwrapped so that a turn through
        // ±180° goes the short way.
        let mut angle = 0.0;
        let angles: Vec<[f64; 1]> = world
            .trajectory(k)
            .enumerate()
            .map(|(i, p)| {
                let a = -p.heading.to_degrees();
                angle = if i == 0 {
                    a
                } else {
                    angle + (a - angle + 180.0).rem_euclid(360.0) - 180.0
                };
                [angle]
            })
            .collect();
        let (start, moves) = motion("translate", places, &dur);
        let (heading, turns) = motion("rotate", &angles, &dur);
        let (fill, recolor) = match (labels, &colors) {
            (Some(l), Some(c)) => {
                let fired = l.fired.get(k).map_or(&[][..], Vec::as_slice);
                let (first, animation) =
                    stepwise("fill", rule_colors_by_step(fired, c), &dur, &time);
                (
                    if first.is_empty() {
                        NONE.to_string()
                    } else {
                        first
                    },
                    animation,
                )
            }
            _ => (color.clone(), String::new()),
        };
        let steer = labels
            .and_then(|l| l.witness.get(k))
            .map_or(String::new(), |w| witness_line(w, &color, &dur, &time));
        let r = RADIUS * SCALE;
        let _ = writeln!(
            s,
            r#"<g transform="translate({start})">{moves}<g transform="rotate({heading})">{turns}{steer}<circle r="{r:.1}" stroke="{color}" stroke-width="2.5" fill="{fill}">{recolor}</circle><line x1="0" y1="0" x2="{:.1}" y2="0" stroke="{color}" stroke-width="2"/></g></g>"#,
            r * 1.6
        );
    }
    s.push_str("</svg>\n");
    s
}

/// The legend's entries: a colour and what it stands for, the fired rules
/// first (at most one per palette colour), then the other rules and none.
fn legend_entries(
    labels: &Labels,
    colors: &[(usize, &'static str)],
) -> Vec<(&'static str, String)> {
    let mut entries: Vec<(&'static str, String)> = colors
        .iter()
        .take(PALETTE.len())
        .map(|&(rule, color)| {
            let name = labels.names.get(rule).map_or("?", String::as_str);
            (color, name.to_string())
        })
        .collect();
    if colors.len() > PALETTE.len() {
        entries.push((OTHER, "other rules".to_string()));
    }
    entries.push((NONE, "no rule".to_string()));
    entries
}

/// The entries laid out in rows that fit `width` (an entry is about 7 px
/// a character, and 30 px more for its dot and the space after it).
fn legend_rows(entries: &[(&'static str, String)], width: f64) -> Vec<Vec<(f64, usize)>> {
    let mut rows: Vec<Vec<(f64, usize)>> = Vec::new();
    let mut x = f64::INFINITY;
    for (i, (_, name)) in entries.iter().enumerate() {
        let w = 7.0 * name.chars().count() as f64 + 30.0;
        if x + w > width - 8.0 {
            rows.push(Vec::new());
            x = 8.0;
        }
        rows.last_mut().expect("a row was started").push((x, i));
        x += w;
    }
    rows
}

/// The rules' legend below the plan: a title line, then the rows.
fn rules_legend(
    s: &mut String,
    frame: &Frame,
    rows: &[Vec<(f64, usize)>],
    entries: &[(&'static str, String)],
) {
    if rows.is_empty() {
        return;
    }
    let top = frame.plan_bottom() + LEGEND_LINE;
    let _ = writeln!(
        s,
        r#"<text x="8" y="{top:.0}" font-size="12">Robots are coloured by the rule they fire; a dashed line goes to the track it steers by:</text>"#
    );
    for (k, row) in rows.iter().enumerate() {
        let y = top + (k + 1) as f64 * LEGEND_LINE;
        for &(x, i) in row {
            let (color, name) = &entries[i];
            let _ = writeln!(
                s,
                r##"<circle cx="{:.0}" cy="{:.0}" r="5" fill="{color}" stroke="#555"/><text x="{:.0}" y="{y:.0}" font-size="12">{}</text>"##,
                x + 5.0,
                y - 4.0,
                x + 14.0,
                escape(name)
            );
        }
    }
}

/// The rules that fired, most fired first (ties by rule index), with their
/// colours: the palette's, then [`OTHER`].
fn rule_colors(labels: &Labels) -> Vec<(usize, &'static str)> {
    let mut counts = vec![0usize; labels.names.len()];
    for rule in labels.fired.iter().flatten().flatten() {
        if let Some(c) = counts.get_mut(*rule) {
            *c += 1;
        }
    }
    let mut fired: Vec<usize> = (0..counts.len()).filter(|&r| counts[r] > 0).collect();
    fired.sort_by_key(|&r| (std::cmp::Reverse(counts[r]), r));
    let colors = PALETTE.into_iter().chain(std::iter::repeat(OTHER));
    fired.into_iter().zip(colors).collect()
}

/// The value of `attribute` in the first step, and its discrete animation
/// through `per_step` (a value per step), changing only where the value
/// does; no animation if it never changes.
fn stepwise(
    attribute: &str,
    per_step: impl Iterator<Item = String>,
    dur: &str,
    time: &dyn Fn(usize) -> f64,
) -> (String, String) {
    let mut changes: Vec<(f64, String)> = Vec::new();
    for (step, value) in per_step.enumerate() {
        if changes.last().is_none_or(|(_, last)| *last != value) {
            changes.push((time(step), value));
        }
    }
    let first = changes.first().map_or(String::new(), |(_, v)| v.clone());
    if changes.len() < 2 {
        return (first, String::new());
    }
    let values: Vec<&str> = changes.iter().map(|(_, v)| v.as_str()).collect();
    let times: Vec<String> = changes.iter().map(|(t, _)| format!("{t:.4}")).collect();
    let animation = format!(
        r#"<animate attributeName="{attribute}" values="{}" keyTimes="{}" calcMode="discrete" dur="{dur}" repeatCount="indefinite"/>"#,
        values.join(";"),
        times.join(";")
    );
    (first, animation)
}

/// The first value of a transform of `kind` (`translate`, `rotate`) and its
/// animation through `path` (a value after every step, the start first),
/// linear in between. Points on the straight line at even pace between
/// their neighbours kept (to a twentieth of a pixel or degree) are left
/// out, with key times for the rest: a robot standing still or driving
/// straight at one speed costs two values, not one per step.
fn motion<const N: usize>(kind: &str, path: &[[f64; N]], dur: &str) -> (String, String) {
    let text = |p: &[f64; N]| {
        let parts: Vec<String> = p.iter().map(|v| format!("{v:.1}")).collect();
        parts.join(",")
    };
    let first = path.first().map_or("0".to_string(), text);
    if path.len() < 2 {
        return (first, String::new());
    }
    let last = path.len() - 1;
    let kept = paced(path, 0.05);
    let values: Vec<String> = kept.iter().map(|&i| text(&path[i])).collect();
    // Enough decimals that no two key times are written the same.
    let decimals = (last as f64).log10().ceil() as usize + 2;
    let times: Vec<String> = kept
        .iter()
        .map(|&i| format!("{:.decimals$}", i as f64 / last as f64))
        .collect();
    let animation = format!(
        r#"<animateTransform attributeName="transform" type="{kind}" values="{}" keyTimes="{}" dur="{dur}" repeatCount="indefinite"/>"#,
        values.join(";"),
        times.join(";")
    );
    (first, animation)
}

/// The indices of the points of `path` to keep so that, between each two
/// kept, the points left out lie within `tolerance` of the straight line
/// at even pace from one to the other: the first and last always.
fn paced<const N: usize>(path: &[[f64; N]], tolerance: f64) -> Vec<usize> {
    let Some(last) = path.len().checked_sub(1) else {
        return Vec::new();
    };
    let mut kept = vec![0];
    for i in 1..last {
        let from = *kept.last().expect("the start is kept");
        // Would every point from `from` to `i` lie on the line to `i + 1`?
        let on_line = (from + 1..=i).all(|j| {
            let t = (j - from) as f64 / (i + 1 - from) as f64;
            (0..N).all(|d| {
                let between = path[from][d] + t * (path[i + 1][d] - path[from][d]);
                (between - path[j][d]).abs() <= tolerance
            })
        });
        if !on_line {
            kept.push(i);
        }
    }
    if last > 0 {
        kept.push(last);
    }
    kept
}

/// A dashed line, in the robot's frame (x ahead), from the robot to the
/// track its rule steered by in each step (`witness`), of no length when
/// none; whole pixels, so that a steady target changes nothing.
fn witness_line(
    witness: &[Option<(f64, f64)>],
    color: &str,
    dur: &str,
    time: &dyn Fn(usize) -> f64,
) -> String {
    if witness.iter().all(Option::is_none) {
        return String::new();
    }
    let end = |w: &Option<(f64, f64)>, y: bool| match *w {
        Some((range, bearing)) => {
            let (sin, cos) = bearing.to_radians().sin_cos();
            let v = if y { -range * sin } else { range * cos };
            // `+ 0.0` makes -0 print as 0.
            format!("{:.0}", (v * SCALE).round() + 0.0)
        }
        None => "0".to_string(),
    };
    let (x0, ax) = stepwise("x2", witness.iter().map(|w| end(w, false)), dur, time);
    let (y0, ay) = stepwise("y2", witness.iter().map(|w| end(w, true)), dur, time);
    format!(
        r#"<line x1="0" y1="0" x2="{x0}" y2="{y0}" stroke="{color}" stroke-width="1.5" stroke-dasharray="4,3">{ax}{ay}</line>"#
    )
}

/// A robot's colour in each step: that of the rule it fired.
fn rule_colors_by_step<'a>(
    fired: &'a [Option<usize>],
    colors: &'a [(usize, &'static str)],
) -> impl Iterator<Item = String> + 'a {
    fired.iter().map(|rule| {
        let color = match rule {
            None => NONE,
            Some(r) => colors
                .iter()
                .find(|(c, _)| c == r)
                .map_or(OTHER, |(_, color)| *color),
        };
        color.to_string()
    })
}

/// Each target, its colour changing when it is detected and when cleared.
fn targets(s: &mut String, world: &World, frame: &Frame, dur: &str, time: &dyn Fn(usize) -> f64) {
    let e = world.evaluator();
    let r = 0.18 * SCALE;
    for (k, &t) in world.scenario().targets.iter().enumerate() {
        let (x, y) = frame.px(t);
        // (from, fill, stroke): missed, then detected, then cleared.
        let mut states = vec![(0.0, "none", "#d62828")];
        if let Some(d) = e.detected_at[k] {
            states.push((time(d + 1), "#f08c00", "#a65f00"));
        }
        if let Some(c) = e.cleared_at[k] {
            states.push((time(c + 1), "#2a9d4b", "#1b6a32"));
        }
        // A state that begins when the next does is never seen.
        states.dedup_by(|later, earlier| {
            let same = later.0 <= earlier.0;
            if same {
                *earlier = *later;
            }
            same
        });
        states[0].0 = 0.0;
        let (_, fill, stroke) = states[0];
        let mut animation = String::new();
        if states.len() > 1 {
            let times: Vec<String> = states.iter().map(|(t, ..)| format!("{t:.4}")).collect();
            let times = times.join(";");
            for (attribute, pick) in [("fill", 1), ("stroke", 2)] {
                let values: Vec<&str> = states
                    .iter()
                    .map(|st| if pick == 1 { st.1 } else { st.2 })
                    .collect();
                let _ = write!(
                    animation,
                    r#"<animate attributeName="{attribute}" values="{}" keyTimes="{times}" calcMode="discrete" dur="{dur}" repeatCount="indefinite"/>"#,
                    values.join(";")
                );
            }
        }
        let _ = writeln!(
            s,
            r#"<circle cx="{x:.1}" cy="{y:.1}" r="{r:.1}" fill="{fill}" stroke="{stroke}" stroke-width="3">{animation}</circle>"#
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ActionKind;

    /// Setup 6's first scenario after `steps` steps of robots that drive
    /// straight on, turn left or turn right, changing every 10 steps (some
    /// run into walls and stand), traced.
    fn world(steps: usize) -> World {
        struct Mixed;
        impl crate::Controller for Mixed {
            fn decide(
                &mut self,
                robot: usize,
                t: usize,
                _: &srm_runtime::Percept,
                _: &mut rand_chacha::ChaCha8Rng,
            ) -> Option<crate::Command> {
                let action = match (robot + t / 10) % 3 {
                    0 => ActionKind::MoveStraight { speed: 0.5 },
                    1 => ActionKind::TurnLeft {
                        speed: 0.3,
                        turn_rate: 20.0,
                    },
                    _ => ActionKind::TurnRight {
                        speed: 0.2,
                        turn_rate: 30.0,
                    },
                };
                Some(crate::Command {
                    action,
                    witness: None,
                })
            }
        }
        let mut world = crate::svg::tests::traced_world();
        world.reset(0, 0);
        for _ in 0..steps {
            world.step(&mut Mixed);
        }
        world
    }

    fn attr<'a>(node: roxmltree::Node<'a, '_>, name: &str) -> &'a str {
        node.attribute(name)
            .unwrap_or_else(|| panic!("no {name} on {node:?}"))
    }

    #[test]
    fn points_on_a_line_at_even_pace_are_left_out() {
        let line: Vec<[f64; 1]> = (0..10).map(|i| [2.0 * i as f64]).collect();
        assert_eq!(paced(&line, 0.05), [0, 9]);
        // A stop after step 4, then on again at another pace.
        let stop: Vec<[f64; 1]> = [0.0, 1.0, 2.0, 3.0, 4.0, 4.0, 4.0, 7.0, 10.0]
            .map(|x| [x])
            .to_vec();
        assert_eq!(paced(&stop, 0.05), [0, 4, 6, 8]);
        let corner: Vec<[f64; 2]> =
            vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [2.0, 2.0]];
        assert_eq!(paced(&corner, 0.05), [0, 2, 4]);
        assert_eq!(paced::<1>(&[], 0.05), Vec::<usize>::new());
        assert_eq!(paced(&[[3.0]], 0.05), [0]);
    }

    #[test]
    fn rules_beyond_the_palette_share_one_colour() {
        let names: Vec<String> = (0..12).map(|r| format!("R{r}")).collect();
        // Rule r fires r + 1 times; rule 12 is no rule of the file.
        let fired = vec![(0..12).flat_map(|r| vec![Some(r); r + 1]).collect()];
        let colors = rule_colors(&Labels {
            names: &names,
            fired: &fired,
            witness: &[],
        });
        let order: Vec<usize> = colors.iter().map(|(r, _)| *r).collect();
        assert_eq!(order, [11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0]);
        assert_eq!(
            colors[..9].iter().map(|(_, c)| *c).collect::<Vec<_>>(),
            PALETTE
        );
        assert!(colors[9..].iter().all(|(_, c)| *c == OTHER));
    }

    #[test]
    fn robots_move_along_their_trajectories_in_one_shared_time() {
        let world = world(40);
        let svg = animate(&world, None, 10.0);
        let doc = roxmltree::Document::parse(&svg).expect("well-formed XML");
        let anims: Vec<_> = doc
            .descendants()
            .filter(|n| n.has_tag_name("animate") || n.has_tag_name("animateTransform"))
            .collect();
        // 40 steps of 0.1 s at 10x: 0.4 s, for every animation.
        assert!(anims.iter().all(|a| attr(*a, "dur") == "0.400s"));
        assert!(
            anims
                .iter()
                .all(|a| attr(*a, "repeatCount") == "indefinite")
        );
        let moves: Vec<_> = anims
            .iter()
            .filter(|a| a.attribute("type") == Some("translate"))
            .collect();
        assert_eq!(moves.len(), world.robots().len());
        let frame = Frame::of(&world, HEADER, 0.0);
        for (k, m) in moves.iter().enumerate() {
            // Played back, the animation puts the robot where it was after
            // every step, though it keeps only some of the poses.
            let path: Vec<[f64; 2]> = world
                .trajectory(k)
                .map(|p| {
                    let (x, y) = frame.px(p.position);
                    [x, y]
                })
                .collect();
            for (i, at) in path.iter().enumerate() {
                let shown = played(**m, i as f64 / 40.0);
                assert!(
                    (shown[0] - at[0]).abs() < 0.1 && (shown[1] - at[1]).abs() < 0.1,
                    "robot {k} at step {i}: {shown:?} for {at:?}"
                );
            }
        }
        let values = |kind: &str| -> usize {
            anims
                .iter()
                .filter(|a| a.attribute("type") == Some(kind))
                .map(|a| attr(*a, "values").split(';').count())
                .sum()
        };
        assert!(
            values("translate") < 41 * moves.len(),
            "poses on a line are left out"
        );
        let turns: Vec<_> = anims
            .iter()
            .filter(|a| a.attribute("type") == Some("rotate"))
            .collect();
        for (k, r) in turns.iter().enumerate() {
            for (i, pose) in world.trajectory(k).enumerate() {
                let shown = played(**r, i as f64 / 40.0)[0];
                let off = (shown + pose.heading.to_degrees()).rem_euclid(360.0);
                assert!(off.min(360.0 - off) < 0.1, "robot {k} at step {i}: {shown}");
            }
        }
        // Turns never jump by more than half a turn between key times.
        for r in anims
            .iter()
            .filter(|a| a.attribute("type") == Some("rotate"))
        {
            let angles: Vec<f64> = attr(*r, "values")
                .split(';')
                .map(|v| v.parse().unwrap())
                .collect();
            assert!(angles.windows(2).all(|w| (w[1] - w[0]).abs() <= 180.0));
        }
    }

    /// What a linear `animateTransform` shows at fraction `t` of its time.
    pub(crate) fn played(a: roxmltree::Node, t: f64) -> Vec<f64> {
        let point = |v: &str| -> Vec<f64> { v.split(',').map(|x| x.parse().unwrap()).collect() };
        let values: Vec<Vec<f64>> = attr(a, "values").split(';').map(point).collect();
        let times: Vec<f64> = attr(a, "keyTimes")
            .split(';')
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(values.len(), times.len());
        assert!(times[0] == 0.0 && *times.last().unwrap() == 1.0);
        assert!(times.windows(2).all(|w| w[0] < w[1]), "key times increase");
        let j = times
            .iter()
            .rposition(|&k| k <= t)
            .unwrap()
            .min(times.len() - 2);
        let f = (t - times[j]) / (times[j + 1] - times[j]);
        (0..values[j].len())
            .map(|d| values[j][d] + f * (values[j + 1][d] - values[j][d]))
            .collect()
    }

    #[test]
    fn robots_take_the_colour_of_the_rule_they_fire_and_targets_change_when_found() {
        let mut world = world(30);
        // Pretend target 0 was detected in step 9 and cleared in step 19.
        world.evaluator_mut().detect(0, 1, 9);
        world.evaluator_mut().clear(0, 1, 19);
        let names = vec!["Often".to_string(), "Rare".to_string(), "Never".to_string()];
        let n = world.robots().len();
        let fired: Vec<Vec<Option<usize>>> = (0..n)
            .map(|k| {
                (0..30)
                    .map(|t| match (k, t) {
                        (0, 0..10) => None,
                        (0, 10..20) => Some(1),
                        _ => Some(0),
                    })
                    .collect()
            })
            .collect();
        // Robot 1 steers by a track 1 m to its left in steps 10 to 19, and
        // by one 2 m ahead from step 20.
        let witness: Vec<Vec<Option<(f64, f64)>>> = (0..n)
            .map(|k| {
                (0..30)
                    .map(|t| match (k, t) {
                        (1, 10..20) => Some((1.0, 90.0)),
                        (1, 20..) => Some((2.0, 0.0)),
                        _ => None,
                    })
                    .collect()
            })
            .collect();
        let labels = Labels {
            names: &names,
            fired: &fired,
            witness: &witness,
        };
        let svg = animate(&world, Some(&labels), 5.0);
        let doc = roxmltree::Document::parse(&svg).expect("well-formed XML");
        // The legend names the fired rules, most fired first, in their
        // colours, not the one that never fired.
        let texts: Vec<&str> = doc
            .descendants()
            .filter(|n| n.has_tag_name("text"))
            .filter_map(|n| n.text())
            .collect();
        let at = texts
            .iter()
            .position(|t| t.starts_with("Robots are coloured"))
            .expect("a rule legend");
        assert_eq!(texts[at + 1..], ["Often", "Rare", "no rule"]);
        let dots: Vec<&str> = doc
            .descendants()
            .filter(|n| n.has_tag_name("circle") && n.attribute("r") == Some("5"))
            .map(|n| attr(n, "fill"))
            .collect();
        assert_eq!(dots, [PALETTE[0], PALETTE[1], NONE]);
        // Robot 0: white, then Rare's colour at step 10, Often's at 20.
        let fills: Vec<_> = doc
            .descendants()
            .filter(|n| n.has_tag_name("animate") && n.attribute("attributeName") == Some("fill"))
            .collect();
        let robot0 = fills
            .iter()
            .find(|a| a.attribute("values").is_some_and(|v| v.starts_with(NONE)))
            .expect("robot 0 changes colour");
        assert_eq!(
            attr(*robot0, "values"),
            format!("{NONE};{};{}", PALETTE[1], PALETTE[0])
        );
        assert_eq!(attr(*robot0, "keyTimes"), "0.0000;0.3333;0.6667");
        // Target 0: missed, detected from step 10, cleared from step 20.
        let target = fills
            .iter()
            .find(|a| a.attribute("values") == Some("none;#f08c00;#2a9d4b"))
            .expect("target 0 changes colour");
        assert_eq!(attr(*target, "keyTimes"), "0.0000;0.3333;0.6667");
        // The other robots never change: a plain fill, no animation.
        assert_eq!(fills.len(), 2, "{svg}");
        // Robot 1's dashed line: none, 40 px to its left, 80 px ahead.
        let lines: Vec<_> = doc
            .descendants()
            .filter(|n| n.has_tag_name("line") && n.attribute("stroke-dasharray").is_some())
            .collect();
        assert_eq!(lines.len(), 1, "only robot 1 steers by a track");
        let end = |name: &str| {
            let a = lines[0]
                .children()
                .find(|a| a.attribute("attributeName") == Some(name))
                .unwrap();
            (attr(a, "values"), attr(a, "keyTimes"))
        };
        assert_eq!(end("x2"), ("0;80", "0.0000;0.6667"));
        assert_eq!(end("y2"), ("0;-40;0", "0.0000;0.3333;0.6667"));
    }
}
