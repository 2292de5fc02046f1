//! Maps and scenarios: diagnostics from `sim::model::load_map` (the parser,
//! the topology and the model checks) and `agent::scenario::parse_scenario`;
//! a map's locations and entities as symbols, a scenario's turns as its
//! outline.

use super::symbols::{FileSymbols, ItemInfo, Kind, Occurrence, Outline, Role, Symbol};
use crate::diag::Diagnostic;
use crate::sim::map::{FaultDecl, MapFile, Name, parse_map};
use crate::source::SourceId;
use lsp_types::SymbolKind;

/// A map's diagnostics and symbols.
pub fn analyse_map(text: &str, source: SourceId) -> (Vec<Diagnostic>, FileSymbols) {
    let (_, diagnostics) = crate::sim::model::load_map(text, source);
    let (map, _) = parse_map(text, source);
    (diagnostics, index(&map))
}

/// A scenario's diagnostics and outline.
pub fn analyse_scenario(text: &str, source: SourceId) -> (Vec<Diagnostic>, FileSymbols) {
    let (scenario, diagnostics) = crate::agent::scenario::parse_scenario(text, source);
    let mut symbols = FileSymbols::default();
    for turn in scenario.iter().flat_map(|s| &s.turns) {
        let mut said: String = turn.text.chars().take(50).collect();
        if turn.text.chars().count() > 50 {
            said.push('…');
        }
        symbols.outline.push(Outline {
            name: format!("{}: {said}", turn.speaker),
            detail: None,
            kind: SymbolKind::EVENT,
            range: turn.span.range(),
            selection: turn.span.range(),
            children: Vec::new(),
        });
    }
    (diagnostics, symbols)
}

fn index(map: &MapFile) -> FileSymbols {
    let mut symbols = FileSymbols::default();
    let push = |symbols: &mut FileSymbols, name: &Name, kind: Kind, role: Role, item: usize| {
        symbols.occurrences.push(Occurrence {
            range: name.span.range(),
            symbol: Symbol::new(kind, name.text.clone()),
            role,
            item,
        });
    };
    for location in &map.locations {
        let item = symbols.items.len();
        let what = if location.kind.is_some() {
            "room"
        } else {
            "hallway"
        };
        symbols.items.push(ItemInfo {
            label: format!("{what} `{}`", location.name.text),
            range: location.span.range(),
        });
        push(
            &mut symbols,
            &location.name,
            Kind::Location,
            Role::Defines,
            item,
        );
        symbols.outline.push(Outline {
            name: location.name.text.clone(),
            detail: Some(format!("{what} drawn with `{}`", location.cell.ch)),
            kind: SymbolKind::STRUCT,
            range: location.span.range(),
            selection: location.name.span.range(),
            children: Vec::new(),
        });
    }
    let agents = map
        .robots
        .iter()
        .map(|a| ("robot", a))
        .chain(map.humans.iter().map(|a| ("human", a)));
    for (what, agent) in agents {
        let item = symbols.items.len();
        symbols.items.push(ItemInfo {
            label: format!("{what} `{}`", agent.name.text),
            range: agent.span.range(),
        });
        push(&mut symbols, &agent.name, Kind::Entity, Role::Defines, item);
        push(
            &mut symbols,
            &agent.location,
            Kind::Location,
            Role::Uses,
            item,
        );
        symbols.outline.push(Outline {
            name: agent.name.text.clone(),
            detail: Some(format!("{what} at {}", agent.location.text)),
            kind: SymbolKind::OBJECT,
            range: agent.span.range(),
            selection: agent.name.span.range(),
            children: Vec::new(),
        });
    }
    for decl in &map.items {
        let item = symbols.items.len();
        symbols.items.push(ItemInfo {
            label: format!("item `{}`", decl.name.text),
            range: decl.span.range(),
        });
        push(&mut symbols, &decl.name, Kind::Entity, Role::Defines, item);
        push(
            &mut symbols,
            &decl.location,
            Kind::Location,
            Role::Uses,
            item,
        );
        symbols.outline.push(Outline {
            name: decl.name.text.clone(),
            detail: Some(format!("{} at {}", decl.type_name.text, decl.location.text)),
            kind: SymbolKind::OBJECT,
            range: decl.span.range(),
            selection: decl.name.span.range(),
            children: Vec::new(),
        });
    }
    let item = symbols.items.len();
    symbols.items.push(ItemInfo {
        label: "a fault".into(),
        range: 0..0,
    });
    for fault in &map.faults {
        let names: Vec<(&Name, Kind)> = match fault {
            FaultDecl::Block { a, b, .. } => vec![(a, Kind::Location), (b, Kind::Location)],
            FaultDecl::Absent { item, .. } => vec![(item, Kind::Entity)],
            FaultDecl::Relocate { item, to, .. } => {
                vec![(item, Kind::Entity), (to, Kind::Location)]
            }
            FaultDecl::MoveHuman { human, to, .. } => {
                vec![(human, Kind::Entity), (to, Kind::Location)]
            }
            FaultDecl::Fail { .. } => Vec::new(),
        };
        for (name, kind) in names {
            push(&mut symbols, name, kind, Role::Uses, item);
        }
    }
    symbols.finish()
}
