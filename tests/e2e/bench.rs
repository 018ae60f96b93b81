//! `srmc bench`: the rule engine timed with a rulebase, on drawn or
//! recorded percepts, a row per group of track counts. What is checked is
//! the report's shape and counts, not the times (which vary by machine).

use crate::util::{code, record, srmc, stderr, stdout, temp_dir};

/// The report's rows: tracks, percepts, and ns per decision (`None`: the
/// group is empty).
fn rows(report: &str) -> Vec<(String, usize, Option<f64>)> {
    report
        .lines()
        .skip(2)
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (w[0].to_string(), w[1].parse().unwrap(), w[2].parse().ok())
        })
        .collect()
}

#[test]
fn drawn_percepts_are_timed_by_their_tracks() {
    let o = srmc(&["bench", "stdlib/apriori.srm", "--seconds", "0.05"], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let report = stdout(&o);
    assert!(
        report.starts_with(
            "rules `stdlib/apriori.srm` (8 rules) on 1024 percepts drawn from the declared ranges, 0.05 s:\n"
        ),
        "{report}"
    );
    let rows = rows(&report);
    let groups: Vec<&str> = rows.iter().map(|r| r.0.as_str()).collect();
    assert_eq!(
        groups,
        ["0", "1-4", "5-9", "10-19", "20+", "all"],
        "{report}"
    );
    let (all, groups) = rows.split_last().unwrap();
    assert_eq!(groups.iter().map(|r| r.1).sum::<usize>(), 1024);
    assert_eq!(all.1, 1024);
    for (_, n, ns) in groups {
        assert_eq!(*n > 0, ns.is_some_and(|t| t > 0.0), "{report}");
    }
    assert!(all.2.is_some_and(|t| t > 0.0), "{report}");
    assert!(
        report.contains(" M decisions a second on one thread)"),
        "{report}"
    );
}

#[test]
fn recorded_percepts_are_timed_and_bad_input_refused() {
    let dir = temp_dir("bench_recorded");
    let path = &record(&dir, "stdlib/apriori.srm", "run.jsonl", "0");
    let lines = std::fs::read_to_string(path).unwrap().lines().count();
    let o = srmc(
        &[
            "bench",
            "stdlib/apriori.srm",
            path,
            path,
            "--seconds",
            "0.05",
        ],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let report = stdout(&o);
    assert!(
        report.contains(&format!(
            "on the {} recorded percepts of 2 recordings",
            2 * lines
        )),
        "{report}"
    );
    assert_eq!(rows(&report).last().unwrap().1, 2 * lines);

    let bad = dir.join("bad.jsonl");
    std::fs::write(&bad, "{}\n").unwrap();
    let o = srmc(
        &["bench", "stdlib/apriori.srm", bad.to_str().unwrap()],
        None,
    );
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("[E606]"), "{}", stderr(&o));
    assert_eq!(stdout(&o), "");
    for seconds in ["0", "601", "x"] {
        let o = srmc(&["bench", "stdlib/apriori.srm", "--seconds", seconds], None);
        assert_eq!(code(&o), 2, "{seconds}");
    }
}
