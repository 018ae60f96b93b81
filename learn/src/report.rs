//! What a learning run reports: one record per generation, as CSV and as a
//! learning-curve plot (SVG, by plotters).

use plotters::coord::types::{RangedCoordf64, RangedCoordusize};
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// The statistics of one generation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GenerationRecord {
    /// 1-based generation number.
    pub generation: usize,
    /// Best, mean and worst fitness over the population.
    pub best: f64,
    pub mean: f64,
    pub worst: f64,
    /// Rule counts over the population after the generation's changes.
    pub min_rules: usize,
    pub mean_rules: f64,
    pub max_rules: usize,
    /// Rules created and deleted by CreateAndDeleteRules, and exchanged by
    /// crossover, summed over the population.
    pub created: usize,
    pub deleted: usize,
    pub exchanged: usize,
    /// Episodes simulated in the generation.
    pub episodes: usize,
    /// Wall time of the generation in seconds: the only column that differs
    /// between two runs of the same configuration.
    pub seconds: f64,
}

/// The CSV header line of [`to_csv`].
pub const CSV_HEADER: &str = "generation,best,mean,worst,min_rules,mean_rules,max_rules,created,deleted,exchanged,episodes,seconds";

/// The records as CSV, with a header line.
pub fn to_csv(log: &[GenerationRecord]) -> String {
    let mut out = String::from(CSV_HEADER);
    out.push('\n');
    for r in log {
        out.push_str(&format!(
            "{},{:.6},{:.6},{:.6},{},{:.2},{},{},{},{},{},{:.3}\n",
            r.generation,
            r.best,
            r.mean,
            r.worst,
            r.min_rules,
            r.mean_rules,
            r.max_rules,
            r.created,
            r.deleted,
            r.exchanged,
            r.episodes,
            r.seconds
        ));
    }
    out
}

/// The learning curve as an SVG document: best, mean and worst fitness per
/// generation, with the paper's 0.35 baseline as a red line.
pub fn learning_curve_svg(log: &[GenerationRecord], baseline: f64, title: &str) -> String {
    svg(|root| draw_curve(root, log, baseline, title))
}

/// The learning curves of several runs of one configuration as an SVG
/// document: each run's best fitness per generation as a thin line, and
/// over the runs that reached each generation the mean of their best and
/// of their population means, with the paper's baseline as a red line.
pub fn runs_curve_svg(logs: &[&[GenerationRecord]], baseline: f64, title: &str) -> String {
    svg(|root| draw_runs(root, logs, baseline, title))
}

/// The learning curves of several configurations, each run several times,
/// as an SVG document: for each (its label, its runs' logs) the mean best
/// fitness per generation over the runs that reached it, a colour each,
/// with the paper's baseline as a red line.
pub fn configurations_curve_svg(
    configurations: &[(String, Vec<&[GenerationRecord]>)],
    baseline: f64,
    title: &str,
) -> String {
    svg(|root| {
        let logs = configurations
            .iter()
            .flat_map(|(_, logs)| logs.iter().copied());
        let (last, top) = extent(logs, baseline);
        let mut chart = axes(root, title, last, top)?;
        for (k, (label, logs)) in configurations.iter().enumerate() {
            let color = Palette99::pick(k).to_rgba();
            let name = format!("{label}: best, mean of {}", logs.len());
            line(
                &mut chart,
                &mean_over_runs(logs, |r| r.best),
                color,
                2,
                Some(&name),
            )?;
        }
        baseline_and_legend(&mut chart, baseline, last)
    })
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;
type Chart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordusize, RangedCoordf64>>;
/// What drawing on an SVG string returns (it cannot fail).
type Drawn = Result<(), DrawingAreaErrorKind<std::io::Error>>;

/// The SVG text of what `draw` draws on a 720 × 420 plot.
fn svg(draw: impl FnOnce(&Area<'_>) -> Drawn) -> String {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (720, 420)).into_drawing_area();
        draw(&root).expect("drawing to a string cannot fail");
        root.present().expect("drawing to a string cannot fail");
    }
    svg
}

/// The fitness axes over generations 0 to `last` and fitness 0 to a
/// little above `top` (at least 0.5, at most 1), titled.
fn axes<'a, 'b>(
    root: &'a Area<'b>,
    title: &str,
    last: usize,
    top: f64,
) -> Result<Chart<'a, 'b>, DrawingAreaErrorKind<std::io::Error>> {
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(48)
        .build_cartesian_2d(0usize..last.max(1), 0.0..top.clamp(0.5, 1.0) * 1.05)?;
    chart
        .configure_mesh()
        .x_desc("generation")
        .y_desc("fitness (equation 2)")
        .draw()?;
    Ok(chart)
}

/// `points` joined by a line of `color` and `width`, in the legend as
/// `name` if named.
fn line(
    chart: &mut Chart<'_, '_>,
    points: &[(usize, f64)],
    color: RGBAColor,
    width: u32,
    name: Option<&str>,
) -> Drawn {
    let drawn = chart.draw_series(LineSeries::new(
        points.iter().copied(),
        color.stroke_width(width),
    ))?;
    if let Some(name) = name {
        drawn
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color));
    }
    Ok(())
}

