//! The USAR domain for the open-world planner, as a scenario's `domain`
//! line loads it; shared by the tests and `benches/owq_replan` (which
//! includes this file).

/// The USAR domain (`domains/usar/domain.pddl`) lowered for the open-world
/// planner, as a scenario's `domain` line loads it.
pub fn usar_domain() -> Result<cindy::owq::Domain, Vec<cindy::diag::Diagnostic>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/usar/domain.pddl");
    let text = std::fs::read_to_string(path).expect("domains/usar/domain.pddl");
    let mut sources = cindy::source::Sources::new();
    let id = sources.add("domains/usar/domain.pddl", text.clone());
    let (task, diagnostics) = cindy::pddl::load_domain(&text, id);
    match task {
        Some(task) => cindy::owq::from_task(&task).map(|(d, _)| d),
        None => Err(diagnostics.into_iter().filter(|d| d.is_error()).collect()),
    }
}
