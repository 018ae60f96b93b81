//! The layout and setup loaders never panic, whatever the text: they return
//! a layout or a located error.

use proptest::prelude::*;
use srm_sim::{parse_layout, parse_setup};

const PIECES: &[&str] = &[
    "name = \"x\"\n",
    "cell = 0.5\n",
    "cell = -1\n",
    "cell = 1e308\n",
    "cell = 500\n",
    "cell = 0.01\n",
    "cell = 5\n",
    "plan = '''\n",
    "'''\n",
    "\"\"\"\n",
    "#####\n",
    "#S..#\n",
    "#.D.#\n",
    "#DD.#\n",
    "# S #\n",
    "#S\n",
    "D\n",
    "\r\n",
    "x",
    "°",
    "\n",
    "id = \"1\"\n",
    "layout = \"l.toml\"\n",
    "max_steps = 10\n",
    "max_steps = -3\n",
    "[[scenario]]\n",
    "robots = [[1.0, 1.2, 0]]\n",
    "robots = [[1e9, -1, 0]]\n",
    "targets = [[1.6, 1.2]]\n",
    "targets = [[\"a\", 1]]\n",
    "robots = [[nan, 1, 0]]\n",
    "targets = [[inf, 1]]\n",
];

/// An error with a line and column and a span of whole characters inside
/// `text` (toml may point just past the end: at the end of the file).
fn located(e: &srm_sim::SimError, text: &str) -> bool {
    e.location.is_some()
        && e.span.as_ref().is_some_and(|s| {
            let end = s.end.min(text.len());
            s.start <= end && text.is_char_boundary(s.start.min(end)) && text.is_char_boundary(end)
        })
}

const LAYOUT: &str =
    "name = \"box\"\ncell = 0.5\nplan = '''\n######\n#S...#\n#....#\n######\n'''\n";

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn layouts_load_or_fail_with_a_location(pieces in prop::collection::vec(prop::sample::select(PIECES), 0..24)) {
        let text: String = pieces.concat();
        if let Err(e) = parse_layout("f.toml", &text) {
            prop_assert!(located(&e, &text), "{e}");
        }
    }

    #[test]
    fn setups_load_or_fail_with_a_location(pieces in prop::collection::vec(prop::sample::select(PIECES), 0..24)) {
        let text: String = pieces.concat();
        if let Err(e) = parse_setup("s.toml", &text, &|_| parse_layout("l.toml", LAYOUT)) {
            prop_assert!(located(&e, &text), "{e}");
        }
    }

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
        if let Err(e) = parse_layout("f.toml", &text) {
            prop_assert!(e.span.is_none() || located(&e, &text), "{e}");
        }
        let _ = parse_setup("s.toml", &text, &|_| parse_layout("l.toml", LAYOUT));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    /// What `srmc setup` writes reads back as the scenarios generated.
    #[test]
    fn generated_setup_files_read_back_as_generated(
        robots in 1usize..12,
        targets in 1usize..12,
        count in 1usize..4,
        seed in any::<u64>(),
        id in "(?s).{0,12}",
        comment in "(?s).{0,40}",
    ) {
        let layout = srm_sim::builtin_layout("6rooms.toml").unwrap();
        let placed = srm_sim::generate::scenarios(&layout, robots, targets, count, seed).unwrap();
        let keys = srm_sim::generate::SetupKeys {
            id: &id,
            purpose: &comment,
            layout: "6rooms.toml",
            max_steps: 700,
            seed,
        };
        let text = srm_sim::generate::setup_text(std::slice::from_ref(&comment), &keys, &placed);
        let setup = parse_setup("mine.toml", &text, &|_| Ok(layout.clone())).unwrap();
        prop_assert_eq!(&setup.id, &id);
        prop_assert_eq!(&setup.purpose, &comment);
        prop_assert_eq!(setup.seed, Some(seed));
        prop_assert_eq!(setup.scenarios.len(), count);
        for (s, (poses, spots)) in setup.scenarios.iter().zip(&placed) {
            prop_assert_eq!(s.max_steps, 700);
            prop_assert_eq!(&s.targets, spots);
            prop_assert_eq!(s.robots.len(), poses.len());
            for (a, b) in s.robots.iter().zip(poses) {
                prop_assert_eq!(a.position, b.position);
                prop_assert!((a.heading - b.heading).abs() < 1e-12, "{} {}", a.heading, b.heading);
            }
        }
    }
}
