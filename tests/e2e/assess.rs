//! `srmc assess`: counts beyond their bounds and unknown setups are refused
//! as usage errors, before any work.

use crate::util::{code, srmc, stderr};

#[test]
fn assess_refuses_seed_counts_beyond_its_bound() {
    // Beyond u32, beyond usize's capacity, zero: clap's usage error, no
    // panic or abort.
    for seeds in ["18446744073709551615", "4294967296", "10001", "0"] {
        let o = srmc(&["assess", "stdlib/apriori.srm", "--seeds", seeds], None);
        let err = stderr(&o);
        assert_eq!(code(&o), 2, "--seeds {seeds}: {err}");
        assert!(
            err.contains("--seeds") && err.contains("1..=10000"),
            "--seeds {seeds}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn assess_lists_the_setups_in_order() {
    let o = srmc(&["assess", "stdlib/apriori.srm", "--setup", "7"], None);
    assert_eq!(code(&o), 2);
    assert_eq!(
        stderr(&o),
        "error: no setup `7`; choose one of \
         1, 2, 3, 3-15, 3-20, 3-25, 3-30, 3-35, 4a, 4b, 4c, 5a, 5b, 5c, 6\n"
    );
}
