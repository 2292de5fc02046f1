//! `cindy plan` on USAR problems with `:open` blocks: runtime objects are
//! created, the plan relies on them optimistically, and the output says
//! where execution stops to sense.

use std::process::Command;

#[test]
fn plan_understands_open_blocks() {
    for problem in ["s1", "s2", "s3", "s3-deadline", "s4"] {
        let out = Command::new(env!("CARGO_BIN_EXE_cindy"))
            .args([
                "plan",
                "domains/usar/domain.pddl",
                &format!("domains/usar/problems/{problem}.pddl"),
            ])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout).into_owned();
        assert!(
            out.status.success(),
            "{problem}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            text.contains("runtime object medkit!1"),
            "{problem}\n{text}"
        );
        assert!(
            text.contains("; execute up to and including")
                && text.contains("(lookfor cindy medkit!"),
            "{problem}\n{text}"
        );
        insta::assert_snapshot!(format!("plan_{problem}"), text);
    }
}
