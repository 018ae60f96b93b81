//! Layouts whose sizes would make the simulator's grids explode are refused
//! at load time, labelled on the value; faults found only when a scenario is
//! generated on a layout are located in its text.

use std::sync::Arc;

use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_sim::generate::{GenerateError, generate, scenario};
use srm_sim::layout::{MAX_CELL, MAX_SIDE, MIN_CELL, parse_layout_places};
use srm_sim::{SimConfig, World, parse_layout};

fn layout(cell: &str, plan: &str) -> String {
    format!("name = \"x\"\ncell = {cell}\nplan = '''\n{plan}'''\n")
}

const BOX: &str = "#####\n#S..#\n#####\n";

/// The text `e` is labelled on.
fn at<'a>(text: &'a str, e: &srm_sim::SimError) -> &'a str {
    &text[e.span.clone().expect("a label")]
}

#[test]
fn cells_too_large_or_too_small_are_refused_on_the_value() {
    for cell in [
        "1e6", "1e300", "500", "5.01", "0.049", "1e-300", "0.0", "-1", "nan", "inf",
    ] {
        let text = layout(cell, BOX);
        let e = parse_layout("f.toml", &text).unwrap_err();
        assert!(!e.syntax, "{cell}: {e}");
        assert_eq!(at(&text, &e), cell, "{e}");
        assert_eq!(
            e.message, "`cell` must be between 0.05 and 5 metres",
            "{cell}"
        );
    }
    // The 5-room layout of the examples at 500 m a cell (12 km x 9 km).
    let five =
        include_str!("../../examples/layouts/5rooms.toml").replace("cell = 0.5", "cell = 500");
    assert!(five.contains("cell = 500"));
    assert_eq!(
        at(&five, &parse_layout("5rooms.toml", &five).unwrap_err()),
        "500"
    );
    for cell in ["0.05", "5", "5.0", "0.5"] {
        assert!(
            parse_layout("f.toml", &layout(cell, "######\n#S...#\n######\n")).is_ok(),
            "{cell}"
        );
    }
}

