//! The kept setup files are exactly what their seeds generate, and they load.
//! `SRM_WRITE_SETUPS=1 cargo test -p srm-sim --test setups` rewrites them.

use std::path::Path;

use srm_sim::generate::{TABLE1, setup_file};
use srm_sim::{builtin_layout, builtin_setup, load_setup};

fn setups_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/setups")
}

#[test]
fn kept_setup_files_are_what_their_seeds_generate() {
    let write = std::env::var_os("SRM_WRITE_SETUPS").is_some();
    for spec in TABLE1 {
        let text = setup_file(spec).unwrap();
        let path = setups_dir().join(format!("setup{}.toml", spec.id));
        if write {
            std::fs::write(&path, &text).unwrap();
        }
        let kept = std::fs::read_to_string(&path).unwrap();
        assert!(
            kept == text,
            "{} differs from what seed {} generates",
            path.display(),
            spec.seed
        );
    }
}

#[test]
fn every_builtin_setup_matches_table_1() {
    for spec in TABLE1 {
        let setup = builtin_setup(spec.id).unwrap();
        assert_eq!(setup.scenarios.len(), spec.scenarios, "setup {}", spec.id);
        for s in &setup.scenarios {
            assert_eq!(
                (s.robots.len(), s.targets.len(), s.max_steps),
                (spec.robots, spec.targets, 1000)
            );
        }
        // The file on disk loads the same way, resolving its layout path.
        let from_disk = load_setup(setups_dir().join(format!("setup{}.toml", spec.id))).unwrap();
        assert_eq!(from_disk.scenarios.len(), setup.scenarios.len());
        assert_eq!(from_disk.scenarios[0].robots, setup.scenarios[0].robots);
        assert_eq!(
            from_disk.scenarios[0].layout.openings,
            setup.scenarios[0].layout.openings
        );
    }
    assert_eq!(builtin_setup("3").unwrap().scenarios.len(), 30);
}

#[test]
fn setup_2_uses_no_target_position_of_setup_1_and_setup_3_only_adds_robots() {
    let s1 = builtin_setup("1").unwrap();
    let s2 = builtin_setup("2").unwrap();
    for t2 in s2.scenarios.iter().flat_map(|s| &s.targets) {
        for t1 in s1.scenarios.iter().flat_map(|s| &s.targets) {
            assert!((t1 - t2).norm() >= 1.0, "{t2} is near setup 1's {t1}");
        }
    }
    for id in ["3-15", "3-35", "4b"] {
        let s = builtin_setup(id).unwrap();
        for (a, b) in s.scenarios.iter().zip(&s1.scenarios) {
            assert_eq!(a.targets, b.targets, "setup {id}");
        }
    }
}

#[test]
fn layouts_have_the_areas_of_table_1_within_2_percent() {
    let table = [
        ("8rooms", 252.0, 8),
        ("8rooms_narrow", 252.0, 8),
        ("6rooms", 209.0, 6),
        ("10rooms", 382.0, 10),
        ("12rooms", 408.0, 12),
        ("16rooms", 441.0, 16),
        ("30rooms", 910.0, 30),
        ("5rooms", 106.0, 5),
    ];
    for (name, area, rooms) in table {
        let l = builtin_layout(name).unwrap();
        assert!(
            (l.area() - area).abs() <= 0.02 * area,
            "{name}: {} m² vs {area} m²",
            l.area()
        );
        // Every room has a doorway to the corridor; joined corridors and the
        // 10-room lobby add doorways of their own.
        assert!(
            l.openings.len() >= rooms,
            "{name} has {} doorways",
            l.openings.len()
        );
    }
    let narrow = builtin_layout("8rooms_narrow").unwrap();
    let wide = builtin_layout("8rooms").unwrap();
    assert!(narrow.openings.iter().all(|o| o.width == 1.0));
    assert!(wide.openings.iter().all(|o| o.width == 1.5));
}
