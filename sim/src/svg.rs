//! Drawing an episode as SVG: the floor plan, every robot's start pose and
//! trajectory, and the targets (cleared, detected only, missed).

use std::fmt::Write as _;

use crate::geometry::Point;
use crate::layout::CellKind;
use crate::robot::RADIUS;
use crate::world::World;

/// Pixels per metre.
pub(crate) const SCALE: f64 = 40.0;
/// Room above the plan for the caption, px.
const HEADER: f64 = 48.0;

/// The episode so far as an SVG document. Trajectories need the world to
/// have been run with `SimConfig::trace` on; without it only start poses and
/// current poses are drawn.
pub fn render(world: &World) -> String {
    let frame = Frame::of(world, HEADER, 0.0);
    let px = |p: Point| frame.px(p);
    let scenario = world.scenario();
    let mut s = String::new();
    begin(&mut s, world, &frame);
    let _ = writeln!(
        s,
        r##"<text x="8" y="40" font-size="12"><tspan fill="#2a9d4b">● cleared</tspan>  <tspan fill="#f08c00">● detected only</tspan>  <tspan fill="#d62828">○ missed</tspan>  ◯ start pose  • end</text>"##
    );
    floor_plan(&mut s, world, &frame);
    // Trajectories and poses.
    let n = scenario.robots.len();
    for (k, start) in scenario.robots.iter().enumerate() {
        let color = robot_color(k, n);
        let mut points = String::new();
        for p in world.trajectory(k) {
            let (x, y) = px(p.position);
            let _ = write!(points, "{x:.1},{y:.1} ");
        }
        if !points.is_empty() {
            let _ = writeln!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{color}" stroke-width="1.5" stroke-opacity="0.8"/>"#,
                points.trim_end()
            );
        }
        let (x, y) = px(start.position);
        let tip = px(start.position + start.forward() * RADIUS * 1.6);
        let _ = writeln!(
            s,
            r#"<circle cx="{x:.1}" cy="{y:.1}" r="{:.1}" fill="none" stroke="{color}" stroke-width="2"/><line x1="{x:.1}" y1="{y:.1}" x2="{:.1}" y2="{:.1}" stroke="{color}" stroke-width="2"/>"#,
            RADIUS * SCALE,
            tip.0,
            tip.1
        );
        let (x, y) = px(world.robots()[k].pose.position);
        let _ = writeln!(
            s,
            r#"<circle cx="{x:.1}" cy="{y:.1}" r="4" fill="{color}"/>"#
        );
    }
    // Targets.
    let e = world.evaluator();
    for (k, &t) in scenario.targets.iter().enumerate() {
        let (x, y) = px(t);
        let r = 0.18 * SCALE;
        let (fill, stroke) = if e.cleared[k] {
            ("#2a9d4b", "#1b6a32")
        } else if e.detected[k] {
            ("#f08c00", "#a65f00")
        } else {
            ("none", "#d62828")
        };
        let _ = writeln!(
            s,
            r#"<circle cx="{x:.1}" cy="{y:.1}" r="{r:.1}" fill="{fill}" stroke="{stroke}" stroke-width="3"/>"#
        );
    }
    s.push_str("</svg>\n");
    s
}

/// Where a drawing puts things: its size in pixels, and where a point of
/// the floor plan goes, between a header and a footer.
pub(crate) struct Frame {
    pub width: f64,
    pub height: f64,
    header: f64,
    plan_height: f64,
}

impl Frame {
    /// The frame of `world`'s floor plan, wide enough for the caption, with
    /// `header` and `footer` pixels above and below it.
    pub(crate) fn of(world: &World, header: f64, footer: f64) -> Frame {
        let (w, h) = world.scenario().layout.size();
        Frame {
            width: (w * SCALE).max(700.0),
            height: h * SCALE + header + footer,
            header,
            plan_height: h,
        }
    }

    /// Where the footer starts, px.
    pub(crate) fn plan_bottom(&self) -> f64 {
        self.header + self.plan_height * SCALE
    }

