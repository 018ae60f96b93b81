//! A compiled program as a C header, for a controller without files (a
//! microcontroller's firmware): its bytes as a `static const uint8_t` array,
//! which `srm_robot_load` takes (`srmc build rules.srm -o rules.h`).

use std::fmt::Write as _;

/// Bytes per line of the array.
const PER_LINE: usize = 12;

/// The C name of the array in a header named `stem` (`apriori.h`:
/// `apriori_srmb`, as `xxd -i apriori.srmb` names it): every character that
/// cannot be in a C name becomes `_`, and a name that would start with a
/// digit starts with `rules_`.
pub fn array_name(stem: &str) -> String {
    let name: String = stem
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    match name.starts_with(|c: char| c.is_ascii_digit()) {
        true => format!("rules_{name}_srmb"),
        false => format!("{name}_srmb"),
    }
}

/// The header of array `name` holding `bytes`: a comment saying what it
/// holds (`about`, one line) and how to load it, an include guard, the
/// array.
pub fn c_header(name: &str, about: &str, bytes: &[u8]) -> String {
    let guard = format!("SRM_{}_H", name.to_ascii_uppercase());
    // Nothing in `about` may end the comment early.
    let about = about.replace("*/", "* /");
    let mut out = String::new();
    writeln!(
        out,
        "/*\n * {about}\n * The bytes of its `.srmb` file, for a controller without files:\n *\n\
         \x20*     srm_robot_load({name}, sizeof {name}, seed, error, sizeof error)\n *\n\
         \x20* Written by `srmc build`; build it again when the rules change.\n */\n\
         #ifndef {guard}\n#define {guard}\n\n#include <stdint.h>\n\n\
         static const uint8_t {name}[{}] = {{",
        bytes.len()
    )
    .unwrap();
    for line in bytes.chunks(PER_LINE) {
        out.push_str("   ");
        for b in line {
            write!(out, " 0x{b:02x},").unwrap();
        }
        out.push('\n');
    }
    writeln!(out, "}};\n\n#endif /* {guard} */").unwrap();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_c_names() {
        assert_eq!(array_name("apriori"), "apriori_srmb");
        assert_eq!(array_name("my-rules.v2"), "my_rules_v2_srmb");
        assert_eq!(array_name("2025 run"), "rules_2025_run_srmb");
        assert_eq!(array_name("règles"), "r_gles_srmb");
        assert_eq!(array_name(""), "_srmb");
    }

    #[test]
    fn the_header_holds_every_byte_in_order() {
        let bytes: Vec<u8> = (0..=255).chain(0..3).collect();
        let header = c_header("a_srmb", "`a.srm`: 1 rule */ still a comment", &bytes);
        assert!(header.contains(" * `a.srm`: 1 rule * / still a comment\n"));
        assert!(header.contains("static const uint8_t a_srmb[259] = {\n    0x00, 0x01,"));
        assert!(header.ends_with("};\n\n#endif /* SRM_A_SRMB_H */\n"));
        let body = &header[header.find('{').unwrap() + 1..header.rfind('}').unwrap()];
        let read: Vec<u8> = body
            .split(',')
            .map(str::trim)
            .filter(|b| !b.is_empty())
            .map(|b| u8::from_str_radix(b.strip_prefix("0x").unwrap(), 16).unwrap())
            .collect();
        assert_eq!(read, bytes);
        assert_eq!(
            header.matches("*/").count(),
            2,
            "the comment and the guard's"
        );
    }
}