#[test]
fn plans_wider_or_taller_than_a_kilometre_are_refused() {
    // 201 cells of 5 m: 1005 m, with an allowed cell size.
    let wide = format!(
        "{}\n#S{}#\n{}\n",
        "#".repeat(201),
        ".".repeat(198),
        "#".repeat(201)
    );
    let text = layout("5", &wide);
    let e = parse_layout("f.toml", &text).unwrap_err();
    assert!(!e.syntax);
    assert_eq!(at(&text, &e), "5", "{e}");
    assert_eq!(
        e.message,
        "the plan is 1005 m x 15 m (201 x 3 cells of 5 m): at most 1000 m a side"
    );
    assert_eq!(e.also.len(), 1);
    assert_eq!(&text[e.also[0].clone()], "#", "the plan's first character");
    // 2001 rows of 0.5 m.
    let tall = format!("###\n{}###\n", "#S#\n".repeat(1999));
    let text = layout("0.5", &tall);
    let e = parse_layout("f.toml", &text).unwrap_err();
    assert!(e.message.starts_with("the plan is 1.5 m x 1000.5 m"), "{e}");
    // Exactly 1000 m is allowed, and a scenario and world build on it.
    let edge = format!(
        "{}\n#SSS{}#\n#SSS{}#\n{}\n",
        "#".repeat(200),
        ".".repeat(195),
        ".".repeat(195),
        "#".repeat(200)
    );
    let l = parse_layout("f.toml", &layout("5", &edge)).unwrap();
    assert_eq!(l.size(), (1000.0, 20.0));
    let s = scenario(Arc::new(l), 4, 20, 10, 1).unwrap();
    let mut world = World::new(&s, &SimConfig::default());
    world.reset(1, 0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Whatever the cell and the plan's size, a layout either is refused on
    /// its `cell` value or is within the bounds every derived grid assumes.
    #[test]
    fn accepted_layouts_are_within_the_bounds(
        exp in -320.0f64..320.0,
        mantissa in 1.0f64..10.0,
        cols in 3usize..400,
        rows in 3usize..40,
    ) {
        let cell = mantissa * 10f64.powf(exp / 10.0);
        let plan = format!(
            "{}\n{}{}\n",
            "#".repeat(cols),
            format!("#S{}#\n", ".".repeat(cols - 3)).repeat(rows - 2),
            "#".repeat(cols)
        );
        let cell_text = format!("{cell:e}");
        let text = layout(&cell_text, &plan);
        match parse_layout("f.toml", &text) {
            Ok(l) => {
                prop_assert!((MIN_CELL..=MAX_CELL).contains(&l.cell), "{}", l.cell);
                let (w, h) = l.size();
                prop_assert!(w <= MAX_SIDE && h <= MAX_SIDE, "{w} x {h}");
            }
            Err(e) => {
                prop_assert!(!e.syntax, "{e}");
                prop_assert_eq!(at(&text, &e), cell_text.as_str(), "{}", e);
                let (w, h) = (cols as f64 * cell, rows as f64 * cell);
                prop_assert!(
                    !(MIN_CELL..=MAX_CELL).contains(&cell) || w > MAX_SIDE || h > MAX_SIDE,
                    "{e}"
                );
            }
        }
    }
}

#[test]
fn a_start_zone_too_small_is_labelled_on_its_cells() {
    let text = layout("0.5", "########\n#.SS...#\n#.SS...#\n#......#\n########\n");
    let (l, places) = parse_layout_places("f.toml", &text).unwrap();
    assert_eq!(
        places
            .start
            .iter()
            .map(|s| &text[s.clone()])
            .collect::<Vec<_>>(),
        ["SS", "SS"]
    );
    assert_eq!(&text[places.cell.clone()], "0.5");
    assert!(text[places.plan.clone()].starts_with("'''\n####"));
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let g = generate(&l, 5, 1, &[], &mut rng).unwrap_err();
    assert_eq!(
        g,
        GenerateError::StartZone {
            holds: 2,
            robots: 5
        }
    );
    let e = g.located("f.toml", &text, &places);
    assert!(!e.syntax);
    assert_eq!(
        e.to_string(),
        "f.toml:5:3: the start zone has room for 2 robots (0.75 m apart, clear of walls), not 5"
    );
    assert_eq!(at(&text, &e), "SS");
    assert_eq!(
        e.also.iter().map(|s| &text[s.clone()]).collect::<Vec<_>>(),
        ["SS"]
    );
    // A zone of many lines is labelled as a whole.
    let plan = format!("####\n{}####\n", "#S.#\n".repeat(12));
    let text = layout("0.5", &plan);
    let (l, places) = parse_layout_places("f.toml", &text).unwrap();
    assert_eq!(places.start.len(), 12);
    let e = generate(&l, 1, 1, &[], &mut rng)
        .unwrap_err()
        .located("f.toml", &text, &places);
    let whole = at(&text, &e);
    assert!(
        whole.starts_with("S.#\n#S") && whole.ends_with("#S"),
        "{whole:?}"
    );
    assert!(e.also.is_empty());
}

#[test]
fn no_floor_and_too_many_targets_are_labelled_on_the_plan() {
    let text = layout("0.5", "######\n#SSSS#\n#SSSS#\n######\n");
    let (l, places) = parse_layout_places("f.toml", &text).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let g = generate(&l, 1, 1, &[], &mut rng).unwrap_err();
    assert_eq!(g, GenerateError::NoFloor);
    let e = g.located("f.toml", &text, &places);
    assert_eq!(e.location, Some((3, 8)));
    assert_eq!(at(&text, &e), "'''\n######\n#SSSS#\n#SSSS#\n######\n'''");
    assert_eq!(
        e.message,
        "no floor outside the start zone and doorways is reachable from the start zone"
    );

    let text = layout(
        "0.5",
        "##########\n#SSS.....#\n#SSS.....#\n#SSS.....#\n##########\n",
    );
    let (l, places) = parse_layout_places("f.toml", &text).unwrap();
    let g = generate(&l, 1, 100, &[], &mut rng).unwrap_err();
    let GenerateError::Targets {
        targets,
        placed,
        floor,
    } = g
    else {
        panic!("{g:?}");
    };
    assert_eq!((targets, floor), (100, 3.75));
    assert!((1..100).contains(&placed), "{placed}");
    let e = g.located("f.toml", &text, &places);
    assert!(at(&text, &e).starts_with("'''\n###"));
    assert!(
        e.message.starts_with(
            "cannot place 100 targets 1 m apart and 0.3 m from walls on the 3.75 m² of floor reachable from the start zone (placed "
        ),
        "{e}"
    );
}
