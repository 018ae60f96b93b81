//! `srmc diff`: the rule-by-rule report of an edit of the a priori rules
//! (snapshot), the verdict and `--exit-code`, the simulated comparison
//! (each rulebase's rewards as `srmc assess` gives them, the same whatever
//! the thread count), and bad input.

use crate::util::{code, srmc, stderr, stdout, temp_dir};

/// `stdlib/apriori.srm` edited: `AvoidNearWall` loses a test, `UnstallTurn`
/// is gone, `ConsumeInGripper` is renamed, `Wander` is weaker, `Spin` is new.
const EDITED: &str = "USE Pioneer3AT
RULE Consume (strength = 0.95) IF Target_in_gripper = true THEN Action = ConsumeTarget
RULE AvoidNearWall (strength = 0.85)
IF EXIST (Range < 0.6 AND Identity = Obstacle) THEN Action = AvoidObstacle (Speed = 0, Turn_rate = 30)
RULE AvoidNearRobot (strength = 0.8)
IF EXIST (Bearing = [-30, 30] AND Range < 1 AND Identity = Robot) THEN Action = AvoidObstacle (Speed = 0.1, Turn_rate = 30)
RULE ApproachSeenTarget (strength = 0.75) IF EXIST (Identity = Target) THEN Action = ApproachTarget (Speed = 0.5)
RULE GoThroughDoorway (strength = 0.6)
IF EXIST (Range < 3 AND Bearing = [-60, 60] AND Identity = Opening) THEN Action = ApproachOpening (Speed = 0.6)
RULE TurnBeforeWall (strength = 0.5)
IF EXIST (Range < 1.2 AND Bearing = [-20, 20] AND Identity = Obstacle) THEN Action = TurnRight (Speed = 0.2, Turn_rate = 30)
RULE Wander (strength = 0.05) THEN Action = MoveStraight (Speed = 0.7)
RULE Spin (strength = 0.2) IF Stall = true THEN Action = TurnLeft (Speed = 0, Turn_rate = 30)
";

#[test]
fn the_report_names_each_change_rule_by_rule() {
    let o = srmc(
        &["diff", "stdlib/apriori.srm", "-", "--exit-code"],
        Some(EDITED),
    );
    assert_eq!(code(&o), 1, "they differ: {}", stderr(&o));
    assert_eq!(stderr(&o), "");
    insta::assert_snapshot!(stdout(&o));
}

#[test]
fn renames_and_strengths_in_the_same_order_decide_alike() {
    let apriori = std::fs::read_to_string(crate::util::root().join("stdlib/apriori.srm")).unwrap();
    let same = srmc(
        &[
            "diff",
            "stdlib/apriori.srm",
            "stdlib/apriori.srm",
            "--exit-code",
        ],
        None,
    );
    assert_eq!(code(&same), 0, "{}", stderr(&same));
    assert!(
        stdout(&same).contains("8 alike, 0 changed, 0 removed, 0 added\nThey choose among the same actions in every state.\n"),
        "{}",
        stdout(&same)
    );
    // Halved strengths keep the order; a renamed rule is the same rule.
    let mut halved = apriori.replace("RULE Wander", "RULE Roam");
    for s in ["0.95", "0.9", "0.85", "0.8", "0.75", "0.6", "0.5", "0.1"] {
        let half = s.parse::<f64>().unwrap() / 2.0;
        halved = halved.replace(
            &format!("(strength = {s})"),
            &format!("(strength = {half})"),
        );
    }
    let o = srmc(
        &["diff", "stdlib/apriori.srm", "-", "--exit-code"],
        Some(&halved),
    );
    let out = stdout(&o);
    assert_eq!(code(&o), 0, "{out}{}", stderr(&o));
    assert!(
        out.contains("8 alike (1 renamed, 8 of another strength)"),
        "{out}"
    );
    assert!(
        out.contains("They choose among the same actions in every state."),
        "{out}"
    );
    assert!(
        out.contains("  Wander -> Roam  strength 0.1 -> 0.05\n"),
        "{out}"
    );
    // `Wander` above `TurnBeforeWall`: the same rules in another order.
    let swapped = apriori.replace(
        "RULE Wander (strength = 0.1)",
        "RULE Wander (strength = 0.55)",
    );
    let o = srmc(
        &["diff", "stdlib/apriori.srm", "-", "--exit-code"],
        Some(&swapped),
    );
    assert_eq!(code(&o), 1, "{}", stdout(&o));
    assert!(
        stdout(&o).contains(
            "Every rule has an alike counterpart, but their strengths are in another order"
        ),
        "{}",
        stdout(&o)
    );
    // Without --exit-code a difference is no failure.
    let o = srmc(&["diff", "stdlib/apriori.srm", "-"], Some(&swapped));
    assert_eq!(code(&o), 0);
}

