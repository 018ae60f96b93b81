//! `srmc vocab`: the standard vocabulary as declared, with the comments of
//! its declarations (a section's heading is no declaration's); a declared
//! vocabulary through the rule file that uses it; `--format json` as the
//! checker has it.

use crate::util::{code, srmc, stderr, stdout, temp_dir};

#[test]
fn the_standard_vocabulary_is_listed_as_declared() {
    let o = srmc(&["vocab"], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.starts_with("vocabulary Pioneer3AT: 3 sensors, 4 track attributes, 7 actions\n"),
        "{text}"
    );
    for line in [
        "  Stall              bool         the last motion was blocked by a collision\n",
        "  Range        real [0, 4] m                            distance to the object\n",
        "  Identity     enum {Robot, Target, Obstacle, Opening}\n",
        "  ApproachTarget   (Speed : real [0, 0.7] m/s) NEEDS EXIST (Identity = Target)   steer to",
    ] {
        assert!(text.contains(line), "{line}\n{text}");
    }
    assert!(!text.contains("----"), "a heading is no comment:\n{text}");

    let o = srmc(&["vocab", "--format", "json"], None);
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let vocab = srm_compiler::check::standard_vocabulary();
    assert_eq!(json["hash"], format!("{:016x}", vocab.hash()));
    let range = &json["track_attributes"][0];
    assert_eq!(
        (&range["name"], &range["type"], &range["unit"]),
        (&"Range".into(), &"real".into(), &"m".into())
    );
    assert_eq!(range["range"], serde_json::json!([0.0, 4.0]));
    let identity = &json["track_attributes"][3];
    assert_eq!(
        identity["values"],
        serde_json::json!(["Robot", "Target", "Obstacle", "Opening"])
    );
    assert_eq!(
        json["sensors"][0]["values"],
        serde_json::json!(["false", "true"])
    );
    let approach = &json["actions"][2];
    assert_eq!(approach["needs"], "Identity = Target");
    assert_eq!(approach["params"][0]["name"], "Speed");
    assert_eq!(
        json["actions"].as_array().unwrap().len(),
        vocab.actions.len()
    );
}

#[test]
fn a_files_vocabulary_is_the_one_it_uses() {
    let dir = temp_dir("vocab-used");
    std::fs::write(
        dir.join("arm.srm"),
        "PLATFORM Arm\n// the gripper holds something\nSENSOR Holding : bool\nACTION Grab // close the gripper\n",
    )
    .unwrap();
    let rules = dir.join("rules.srm");
    std::fs::write(
        &rules,
        "USE \"arm.srm\"\nRULE G (strength = 0.5) IF Holding = false THEN Action = Grab\n",
    )
    .unwrap();
    let o = srmc(&["vocab", rules.to_str().unwrap()], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.starts_with("vocabulary Arm: 1 sensor, 0 track attributes, 1 action\n"),
        "{text}"
    );
    assert!(
        text.contains("  Holding  bool  the gripper holds something\n"),
        "{text}"
    );
    assert!(text.contains("  Grab  close the gripper\n"), "{text}");
    assert!(
        text.contains("one per detected object:\n  (none)\n"),
        "{text}"
    );
    // A file that cannot be read is an I/O error.
    let o = srmc(&["vocab", dir.join("missing.srm").to_str().unwrap()], None);
    assert_eq!(code(&o), 2);
}
