//! `cindy dialogue` end to end: the replies to S1, the JSON trace, and
//! clear errors for a missing KB or file.
use crate::common::cindy;

#[test]
fn replies_to_s1() {
    let (code, stdout, stderr) = cindy(&[
        "dialogue",
        "--kb",
        "kb",
        "tests/fixtures/dialogue/s1_evaluation.dlg",
    ]);
    assert_eq!(code, 0, "{stderr}");
    insta::assert_snapshot!(stdout, @r"
    R: Okay. Understood. The commander really needs a medkit. Should I get one for him?
    R: Okay. I will get one for him. What does it look like?
    R: Okay.
    ");
}

#[test]
fn json_trace_of_s5() {
    let (code, stdout, stderr) = cindy(&[
        "dialogue",
        "--kb",
        "kb",
        "--format",
        "json",
        "tests/fixtures/dialogue/s5_break.dlg",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let value: serde_json::Value = serde_json::from_str(&stdout).expect("valid JSON");
    insta::assert_json_snapshot!(value);
}

#[test]
fn missing_kb_and_file_are_usage_errors() {
    let (code, _, stderr) = cindy(&["dialogue", "--kb", "no/such/kb", "x.dlg"]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("no knowledge base at no/such/kb"),
        "{stderr}"
    );
    let (code, _, stderr) = cindy(&["dialogue", "--kb", "kb", "no/such/file.dlg"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("cannot read no/such/file.dlg"), "{stderr}");
}
