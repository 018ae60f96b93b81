//! Drawing an episode as SVG: the floor plan, every robot's start pose and
//! trajectory, and the targets (cleared, detected only, missed).

use std::fmt::Write as _;

use crate::geometry::Point;
use crate::layout::CellKind;
use crate::robot::RADIUS;
use crate::world::World;

/// Pixels per metre.
const SCALE: f64 = 40.0;
/// Room above the plan for the caption, px.
const HEADER: f64 = 48.0;

/// The episode so far as an SVG document. Trajectories need the world to
/// have been run with `SimConfig::trace` on; without it only start poses and
/// current poses are drawn.
pub fn render(world: &World) -> String {
    let scenario = world.scenario();
    let layout = &scenario.layout;
    let (w, h) = layout.size();
    // Wide enough for the caption even for a small plan.
    let (pw, ph) = ((w * SCALE).max(700.0), h * SCALE + HEADER);
    let px = |p: Point| (p.x * SCALE, HEADER + (h - p.y) * SCALE);
    let mut s = String::new();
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
    let _ = writeln!(
        s,
        r##"<text x="8" y="40" font-size="12"><tspan fill="#2a9d4b">● cleared</tspan>  <tspan fill="#f08c00">● detected only</tspan>  <tspan fill="#d62828">○ missed</tspan>  ◯ start pose  • end</text>"##
    );
    // Floor plan: runs of equal cells along each row.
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
                let (x, y) = px(Point::new(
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
    // Trajectories and poses.
    let n = scenario.robots.len();
    for (k, start) in scenario.robots.iter().enumerate() {
        let color = format!("hsl({:.0}, 70%, 42%)", 360.0 * k as f64 / n.max(1) as f64);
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

fn same(a: CellKind, b: CellKind) -> bool {
    matches!((a, b), (CellKind::Door(_), CellKind::Door(_))) || a == b
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::Constant;
    use crate::world::SimConfig;

    #[test]
    fn the_drawing_has_the_plan_every_robot_and_every_target() {
        let scenario = crate::builtin_setup("6").unwrap().scenarios[0].clone();
        let mut world = World::new(
            &scenario,
            &SimConfig {
                trace: true,
                ..SimConfig::default()
            },
        );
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