/// The episodes the simulated tests compare on: quick ones.
const QUICK: [&str; 4] = ["--setup", "6", "--seeds", "1"];

/// `EDITED` written to a file in a fresh folder for test `name`: the
/// folder and the file's path.
fn edited_in(name: &str) -> (std::path::PathBuf, String) {
    let dir = temp_dir(name);
    let file = dir.join("edited.srm");
    std::fs::write(&file, EDITED).unwrap();
    let file = file.to_str().unwrap().to_string();
    (dir, file)
}

/// `srmc diff stdlib/apriori.srm NEW` on the quick episodes with `threads`
/// threads.
fn simulated(new: &str, threads: &str) -> String {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_srmc"))
        .args([&["diff", "stdlib/apriori.srm", new][..], &QUICK].concat())
        .current_dir(crate::util::root())
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .unwrap();
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    stdout(&o)
}

/// The reward column of a file's row in an `assess` table.
fn reward_of(out: &str, file: &str) -> String {
    let row = out
        .lines()
        .find(|l| l.starts_with(&format!("{file} ")))
        .unwrap_or_else(|| panic!("no row of {file} in\n{out}"));
    row[file.len()..]
        .split_whitespace()
        .take(5)
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn the_simulated_comparison_runs_each_rulebase_as_assess_does() {
    let (dir, edited) = edited_in("diff-simulated");
    let edited = edited.as_str();
    let out = simulated(edited, "2");
    assert_eq!(
        out,
        simulated(edited, "1"),
        "the same whatever the thread count"
    );
    let o = srmc(
        &[&["assess", "stdlib/apriori.srm", edited][..], &QUICK].concat(),
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let assessed = stdout(&o);
    for file in ["stdlib/apriori.srm", edited] {
        assert_eq!(reward_of(&out, file), reward_of(&assessed, file), "{out}");
    }
    // Where `AvoidNearWall` has lost its bearing test, it fires at walls
    // beside the robot, where the a priori rules would do something else.
    let shares: Vec<&str> = out
        .lines()
        .filter(|l| l.starts_with("where the "))
        .collect();
    assert_eq!(shares.len(), 2, "{out}");
    assert!(
        shares[0].starts_with("where the old rules drive, the new would do otherwise in "),
        "{out}"
    );
    assert!(!shares[0].contains(" in 0 of "), "{out}");
    let beside = out
        .lines()
        .skip_while(|l| !l.starts_with("where the new"))
        .find(|l| l.contains("AvoidNearWall: AvoidObstacle (Speed = 0, Turn_rate = 30)"));
    assert!(beside.is_some(), "{out}");
    // The states where each listed pair first differed: `srmc explain`
    // finds there what the table says each rulebase fires.
    let states = dir.join("states");
    std::fs::create_dir_all(&states).unwrap();
    // An earlier comparison's state file goes; a file of the user's stays.
    std::fs::write(states.join("old-drives-99.toml"), "Stall = true\n").unwrap();
    std::fs::write(states.join("notes.txt"), "mine\n").unwrap();
    let at = ["--states", states.to_str().unwrap()];
    let o = srmc(
        &[&["diff", "stdlib/apriori.srm", edited][..], &QUICK, &at].concat(),
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stdout(&o).contains("first seen in"), "{}", stdout(&o));
    assert_eq!(
        std::fs::read_to_string(states.join("notes.txt")).unwrap(),
        "mine\n"
    );
    std::fs::remove_file(states.join("notes.txt")).unwrap();
    let mut written: Vec<String> = std::fs::read_dir(&states)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(
        !written.contains(&"old-drives-99.toml".to_string()),
        "{written:?}"
    );
    written.sort();
    assert!(
        written.len() >= 4 && written.contains(&"old-drives-1.toml".to_string()),
        "{written:?}"
    );
    let mut explained = 0;
    for name in &written {
        let path = states.join(name);
        let file = path.to_str().unwrap();
        assert!(stdout(&o).contains(file), "{file} is in the table");
        let text = std::fs::read_to_string(&path).unwrap();
        let said = text.lines().nth(1).unwrap();
        // "# the old rules fire A: ...; the new would fire B: ..."
        let fired = |after: &str| {
            said.split(after)
                .nth(1)
                .and_then(|r| r.split(':').next())
                .map(str::to_string)
        };
        let (driver, shadow) = if name.starts_with("old") {
            ("stdlib/apriori.srm", edited)
        } else {
            (edited, "stdlib/apriori.srm")
        };
        for (rules, after) in [(driver, " rules fire "), (shadow, " would fire ")] {
            let Some(rule) = fired(after).filter(|r| !r.starts_with("no rule")) else {
                continue;
            };
            let e = srmc(&["explain", rules, "--state", file], None);
            assert_eq!(code(&e), 0, "{}", stderr(&e));
            assert!(
                stdout(&e).contains(&format!("\nfires: {rule} (")),
                "{file}: {said}\n{}",
                stdout(&e)
            );
            explained += 1;
        }
    }
    assert!(explained >= 8, "{explained}");

    // A rulebase against itself never differs, and scores the same.
    let itself = simulated("stdlib/apriori.srm", "2");
    assert!(
        itself.contains("the new would do otherwise in 0 of "),
        "{itself}"
    );
    assert!(itself.contains(": +0.000 ("), "{itself}");
}

#[test]
fn the_json_report_says_what_the_text_says() {
    let o = srmc(
        &["diff", "stdlib/apriori.srm", "-", "--format", "json"],
        Some(EDITED),
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["old"]["rules"], 8);
    assert_eq!(v["decide_alike"], false);
    assert_eq!(v["alike"].as_array().unwrap().len(), 6);
    assert_eq!(v["alike"][0]["old"], "ConsumeInGripper");
    assert_eq!(v["alike"][0]["new"], "Consume");
    assert_eq!(
        v["changed"],
        serde_json::json!([{"old": "AvoidNearWall", "new": "AvoidNearWall"}])
    );
    assert_eq!(v["removed"], serde_json::json!(["UnstallTurn"]));
    assert_eq!(v["added"], serde_json::json!(["Spin"]));
    assert!(v.get("simulated").is_none());

    let (_, edited) = edited_in("diff-json");
    let args = [&["diff", "stdlib/apriori.srm", &edited][..], &QUICK].concat();
    let o = srmc(&[&args[..], &["--format", "json"]].concat(), None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let text = stdout(&srmc(&args, None));
    for (drives, says) in [
        ("old_drives", "where the old rules drive"),
        ("new_drives", "where the new rules drive"),
    ] {
        let d = &v["simulated"][drives];
        let (steps, same) = (
            d["robot_steps"].as_u64().unwrap(),
            d["same"].as_u64().unwrap(),
        );
        let line = format!("{says}, the ");
        let at = text.find(&line).unwrap();
        assert!(
            text[at..].contains(&format!(
                " otherwise in {} of {steps} robot-steps",
                steps - same
            )),
            "{text}"
        );
        let listed: u64 = d["differences"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x["robot_steps"].as_u64().unwrap())
            .sum();
        assert_eq!(listed, steps - same, "every difference is listed");
        assert_eq!(d["rewards"].as_array().unwrap().len(), 5);
    }
    assert_eq!(
        v["simulated"]["old_drives"]["differences"][0]["driver"],
        "UnstallTurn"
    );
}

#[test]
fn bad_input_is_refused_clearly() {
    let o = srmc(&["diff", "-", "-"], Some(""));
    assert_eq!(
        (code(&o), stderr(&o).as_str()),
        (2, "error: standard input (`-`) can be read only once\n")
    );
    let o = srmc(
        &["diff", "stdlib/apriori.srm", "-"],
        Some("RULE A (strength = 2) THEN Action = Fly\n"),
    );
    assert_eq!(code(&o), 1);
    let err = stderr(&o);
    assert!(err.contains("error: `<stdin>` has 2 errors"), "{err}");
    assert_eq!(stdout(&o), "", "nothing is compared");
    let own = "SENSOR Light : real [0, 1]\nACTION Beep\nRULE B (strength = 0.5) IF Light > 0.5 THEN Action = Beep\n";
    let o = srmc(&["diff", "stdlib/apriori.srm", "-"], Some(own));
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("are over different vocabularies"),
        "{}",
        stderr(&o)
    );
    // Rules of a vocabulary of their own compare, but cannot drive the
    // simulated robots.
    let dir = temp_dir("diff-own");
    let file = dir.join("own.srm");
    std::fs::write(&file, own).unwrap();
    let file = file.to_str().unwrap();
    let o = srmc(&["diff", file, "-", "--exit-code"], Some(own));
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let o = srmc(&["diff", file, "-", "--setup", "1"], Some(own));
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("[E805]"), "{}", stderr(&o));
    // Flags of the simulation need it.
    for flag in [&["--seeds", "3"][..], &["--noise"], &["--states", "here"]] {
        let args = [
            &["diff", "stdlib/apriori.srm", "stdlib/apriori.srm"][..],
            flag,
        ]
        .concat();
        let o = srmc(&args, None);
        assert_eq!(code(&o), 2, "{flag:?} needs --setup");
        assert!(stderr(&o).contains("--setup"), "{}", stderr(&o));
    }
}

/// `--mix` with `--setup`: both rulebases drive beside the same robots on
/// other rules, whose decisions are not compared; without `--setup` it is
/// refused, as nothing is simulated.
#[test]
fn rulebases_are_compared_beside_robots_on_other_rules() {
    let steps = |o: &std::process::Output| -> u64 {
        let text = stdout(o);
        let line = (text.lines())
            .find(|l| l.starts_with("where the old rules drive"))
            .unwrap_or_else(|| panic!("{text}"));
        let of = line.split(" of ").nth(1).unwrap();
        of.split_whitespace().next().unwrap().parse().unwrap()
    };
    let pair = ["diff", "stdlib/apriori.srm", "examples/random_rulebase.srm"];
    let on = ["--setup", "6", "--seeds", "1"];
    let alone = srmc(&[&pair[..], &on].concat(), None);
    let mixed = srmc(
        &[&pair[..], &on, &["--mix", "stdlib/apriori.srm:2"]].concat(),
        None,
    );
    assert!(
        stdout(&mixed).contains("On setup 6, 2 robots of each team running stdlib/apriori.srm, "),
        "{}",
        stdout(&mixed)
    );
    assert!(
        steps(&mixed) < steps(&alone),
        "only the 3 robots of each team on the rules compared"
    );
    let no_setup = srmc(
        &[&pair[..], &["--mix", "stdlib/apriori.srm:2"]].concat(),
        None,
    );
    assert_eq!(code(&no_setup), 2);
    assert!(
        stderr(&no_setup).contains("--mix needs --setup"),
        "{}",
        stderr(&no_setup)
    );
}