/// The baseline as a red line across the plot, and the legend.
fn baseline_and_legend<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>, baseline: f64, last: usize) -> Drawn {
    let across = [(0, baseline), (last.max(1), baseline)];
    line(
        chart,
        &across,
        RED.to_rgba(),
        1,
        Some(&format!("baseline {baseline}")),
    )?;
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::LowerRight)
        .draw()
}

/// A curve of one run's log: its name, colour, and value per generation.
type Series = (&'static str, RGBColor, fn(&GenerationRecord) -> f64);

fn draw_curve(root: &Area<'_>, log: &[GenerationRecord], baseline: f64, title: &str) -> Drawn {
    let last = log.last().map_or(1, |r| r.generation);
    let top = log.iter().map(|r| r.best).fold(baseline, f64::max);
    let mut chart = axes(root, title, last, top)?;
    let series: [Series; 3] = [
        ("best", BLUE, |r| r.best),
        ("mean", GREEN, |r| r.mean),
        ("worst", BLACK, |r| r.worst),
    ];
    for (name, color, value) in series {
        let points: Vec<(usize, f64)> = log.iter().map(|r| (r.generation, value(r))).collect();
        line(&mut chart, &points, color.to_rgba(), 2, Some(name))?;
        chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
    }
    baseline_and_legend(&mut chart, baseline, last)
}

/// The last generation any of `logs` reached (at least 1), and the best
/// fitness in them or the baseline, the higher: how far the axes go.
fn extent<'a>(logs: impl Iterator<Item = &'a [GenerationRecord]>, baseline: f64) -> (usize, f64) {
    logs.flatten().fold((1, baseline), |(last, top), r| {
        (last.max(r.generation), top.max(r.best))
    })
}

/// Per generation (1 to the last any run reached), the mean of `value`
/// over the runs that reached it.
fn mean_over_runs(
    logs: &[&[GenerationRecord]],
    value: impl Fn(&GenerationRecord) -> f64,
) -> Vec<(usize, f64)> {
    let last = logs
        .iter()
        .filter_map(|l| l.last())
        .map(|r| r.generation)
        .max();
    (1..=last.unwrap_or(0))
        .filter_map(|g| {
            let at: Vec<f64> = (logs.iter())
                .filter_map(|l| l.iter().find(|r| r.generation == g))
                .map(&value)
                .collect();
            (!at.is_empty()).then(|| (g, at.iter().sum::<f64>() / at.len() as f64))
        })
        .collect()
}