    /// The pixel position of floor-plan point `p` (metres, y up).
    pub(crate) fn px(&self, p: Point) -> (f64, f64) {
        (p.x * SCALE, self.header + (self.plan_height - p.y) * SCALE)
    }
}

/// Opens the document: the `<svg>` element, a white page, and the caption
/// (scenario, team, what was achieved at the episode's end).
pub(crate) fn begin(s: &mut String, world: &World, frame: &Frame) {
    let scenario = world.scenario();
    let (pw, ph) = (frame.width, frame.height);
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{pw:.0}" height="{ph:.0}" viewBox="0 0 {pw:.0} {ph:.0}" font-family="sans-serif">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let out = world.outcome();
    let _ = writeln!(
        s,
        r#"<text x="8" y="18" font-size="14">{} — {} robots, step {}: {} of {} targets cleared, {} detected, reward {:.3}</text>"#,
        escape(&scenario.name),
        scenario.robots.len(),
        out.steps,
        out.cleared,
        out.total,
        out.detected,
        out.reward
    );
}

/// The floor plan: walls, doorways and the start zone, as runs of equal
/// cells along each row.
pub(crate) fn floor_plan(s: &mut String, world: &World, frame: &Frame) {
    let layout = &world.scenario().layout;
    for j in 0..layout.rows {
        let mut i = 0;
        while i < layout.cols {
            let kind = layout.cell_kind(i as isize, j as isize);
            let mut end = i + 1;
            while end < layout.cols && same(layout.cell_kind(end as isize, j as isize), kind) {
                end += 1;
            }
            let fill = match kind {
                CellKind::Wall => Some("#3d3d3d"),
                CellKind::Door(_) => Some("#e9d8a6"),
                CellKind::Start => Some("#eef4fb"),
                CellKind::Floor | CellKind::Outside => None,
            };
            if let Some(fill) = fill {
                let (x, y) = frame.px(Point::new(
                    i as f64 * layout.cell,
                    (j + 1) as f64 * layout.cell,
                ));
                let _ = writeln!(
                    s,
                    r#"<rect x="{x:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" fill="{fill}"/>"#,
                    (end - i) as f64 * layout.cell * SCALE,
                    layout.cell * SCALE
                );
            }
            i = end;
        }
    }
}

/// Robot `k`'s colour in a team of `n`: hues spread around the wheel.
pub(crate) fn robot_color(k: usize, n: usize) -> String {
    format!("hsl({:.0}, 70%, 42%)", 360.0 * k as f64 / n.max(1) as f64)
}

fn same(a: CellKind, b: CellKind) -> bool {
    matches!((a, b), (CellKind::Door(_), CellKind::Door(_))) || a == b
}

pub(crate) fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::control::Constant;
    use crate::world::SimConfig;

    /// Setup 6's first scenario, traced, before its first step.
    pub(crate) fn traced_world() -> World {
        let scenario = crate::builtin_setup("6").unwrap().scenarios[0].clone();
        World::new(
            &scenario,
            &SimConfig {
                trace: true,
                ..SimConfig::default()
            },
        )
    }

    #[test]
    fn the_drawing_has_the_plan_every_robot_and_every_target() {
        let mut world = traced_world();
        let scenario = world.scenario().clone();
        let mut still = Constant(None);
        for _ in 0..3 {
            world.step(&mut still);
        }
        let svg = render(&world);
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
        assert_eq!(svg.matches("<polyline").count(), scenario.robots.len());
        // Start circle and end dot per robot, one circle per target.
        assert_eq!(
            svg.matches("<circle").count(),
            2 * scenario.robots.len() + scenario.targets.len()
        );
        assert_eq!(
            svg.matches(r##"fill="none" stroke="#d62828""##).count(),
            scenario.targets.len(),
            "all missed"
        );
        assert!(svg.contains("setup 6 scenario 0 — 5 robots, step 3: 0 of 4 targets cleared"));
    }
}
