//! Figures 6–10 of the paper as SVG (plotters, in the style of
//! [`crate::report`]): for each test setup, the mean reward with a ±std
//! error bar per rulebase, every scenario's mean as a small circle, and the
//! 0.35 baseline as a red line.

use plotters::prelude::*;

use crate::assess::Summary;
use crate::experiment::protocol::Rules;
use crate::experiment::table::{Cell, Report};
use crate::strip_plot::category_chart;

/// One figure: its file name and its SVG text.
pub struct Figure {
    pub file: &'static str,
    pub svg: String,
}

/// A category on the x axis: its label and the test it shows.
struct Category {
    label: String,
    setup: &'static str,
    noise: bool,
}

fn cat(label: impl Into<String>, setup: &'static str, noise: bool) -> Category {
    Category {
        label: label.into(),
        setup,
        noise,
    }
}

/// The files of Figures 6 to 10, in order: what an experiment may write
/// besides its tables.
pub const FILE_NAMES: [&str; 5] = [
    "fig6_target_positions.svg",
    "fig7_robot_numbers.svg",
    "fig8_layouts.svg",
    "fig9_layouts_and_robots.svg",
    "fig10_transfer.svg",
];

/// The figures whose setups were tested (a figure with none is left out).
pub fn figures(r: &Report) -> Vec<Figure> {
    let label = |setup: &str| {
        r.row(setup, false)
            .map_or_else(String::new, |row| row.info.label())
    };
    let layouts = |ids: &[&'static str]| ids.iter().map(|&s| cat(label(s), s, false)).collect();
    let specs: Vec<(&'static str, &str, &str, Vec<Category>)> = vec![
        (
            FILE_NAMES[0],
            "Fig. 6: different target positions",
            "setup",
            vec![
                cat("setup 1 (learning set)", "1", false),
                cat("setup 2 (test set)", "2", false),
            ],
        ),
        (
            FILE_NAMES[1],
            "Fig. 7: increasing robot numbers (8 rooms, 10 targets)",
            "robots",
            vec![
                cat("10 (setup 1)", "1", false),
                cat("15", "3-15", false),
                cat("20", "3-20", false),
                cat("25", "3-25", false),
                cat("30", "3-30", false),
                cat("35", "3-35", false),
            ],
        ),
        (
            FILE_NAMES[2],
            "Fig. 8: different room layouts",
            "[rooms, robots]",
            layouts(&["1", "4a", "4b", "4c"]),
        ),
        (
            FILE_NAMES[3],
            "Fig. 9: layouts and robot numbers, each next to its scaled-down version",
            "[rooms, robots]",
            layouts(&["4a", "5a", "1", "5b", "4c", "5c"]),
        ),
        (
            FILE_NAMES[4],
            "Fig. 10: transfer (setup 6), simulation and noise model",
            "setup 6",
            vec![
                cat("simulation (noiseless)", "6", false),
                cat("noise model (hardware stand-in)", "6", true),
            ],
        ),
    ];
    specs
        .into_iter()
        .filter_map(|(file, title, x_desc, cats)| {
            let cats: Vec<Category> = cats
                .into_iter()
                .filter(|c| r.row(c.setup, c.noise).is_some())
                .collect();
            (!cats.is_empty()).then(|| Figure {
                file,
                svg: chart(r, title, x_desc, &cats),
            })
        })
        .collect()
}

fn color(rules: Rules) -> RGBColor {
    match rules {
        Rules::Learned => BLUE,
        Rules::Apriori => RGBColor(0, 150, 70),
    }
}

/// Pixels right of the plot kept for the legend.
const LEGEND_WIDTH: u32 = 190;

fn chart(r: &Report, title: &str, x_desc: &str, cats: &[Category]) -> String {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 440)).into_drawing_area();
        draw(&root, r, title, x_desc, cats).expect("drawing to a string cannot fail");
        root.present().expect("drawing to a string cannot fail");
    }
    svg
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    r: &Report,
    title: &str,
    x_desc: &str,
    cats: &[Category],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 18))?;
    let (plot, legend) = root.split_horizontally(root.dim_in_pixel().0 - LEGEND_WIDTH);
    let rules = r.protocol.rules();
    let cells = |rules: Rules| -> Vec<Option<&Cell>> {
        cats.iter()
            .map(|c| r.row(c.setup, c.noise).and_then(|row| row.cell(rules)))
            .collect()
    };
    let top = rules
        .iter()
        .flat_map(|&ru| cells(ru))
        .flatten()
        .map(|c| {
            let s = c.summary();
            s.mean + s.std
        })
        .fold(1.0, f64::max)
        * 1.05;
    let n = cats.len();
    let labels: Vec<String> = cats.iter().map(|c| c.label.clone()).collect();
    let mut chart = category_chart(&plot, &labels, x_desc, top)?;

    chart.draw_series(LineSeries::new(
        [(-0.5, r.baseline), (n as f64 - 0.5, r.baseline)],
        RED.stroke_width(1),
    ))?;
    let k = rules.len() as f64;
    for (s, &ru) in rules.iter().enumerate() {
        let offset = (s as f64 - (k - 1.0) / 2.0) * 0.16;
        let col = color(ru);
        let points: Vec<(f64, Summary, Vec<f64>)> = cells(ru)
            .iter()
            .enumerate()
            .filter_map(|(i, c)| c.map(|c| (i as f64 + offset, c.summary(), c.scenario_means())))
            .collect();
        chart.draw_series(points.iter().map(|(x, s, _)| {
            ErrorBar::new_vertical(
                *x,
                (s.mean - s.std).max(0.0),
                s.mean,
                s.mean + s.std,
                col.stroke_width(2),
                10,
            )
        }))?;
        chart.draw_series(
            points
                .iter()
                .map(|(x, s, _)| Circle::new((*x, s.mean), 4, col.filled())),
        )?;
        chart.draw_series(points.iter().flat_map(|(x, _, means)| {
            means
                .iter()
                .map(move |&m| Circle::new((*x + 0.05, m), 2, col.stroke_width(1)))
        }))?;
    }

    // The legend, in its own area right of the plot.
    let font = ("sans-serif", 14);
    let mut y = 30;
    for &ru in &rules {
        legend.draw(&Circle::new((12, y), 4, color(ru).filled()))?;
        legend.draw(&Text::new(
            format!("{} (mean ± std)", ru.label()),
            (26, y - 7),
            font,
        ))?;
        y += 22;
    }
    legend.draw(&Circle::new((12, y), 2, BLACK.stroke_width(1)))?;
    legend.draw(&Text::new("scenario means", (26, y - 7), font))?;
    y += 22;
    legend.draw(&PathElement::new(vec![(4, y), (20, y)], RED))?;
    legend.draw(&Text::new(
        format!("baseline {}", r.baseline),
        (26, y - 7),
        font,
    ))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::table::tests::report;

    #[test]
    fn every_figure_is_drawn_when_every_setup_is_tested() {
        let r = report("", |_, _| 0.6);
        let figs = figures(&r);
        let names: Vec<&str> = figs.iter().map(|f| f.file).collect();
        assert_eq!(
            names,
            [
                "fig6_target_positions.svg",
                "fig7_robot_numbers.svg",
                "fig8_layouts.svg",
                "fig9_layouts_and_robots.svg",
                "fig10_transfer.svg"
            ]
        );
        let fig9 = &figs[3].svg;
        for label in [
            "[6, 10]",
            "[12, 20]",
            "[16, 20]",
            "[30, 35]",
            "baseline 0.35",
            "a priori",
        ] {
            assert!(fig9.contains(label), "{label} missing from fig. 9");
        }
        assert!(figs[2].svg.contains("[8, 10] narrow doors"));
    }

    #[test]
    fn figures_without_tested_setups_are_left_out() {
        let r = report("setups = [\"6\"]", |_, _| 0.6);
        let names: Vec<&str> = figures(&r).iter().map(|f| f.file).collect();
        assert_eq!(names, ["fig10_transfer.svg"]);
    }
}
