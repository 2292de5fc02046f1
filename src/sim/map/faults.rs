//! Fault lines: `fault …` in a map, or a side file of them.

use super::words::{LineResult, Words};
use super::{FaultDecl, Number, codes, parse_map};
use crate::diag::Diagnostic;
use crate::source::SourceId;

/// Parses the words after `fault` (also used for a side file of faults).
pub(super) fn parse_fault(w: &mut Words<'_>) -> LineResult<FaultDecl> {
    let forms = "block A B from T | absent ITEM [at T] | relocate ITEM to LOC [at T] | move HUMAN to LOC at T | fail ACTION with P";
    let Some(kind) = w.peek().cloned() else {
        return Err(w.missing("a kind of fault", &format!("fault {forms}")));
    };
    w.next += 1;
    let fault = match kind.text {
        "block" => {
            let form = "fault block A B from T";
            let a = w.name("a location", form)?;
            let b = w.name("a location", form)?;
            w.keyword("from", form)?;
            let from = w.number("a time in seconds", form)?;
            w.finish(form)?;
            FaultDecl::Block { a, b, from }
        }
        "absent" => {
            let form = "fault absent ITEM [at T]";
            let item = w.name("an item", form)?;
            let at = optional_time(w, form)?;
            FaultDecl::Absent { item, at }
        }
        "relocate" => {
            let form = "fault relocate ITEM to LOCATION [at T]";
            let item = w.name("an item", form)?;
            w.keyword("to", form)?;
            let to = w.name("a location", form)?;
            let at = optional_time(w, form)?;
            FaultDecl::Relocate { item, to, at }
        }
        "move" => {
            let form = "fault move HUMAN to LOCATION at T";
            let human = w.name("a human", form)?;
            w.keyword("to", form)?;
            let to = w.name("a location", form)?;
            w.keyword("at", form)?;
            let at = w.number("a time in seconds", form)?;
            w.finish(form)?;
            FaultDecl::MoveHuman { human, to, at }
        }
        "fail" => {
            let form = "fault fail ACTION with P";
            let action = w.name("an action", form)?;
            w.keyword("with", form)?;
            let probability = w.number("a probability", form)?;
            if probability.value > 1.0 {
                return Err(Box::new(
                    Diagnostic::error(codes::BAD_NUMBER, "a probability cannot exceed 1")
                        .with_primary(probability.span, "above 1")
                        .with_help("write a probability between 0 and 1, e.g. `0.25`"),
                ));
            }
            w.finish(form)?;
            FaultDecl::Fail {
                action,
                probability,
            }
        }
        other => {
            return Err(Box::new(
                Diagnostic::error(codes::BAD_DECLARATION, format!("unknown fault `{other}`"))
                    .with_primary(kind.span, "not a kind of fault")
                    .with_help(format!("a fault is one of: {forms}")),
            ));
        }
    };
    Ok(fault)
}

fn optional_time(w: &mut Words<'_>, form: &str) -> LineResult<Option<Number>> {
    let at = if w.optional_keyword("at") {
        Some(w.number("a time in seconds", form)?)
    } else {
        None
    };
    w.finish(form)?;
    Ok(at)
}

/// Parses a side file of faults: `fault …` lines and comments only.
pub fn parse_faults(text: &str, source: SourceId) -> (Vec<FaultDecl>, Vec<Diagnostic>) {
    let (map, mut diagnostics) = parse_map(text, source);
    diagnostics.retain(|d| d.code != codes::BAD_GRID || map.grid_span.is_some());
    let stray = map.grid_span.into_iter().chain(
        map.locations
            .iter()
            .map(|l| l.span)
            .chain(map.doors.iter().map(|d| d.span))
            .chain(map.robots.iter().chain(&map.humans).map(|a| a.span))
            .chain(map.items.iter().map(|i| i.span))
            .chain(map.objects.iter().map(|o| o.span))
            .chain(map.facts.iter().map(|f| f.span))
            .chain(map.domain.iter().map(|d| d.span)),
    );
    for span in stray {
        diagnostics.push(
            Diagnostic::error(
                codes::BAD_DECLARATION,
                "a faults file holds only `fault` lines",
            )
            .with_primary(span, "not a fault")
            .with_help("move this declaration into the map"),
        );
    }
    crate::diag::sort(&mut diagnostics);
    (map.faults, diagnostics)
}