fn draw_runs(root: &Area<'_>, logs: &[&[GenerationRecord]], baseline: f64, title: &str) -> Drawn {
    let (last, top) = extent(logs.iter().copied(), baseline);
    let mut chart = axes(root, title, last, top)?;
    for (k, log) in logs.iter().enumerate() {
        let points: Vec<(usize, f64)> = log.iter().map(|r| (r.generation, r.best)).collect();
        let name = (k == 0).then_some("best, each run");
        line(&mut chart, &points, BLUE.mix(0.3), 1, name)?;
    }
    let n = logs.len();
    for (name, color, points) in [
        (
            format!("best, mean of {n} runs"),
            BLUE,
            mean_over_runs(logs, |r| r.best),
        ),
        (
            format!("population mean, mean of {n} runs"),
            GREEN,
            mean_over_runs(logs, |r| r.mean),
        ),
    ] {
        line(&mut chart, &points, color.to_rgba(), 3, Some(&name))?;
    }
    baseline_and_legend(&mut chart, baseline, last)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(g: usize, best: f64) -> GenerationRecord {
        GenerationRecord {
            generation: g,
            best,
            mean: best / 2.0,
            worst: 0.0,
            min_rules: 3,
            mean_rules: 4.5,
            max_rules: 6,
            created: 8,
            deleted: 2,
            exchanged: 4,
            episodes: 120,
            seconds: 1.25,
        }
    }

    #[test]
    fn csv_has_a_header_and_a_row_per_generation() {
        let csv = to_csv(&[record(1, 0.2), record(2, 0.4)]);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], CSV_HEADER);
        assert_eq!(
            lines[2],
            "2,0.400000,0.200000,0.000000,3,4.50,6,8,2,4,120,1.250"
        );
        assert_eq!(lines.len(), 3);
    }

    #[test]
    fn the_curve_is_an_svg_with_the_baseline() {
        let svg = learning_curve_svg(&[record(1, 0.2), record(2, 0.4)], 0.35, "setup 1");
        assert!(svg.starts_with("<svg"), "{}", &svg[..60.min(svg.len())]);
        assert!(svg.contains("baseline 0.35"));
        assert!(svg.contains("setup 1"));
    }

    #[test]
    fn configurations_get_a_line_each() {
        let long = [record(1, 0.2), record(2, 0.4), record(3, 0.6)];
        let short = [record(1, 0.4)];
        let configurations = vec![
            ("default".to_string(), vec![&long[..], &short[..]]),
            ("ga_only".to_string(), vec![&short[..]]),
        ];
        let svg = configurations_curve_svg(&configurations, 0.35, "compared");
        for label in [
            "default: best, mean of 2",
            "ga_only: best, mean of 1",
            "compared",
        ] {
            assert!(svg.contains(label), "{label}");
        }
        // A line of width 2 per configuration.
        assert_eq!(svg.matches("stroke-width=\"2\"").count(), 2, "{svg}");
    }

    #[test]
    fn the_runs_curve_averages_each_generation_over_the_runs_that_reached_it() {
        let long = [record(1, 0.2), record(2, 0.4), record(3, 0.6)];
        let short = [record(1, 0.4)];
        let best = mean_over_runs(&[&long, &short], |r| r.best);
        assert_eq!(best, vec![(1, 0.30000000000000004), (2, 0.4), (3, 0.6)]);
        let svg = runs_curve_svg(&[&long, &short], 0.35, "2 runs");
        assert!(svg.starts_with("<svg"), "{}", &svg[..60.min(svg.len())]);
        for label in [
            "best, each run",
            "best, mean of 2 runs",
            "population mean, mean of 2 runs",
        ] {
            assert!(svg.contains(label), "{label}");
        }
        // A faint line per run (and its legend's), and the two means bold.
        assert_eq!(svg.matches("opacity=\"0.3\"").count(), 2 + 1, "{svg}");
        assert_eq!(svg.matches("stroke-width=\"3\"").count(), 2, "{svg}");
    }
}
