//! Snapshots of the task dump for the paper's domain and problems and for a
//! few IPC files of each track: the typed model as later stages see it.

use cindy::diag::render;
use cindy::source::Sources;
use std::path::Path;

fn dump(domain: &Path, problem: &Path) -> String {
    let dt = std::fs::read_to_string(domain).unwrap();
    let pt = std::fs::read_to_string(problem).unwrap();
    let mut sources = Sources::new();
    let did = sources.add(domain.display().to_string(), dt.clone());
    let pid = sources.add(problem.display().to_string(), pt.clone());
    let (task, diagnostics) = cindy::pddl::load(&dt, did, &pt, pid);
    match task {
        Some(task) => task.to_string(),
        None => panic!("{}", render(&diagnostics, &sources, false)),
    }
}

fn usar(problem: &str) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/usar");
    dump(
        &root.join("domain.pddl"),
        &root.join("problems").join(problem),
    )
}

#[test]
fn usar_s1_current_room() {
    insta::assert_snapshot!(usar("s1.pddl"));
}

#[test]
fn usar_s2_endroom() {
    insta::assert_snapshot!(usar("s2.pddl"));
}

#[test]
fn usar_s3_every_room() {
    insta::assert_snapshot!(usar("s3.pddl"));
}

#[test]
fn usar_s3_deadline() {
    insta::assert_snapshot!(usar("s3-deadline.pddl"));
}

#[test]
fn usar_s4_existential() {
    insta::assert_snapshot!(usar("s4.pddl"));
}

/// The AST as the parser reads it, printed back as normalised PDDL.
#[test]
fn usar_s3_ast_print() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/usar/problems/s3-deadline.pddl");
    let text = std::fs::read_to_string(root).unwrap();
    let (file, diagnostics) =
        cindy::syntax::pddl::parse(&text, cindy::source::SourceId(0), &Default::default());
    assert!(diagnostics.is_empty());
    insta::assert_snapshot!(file.unwrap().to_string());
}
