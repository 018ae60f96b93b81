//! What a learning run reports: one record per generation, as CSV and as a
//! learning-curve plot (SVG, by plotters).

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
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (720, 420)).into_drawing_area();
        draw_curve(&root, log, baseline, title).expect("drawing to a string cannot fail");
        root.present().expect("drawing to a string cannot fail");
    }
    svg
}

fn draw_curve<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    log: &[GenerationRecord],
    baseline: f64,
    title: &str,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let last = log.last().map_or(1, |r| r.generation).max(1);
    let top = log
        .iter()
        .map(|r| r.best)
        .fold(baseline, f64::max)
        .clamp(0.5, 1.0);
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(48)
        .build_cartesian_2d(0usize..last, 0.0..top * 1.05)?;
    chart
        .configure_mesh()
        .x_desc("generation")
        .y_desc("fitness (equation 2)")
        .draw()?;
    let series = [
        (
            "best",
            BLUE,
            log.iter()
                .map(|r| (r.generation, r.best))
                .collect::<Vec<_>>(),
        ),
        (
            "mean",
            GREEN,
            log.iter().map(|r| (r.generation, r.mean)).collect(),
        ),
        (
            "worst",
            BLACK,
            log.iter().map(|r| (r.generation, r.worst)).collect(),
        ),
    ];
    for (name, color, points) in series {
        chart
            .draw_series(LineSeries::new(
                points.iter().copied(),
                color.stroke_width(2),
            ))?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color));
        chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
    }
    chart
        .draw_series(LineSeries::new(
            [(0, baseline), (last, baseline)],
            RED.stroke_width(1),
        ))?
        .label(format!("baseline {baseline}"))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], RED));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::LowerRight)
        .draw()?;
    Ok(())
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
}
