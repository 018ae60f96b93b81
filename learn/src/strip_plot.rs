//! The figure of `srmc assess --plot`: one column per rulebase (or per
//! folder of learning runs), every value of it as a small circle (a
//! scenario's mean, or a run's), and its mean with the 95% confidence
//! interval of the mean, over the paper's 0.35 baseline as a red line.

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::assess::Summary;
use crate::experiment::stats::{Alternative, one_sample};

/// One column: its label and its values.
pub struct Column {
    pub label: String,
    pub values: Vec<f64>,
}

/// The columns as an SVG document titled `title`, a circle's meaning named
/// in the legend by `what` ("scenario means", "runs"), wider with more
/// columns.
pub fn strip_plot_svg(columns: &[Column], baseline: f64, title: &str, what: &str) -> String {
    let mut svg = String::new();
    {
        let width = 240 + 120 * columns.len() as u32;
        let root = SVGBackend::with_string(&mut svg, (width.min(1600), 420)).into_drawing_area();
        draw(&root, columns, baseline, title, what).expect("drawing to a string cannot fail");
        root.present().expect("drawing to a string cannot fail");
    }
    svg
}

/// A column's mean and the half-width of its 95% confidence interval (0
/// for fewer than two values).
fn mean_and_ci(values: &[f64]) -> (f64, f64) {
    let ci = one_sample(values, 0.0, Alternative::TwoSided).map_or(0.0, |t| t.ci95);
    (Summary::of(values).mean, ci)
}

/// A chart of categories side by side: a column at each integer x.
pub(crate) type CategoryChart<'a, DB> =
    ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The chart of a figure of categories side by side: one column per
/// label, named under it (`x_desc` below them all), and rewards from 0 to
/// `top` up the side.
pub(crate) fn category_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    labels: &[String],
    x_desc: &str,
    top: f64,
) -> Result<CategoryChart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let n = labels.len();
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(48)
        .build_cartesian_2d(-0.5..n as f64 - 0.5, 0.0..top)?;
    let label = |x: &f64| {
        let i = x.round();
        let on_column = (x - i).abs() < 1e-9 && i >= 0.0;
        (on_column.then(|| labels.get(i as usize)).flatten())
            .map_or_else(String::new, String::clone)
    };
    chart
        .configure_mesh()
        .disable_x_mesh()
        .light_line_style(WHITE)
        // At most n + 1 labels: plotters' tick step is then 1, one per column.
        .x_labels(n + 1)
        .x_desc(x_desc)
        .y_desc("reward (equation 2)")
        .x_label_formatter(&label)
        .draw()?;
    Ok(chart)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    columns: &[Column],
    baseline: f64,
    title: &str,
    what: &str,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let n = columns.len();
    let top = (columns.iter())
        .flat_map(|c| {
            let (mean, ci) = mean_and_ci(&c.values);
            c.values.iter().copied().chain([mean + ci])
        })
        .fold(baseline.max(1.0), f64::max)
        // Room above the values for the legend.
        * 1.3;
    let root = root.titled(title, ("sans-serif", 18))?;
    let labels: Vec<String> = columns.iter().map(|c| c.label.clone()).collect();
    let mut chart = category_chart(&root, &labels, "", top)?;
    chart
        .draw_series(LineSeries::new(
            [(-0.5, baseline), (n as f64 - 0.5, baseline)],
            RED.stroke_width(1),
        ))?
        .label(format!("baseline {baseline}"))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], RED));
    // The values spread a little across their column, in their order, so
    // that equal ones stay apart.
    let spread = |k: usize, of: usize| (k as f64 + 0.5) / of.max(1) as f64 * 0.3 - 0.15;
    chart
        .draw_series(columns.iter().enumerate().flat_map(|(i, c)| {
            (c.values.iter().enumerate()).map(move |(k, &v)| {
                Circle::new(
                    (i as f64 + spread(k, c.values.len()), v),
                    3,
                    BLACK.stroke_width(1),
                )
            })
        }))?
        .label(what)
        .legend(|(x, y)| Circle::new((x + 8, y), 3, BLACK.stroke_width(1)));
    chart
        .draw_series(columns.iter().enumerate().map(|(i, c)| {
            let (mean, ci) = mean_and_ci(&c.values);
            let x = i as f64 + 0.25;
            ErrorBar::new_vertical(x, mean - ci, mean, mean + ci, BLUE.stroke_width(2), 10)
        }))?
        .label("mean, 95% CI")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], BLUE.stroke_width(2)));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_value_is_a_circle_and_every_column_a_mean_with_its_interval() {
        let columns = [
            Column {
                label: "team".into(),
                values: vec![0.6, 0.7, 0.8],
            },
            Column {
                label: "ga only".into(),
                values: vec![0.5, 0.5],
            },
        ];
        let svg = strip_plot_svg(&columns, 0.35, "runs", "runs");
        assert!(svg.starts_with("<svg"), "{}", &svg[..60.min(svg.len())]);
        for text in ["team", "ga only", "baseline 0.35", "mean, 95% CI"] {
            assert!(svg.contains(text), "{text}");
        }
        // 5 values and the legend's circle; a mean marker per column.
        assert_eq!(svg.matches("r=\"3\"").count(), 5 + 1, "{svg}");
        assert_eq!(svg.matches("r=\"5\"").count(), 2, "{svg}");
        let (mean, ci) = mean_and_ci(&columns[0].values);
        assert!((mean - 0.7).abs() < 1e-12);
        // t(2) at 97.5% is 4.303; the standard error is 0.1 / sqrt(3).
        assert!((ci - 4.302653 * 0.1 / 3f64.sqrt()).abs() < 1e-5, "{ci}");
        assert_eq!(mean_and_ci(&[0.4]), (0.4, 0.0));
    }
}
