//! The requests: definition, references, hover, completion, document
//! symbols, formatting and code actions, plus the diagnostics of a file or a
//! KB. Each works on a [`View`]: the files of the unit a document belongs to
//! (its KB, its domain and problems, or itself) with their symbols.

use super::position::{LineIndex, path_to_uri};
use super::symbols::{FileSymbols, Kind, Occurrence, Outline, Role, Symbol};
use super::{Language, Server, convert};
use crate::diag::Diagnostic;
use crate::source::Sources;
use lsp_server::Request;
use lsp_types::request::{self as req, Request as _};
use lsp_types::*;
use std::cell::OnceCell;
use std::path::{Path, PathBuf};

/// Why a request has no answer.
pub enum Failure {
    /// The server does not know the method.
    UnknownMethod,
    /// The parameters do not parse.
    BadParams(String),
}

/// Most completion items returned at once (the list says it is incomplete).
const MAX_COMPLETIONS: usize = 500;
/// Most places a hover lists per role.
const MAX_LISTED: usize = 8;

/// What the server can do.
pub fn capabilities() -> ServerCapabilities {
    ServerCapabilities {
        text_document_sync: Some(TextDocumentSyncCapability::Options(
            TextDocumentSyncOptions {
                open_close: Some(true),
                change: Some(TextDocumentSyncKind::INCREMENTAL),
                ..Default::default()
            },
        )),
        position_encoding: Some(PositionEncodingKind::UTF16),
        definition_provider: Some(OneOf::Left(true)),
        references_provider: Some(OneOf::Left(true)),
        hover_provider: Some(HoverProviderCapability::Simple(true)),
        completion_provider: Some(CompletionOptions::default()),
        document_symbol_provider: Some(OneOf::Left(true)),
        document_formatting_provider: Some(OneOf::Left(true)),
        code_action_provider: Some(CodeActionProviderCapability::Simple(true)),
        ..Default::default()
    }
}

fn params<P: serde::de::DeserializeOwned>(request: &Request) -> Result<P, Failure> {
    serde_json::from_value(request.params.clone()).map_err(|e| Failure::BadParams(e.to_string()))
}

fn json<T: serde::Serialize>(value: T) -> serde_json::Value {
    serde_json::to_value(value).unwrap_or(serde_json::Value::Null)
}

/// Answers one request.
pub fn dispatch(server: &mut Server, request: &Request) -> Result<serde_json::Value, Failure> {
    Ok(match request.method.as_str() {
        req::GotoDefinition::METHOD => {
            let p: GotoDefinitionParams = params(request)?;
            json(definition(server, &p.text_document_position_params))
        }
        req::References::METHOD => {
            let p: ReferenceParams = params(request)?;
            json(references(
                server,
                &p.text_document_position,
                p.context.include_declaration,
            ))
        }
        req::HoverRequest::METHOD => {
            let p: HoverParams = params(request)?;
            json(hover(server, &p.text_document_position_params))
        }
        req::Completion::METHOD => {
            let p: CompletionParams = params(request)?;
            json(completion(server, &p.text_document_position))
        }
        req::DocumentSymbolRequest::METHOD => {
            let p: DocumentSymbolParams = params(request)?;
            json(document_symbols(server, &p.text_document.uri))
        }
        req::Formatting::METHOD => {
            let p: DocumentFormattingParams = params(request)?;
            json(formatting(server, &p.text_document.uri))
        }
        req::CodeActionRequest::METHOD => {
            let p: CodeActionParams = params(request)?;
            json(code_actions(server, &p.text_document.uri, p.range))
        }
        _ => return Err(Failure::UnknownMethod),
    })
}

/// One file of a view.
struct FileRef<'a> {
    path: &'a Path,
    text: &'a str,
    symbols: &'a FileSymbols,
    lines: OnceCell<LineIndex>,
}

impl FileRef<'_> {
    fn lines(&self) -> &LineIndex {
        self.lines.get_or_init(|| LineIndex::new(self.text))
    }

    fn location(&self, range: &std::ops::Range<usize>) -> Location {
        Location {
            uri: path_to_uri(self.path),
            range: self.lines().range(self.text, range.start, range.end),
        }
    }
}

/// The files of the unit a document belongs to; `files[0]` is the document.
struct View<'a> {
    files: Vec<FileRef<'a>>,
    language: Language,
}

fn file_ref<'a>(path: &'a Path, text: &'a str, symbols: &'a FileSymbols) -> FileRef<'a> {
    FileRef {
        path,
        text,
        symbols,
        lines: OnceCell::new(),
    }
}

/// A map or scenario document's own analysis.
type Single = (String, FileSymbols);

/// The view of the document at `path`; `single` holds a map's or
/// scenario's symbols while the view lives.
fn view<'a>(
    server: &'a mut Server,
    path: &'a Path,
    single: &'a mut Option<Single>,
) -> Option<View<'a>> {
    let language = Language::of(path)?;
    match language {
        Language::Kb => {
            let state = server.kb_state(path);
            let current = state.file(path)?;
            let order =
                std::iter::once(current).chain((0..state.kb.files.len()).filter(|&i| i != current));
            let files = order
                .map(|i| file_ref(&state.kb.files[i].path, state.text(i), &state.symbols[i]))
                .collect();
            Some(View { files, language })
        }
        Language::Pddl => {
            let unit = server.pddl_unit(path)?;
            let files = unit
                .files
                .iter()
                .map(|f| file_ref(&f.path, &unit.sources.get(f.source).text, &f.symbols))
                .collect();
            Some(View { files, language })
        }
        Language::Map | Language::Scenario => {
            let text = server.documents.get(path)?.text.clone();
            let mut sources = Sources::new();
            let id = sources.add(path.display().to_string(), text.clone());
            let symbols = match language {
                Language::Map => super::map::analyse_map(&text, id).1,
                _ => super::map::analyse_scenario(&text, id).1,
            };
            let single = single.insert((text, symbols));
            Some(View {
                files: vec![file_ref(path, &single.0, &single.1)],
                language,
            })
        }
    }
}

fn path_of(uri: &Uri) -> Option<PathBuf> {
    super::position::uri_to_path(uri)
}

/// The byte offset of `position` in the document.
fn offset(view: &View, position: Position) -> usize {
    let file = &view.files[0];
    file.lines().offset(file.text, position)
}

fn definition(
    server: &mut Server,
    at: &TextDocumentPositionParams,
) -> Option<GotoDefinitionResponse> {
    let path = path_of(&at.text_document.uri)?;
    let mut single = None;
    let view = view(server, &path, &mut single)?;
    let offset = offset(&view, at.position);
    if let Some(target) = view.files[0].symbols.link_at(offset) {
        let uri = path_to_uri(target);
        return Some(GotoDefinitionResponse::Scalar(Location {
            uri,
            range: Range::default(),
        }));
    }
    let symbol = view.files[0].symbols.at(offset)?.symbol.clone();
    let locations: Vec<Location> = occurrences(&view, &symbol)
        .filter(|(_, o)| o.role == Role::Defines)
        .map(|(f, o)| f.location(&o.range))
        .collect();
    (!locations.is_empty()).then_some(GotoDefinitionResponse::Array(locations))
}

fn occurrences<'v>(
    view: &'v View,
    symbol: &'v Symbol,
) -> impl Iterator<Item = (&'v FileRef<'v>, &'v Occurrence)> + 'v {
    view.files
        .iter()
        .flat_map(move |f| f.symbols.of(symbol).map(move |o| (f, o)))
}

fn references(
    server: &mut Server,
    at: &TextDocumentPositionParams,
    declarations: bool,
) -> Option<Vec<Location>> {
    let path = path_of(&at.text_document.uri)?;
    let mut single = None;
    let view = view(server, &path, &mut single)?;
    let symbol = view.files[0]
        .symbols
        .at(offset(&view, at.position))?
        .symbol
        .clone();
    Some(
        occurrences(&view, &symbol)
            .filter(|(_, o)| declarations || o.role != Role::Defines)
            .map(|(f, o)| f.location(&o.range))
            .collect(),
    )
}

fn hover(server: &mut Server, at: &TextDocumentPositionParams) -> Option<Hover> {
    let path = path_of(&at.text_document.uri)?;
    let (uses, symbol, range, language) = {
        let mut single = None;
        let view = view(server, &path, &mut single)?;
        let occurrence = view.files[0]
            .symbols
            .at(offset(&view, at.position))?
            .clone();
        let file = &view.files[0];
        let range = file
            .lines()
            .range(file.text, occurrence.range.start, occurrence.range.end);
        (
            uses_text(&view, &occurrence.symbol),
            occurrence.symbol,
            range,
            view.language,
        )
    };
    let markdown = match (language, symbol.kind) {
        (Language::Kb, Kind::Rule) => rule_text(server, &path, at)?,
        (Language::Pddl, _) => match server
            .pddl_unit(&path)
            .and_then(|unit| super::pddl::describe(unit, &symbol))
        {
            Some(described) => format!("{described}\n\n{uses}"),
            None => uses,
        },
        _ => uses,
    };
    Some(Hover {
        contents: HoverContents::Markup(MarkupContent {
            kind: MarkupKind::Markdown,
            value: markdown,
        }),
        range: Some(range),
    })
}

/// `file:line` of a byte offset.
fn place(file: &FileRef, offset: usize) -> String {
    let line = file.lines().position(file.text, offset).line + 1;
    let name = file
        .path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().to_string());
    format!("{name}:{line}")
}

/// What produces, uses and mentions a symbol, by item.
fn uses_text(view: &View, symbol: &Symbol) -> String {
    let mut out = format!("{} `{}`", symbol.kind.noun(), symbol.shown());
    if let Some(arity) = symbol.arity {
        out.push_str(&format!(
            " — {arity} argument{}",
            if arity == 1 { "" } else { "s" }
        ));
    }
    let sections = [
        (
            Role::Defines,
            if symbol.kind == Kind::Predicate {
                "produced by"
            } else {
                "defined by"
            },
        ),
        (Role::Uses, "used by"),
        (Role::Mentions, "mentioned in"),
    ];
    // One pass over the unit's occurrences; a large KB has hundreds of
    // thousands.
    let found: Vec<(&FileRef, &Occurrence)> = occurrences(view, symbol).collect();
    for (role, heading) in sections {
        let mut listed = Vec::new();
        let mut total = 0usize;
        for &(file, occurrence) in found.iter().filter(|(_, o)| o.role == role) {
            total += 1;
            if listed.len() < MAX_LISTED
                && let Some(item) = file.symbols.items.get(occurrence.item)
            {
                listed.push(format!(
                    "- {} ({})",
                    item.label,
                    place(file, occurrence.range.start)
                ));
            }
        }
        listed.dedup();
        if total > 0 {
            out.push_str(&format!("\n\n{heading} ({total}):\n{}", listed.join("\n")));
            if total > listed.len() {
                out.push_str("\n- …");
            }
        }
    }
    if symbol.kind == Kind::Predicate && !found.iter().any(|(_, o)| o.role == Role::Defines) {
        out.push_str("\n\nnothing produces it");
    }
    out
}

/// A KB rule's hover: its confidence, what it concludes and its stratum.
fn rule_text(server: &mut Server, path: &Path, at: &TextDocumentPositionParams) -> Option<String> {
    use crate::syntax::kb::ast::Item;
    let state = server.kb_state(path);
    let i = state.file(path)?;
    let text = state.text(i);
    let offset = LineIndex::new(text).offset(text, at.position);
    let name = state.symbols[i].at(offset)?.symbol.name.clone();
    let item = state.kb.files[i].ast.items.iter().find(|item| match item {
        Item::Rule(r) => r.name.as_ref().is_some_and(|n| {
            n.name == name
                && n.span
                    .range()
                    .contains(&offset.min((n.span.end as usize).saturating_sub(1)))
        }),
        Item::Pragmatic(r) => r.name.as_ref().is_some_and(|n| {
            n.name == name
                && n.span
                    .range()
                    .contains(&offset.min((n.span.end as usize).saturating_sub(1)))
        }),
        _ => false,
    })?;
    match item {
        Item::Rule(rule) => {
            let confidence = rule
                .confidence
                .map_or_else(|| "1 (default)".to_string(), |c| c.to_string());
            let heads: Vec<String> = rule
                .head
                .iter()
                .map(|h| format!("`{}/{}`", h.predicate.name, h.args.len()))
                .collect();
            let span = rule.span;
            let mut out = format!(
                "belief rule `{name}`\n\nconfidence: {confidence}\n\n{} condition(s); concludes {}",
                rule.body.len(),
                heads.join(", ")
            );
            match state.stratum(span) {
                Some(stratum) => out.push_str(&format!("\n\nstratum: {stratum}")),
                None => out.push_str("\n\nstratum: unknown (the KB's rules do not compile)"),
            }
            Some(out)
        }
        Item::Pragmatic(rule) => Some(format!(
            "pragmatic rule `{name}` for `{}` utterances\n\n{} context condition(s), {} effect(s)",
            rule.utterance.kind.name,
            rule.context.len(),
            rule.effects.len()
        )),
        _ => None,
    }
}

fn completion(server: &mut Server, at: &TextDocumentPositionParams) -> Option<CompletionResponse> {
    let path = path_of(&at.text_document.uri)?;
    let mut single = None;
    let view = view(server, &path, &mut single)?;
    let offset = offset(&view, at.position);
    let text = view.files[0].text;
    let start = text[..offset]
        .char_indices()
        .rev()
        .take_while(|(_, c)| c.is_alphanumeric() || *c == '_' || *c == '-')
        .last()
        .map_or(offset, |(i, _)| i);
    let prefix = text[start..offset].to_lowercase();
    let wanted: &[Kind] = match view.language {
        Language::Kb => &[Kind::Predicate, Kind::Constant],
        Language::Pddl => &[
            Kind::PddlType,
            Kind::PddlPredicate,
            Kind::PddlFunction,
            Kind::PddlObject,
        ],
        Language::Map | Language::Scenario => &[Kind::Location, Kind::Entity],
    };
    let mut seen = std::collections::BTreeSet::new();
    for file in &view.files {
        for occurrence in &file.symbols.occurrences {
            let s = &occurrence.symbol;
            let here = std::ptr::eq(file, &view.files[0]) && occurrence.range.start == start;
            if !here && wanted.contains(&s.kind) && s.name.to_lowercase().starts_with(&prefix) {
                seen.insert(s);
            }
        }
    }
    let incomplete = seen.len() > MAX_COMPLETIONS;
    let items = seen
        .into_iter()
        .take(MAX_COMPLETIONS)
        .map(|s| CompletionItem {
            label: s.name.clone(),
            kind: Some(match s.kind {
                Kind::Predicate | Kind::PddlPredicate => CompletionItemKind::FUNCTION,
                Kind::PddlFunction => CompletionItemKind::FIELD,
                Kind::PddlType => CompletionItemKind::CLASS,
                Kind::Location => CompletionItemKind::STRUCT,
                _ => CompletionItemKind::CONSTANT,
            }),
            detail: Some(format!("{} {}", s.kind.noun(), s.shown())),
            ..Default::default()
        })
        .collect();
    Some(CompletionResponse::List(CompletionList {
        is_incomplete: incomplete,
        items,
    }))
}

fn document_symbols(server: &mut Server, uri: &Uri) -> Option<DocumentSymbolResponse> {
    let path = path_of(uri)?;
    let mut single = None;
    let view = view(server, &path, &mut single)?;
    let file = &view.files[0];
    #[allow(deprecated)]
    fn convert(file: &FileRef, node: &Outline) -> DocumentSymbol {
        DocumentSymbol {
            name: if node.name.is_empty() {
                "?".into()
            } else {
                node.name.clone()
            },
            detail: node.detail.clone(),
            kind: node.kind,
            tags: None,
            deprecated: None,
            range: file
                .lines()
                .range(file.text, node.range.start, node.range.end),
            selection_range: file.lines().range(
                file.text,
                node.selection.start,
                node.selection.end,
            ),
            children: (!node.children.is_empty())
                .then(|| node.children.iter().map(|c| convert(file, c)).collect()),
        }
    }
    Some(DocumentSymbolResponse::Nested(
        file.symbols
            .outline
            .iter()
            .map(|n| convert(file, n))
            .collect(),
    ))
}

/// `cindy fmt` on the document: no edit when it has syntax errors, as
/// `cindy fmt` refuses to rewrite such a file.
fn formatting(server: &mut Server, uri: &Uri) -> Option<Vec<TextEdit>> {
    let path = path_of(uri)?;
    if Language::of(&path) != Some(Language::Kb) {
        return None;
    }
    let document = server.documents.get(&path)?;
    let mut sources = Sources::new();
    let id = sources.add(path.display().to_string(), document.text.clone());
    let (file, found) = crate::syntax::kb::parse(&document.text, id, &Default::default());
    if found.iter().any(Diagnostic::is_error) {
        return None;
    }
    let formatted = crate::syntax::kb::format::format_file(&document.text, &file);
    if formatted == document.text {
        return Some(Vec::new());
    }
    let end = document.lines.position(&document.text, document.text.len());
    Some(vec![TextEdit {
        range: Range::new(Position::new(0, 0), end),
        new_text: formatted,
    }])
}

/// Quick fixes: each diagnostic of the document that carries a
/// [`crate::diag::Fix`] and overlaps `range`.
fn code_actions(server: &mut Server, uri: &Uri, range: Range) -> Option<CodeActionResponse> {
    let path = path_of(uri)?;
    let (diagnostics, text): (Vec<Diagnostic>, String) = match Language::of(&path)? {
        Language::Kb => {
            let state = server.kb_state(&path);
            let i = state.file(&path)?;
            let source = state.kb.files[i].ast.source;
            let all = state.diagnostics();
            let text = state.text(i).to_string();
            (
                all.into_iter()
                    .filter(|d| d.primary_span().is_some_and(|s| s.source == source))
                    .collect(),
                text,
            )
        }
        Language::Pddl => {
            let unit = server.pddl_unit(&path)?;
            let text = unit.sources.get(unit.files[0].source).text.clone();
            (unit.diagnostics.clone(), text)
        }
        _ => return Some(Vec::new()),
    };
    let lines = LineIndex::new(&text);
    let (from, to) = (
        lines.offset(&text, range.start),
        lines.offset(&text, range.end),
    );
    let mut actions = Vec::new();
    for d in &diagnostics {
        let Some(fix) = d.fix() else { continue };
        let span = fix.span.range();
        let primary = d.primary_span().map_or(span.clone(), |s| s.range());
        if primary.end < from || primary.start > to || text.get(span.clone()).is_none() {
            continue;
        }
        let edit = TextEdit {
            range: lines.range(&text, span.start, span.end),
            new_text: fix.replacement.clone(),
        };
        let lsp = convert::diagnostic(d, &|s| {
            (s.source == fix.span.source).then(|| {
                (
                    uri.clone(),
                    lines.range(&text, s.start as usize, s.end as usize),
                )
            })
        })
        .map(|(_, d)| d);
        actions.push(CodeActionOrCommand::CodeAction(CodeAction {
            title: format!("replace with `{}`", fix.replacement),
            kind: Some(CodeActionKind::QUICKFIX),
            diagnostics: lsp.map(|d| vec![d]),
            edit: Some(WorkspaceEdit {
                changes: Some([(uri.clone(), vec![edit])].into_iter().collect()),
                ..Default::default()
            }),
            is_preferred: Some(true),
            ..Default::default()
        }));
    }
    Some(actions)
}

/// The diagnostics of every file of the KB at `root`, by file (files
/// without any get an empty list, which clears what the editor shows).
pub fn kb_diagnostics(
    server: &mut Server,
    root: &Path,
) -> Vec<(PathBuf, Vec<lsp_types::Diagnostic>)> {
    let state = server.kb_state(&root.join("_"));
    let all = state.diagnostics();
    let files: Vec<FileRef> = (0..state.kb.files.len())
        .map(|i| file_ref(&state.kb.files[i].path, state.text(i), &state.symbols[i]))
        .collect();
    let sources: Vec<_> = state.kb.files.iter().map(|f| f.ast.source).collect();
    let locate = |span: crate::source::Span| {
        let i = sources.iter().position(|s| *s == span.source)?;
        let file = &files[i];
        Some((
            path_to_uri(file.path),
            file.lines()
                .range(file.text, span.start as usize, span.end as usize),
        ))
    };
    let mut by_file: Vec<Vec<lsp_types::Diagnostic>> = vec![Vec::new(); files.len()];
    for d in &all {
        let Some(span) = d.primary_span() else {
            continue;
        };
        let Some(i) = sources.iter().position(|s| *s == span.source) else {
            continue;
        };
        if let Some((_, lsp)) = convert::diagnostic(d, &locate) {
            by_file[i].push(lsp);
        }
    }
    files
        .iter()
        .map(|f| f.path.to_path_buf())
        .zip(by_file)
        .collect()
}

/// The diagnostics of a PDDL, map or scenario document.
pub fn single_file_diagnostics(server: &mut Server, path: &Path) -> Vec<lsp_types::Diagnostic> {
    let (diagnostics, text) = match Language::of(path) {
        Some(Language::Pddl) => {
            let Some(unit) = server.pddl_unit(path) else {
                return Vec::new();
            };
            let text = unit.sources.get(unit.files[0].source).text.clone();
            (unit.diagnostics.clone(), text)
        }
        Some(language @ (Language::Map | Language::Scenario)) => {
            let Some(document) = server.documents.get(path) else {
                return Vec::new();
            };
            let text = document.text.clone();
            let id = crate::source::SourceId(0);
            let found = match language {
                Language::Map => super::map::analyse_map(&text, id).0,
                _ => super::map::analyse_scenario(&text, id).0,
            };
            (found, text)
        }
        _ => return Vec::new(),
    };
    let source = diagnostics
        .first()
        .and_then(Diagnostic::primary_span)
        .map(|s| s.source);
    let lines = LineIndex::new(&text);
    let uri = path_to_uri(path);
    let locate = |span: crate::source::Span| {
        (Some(span.source) == source).then(|| {
            (
                uri.clone(),
                lines.range(&text, span.start as usize, span.end as usize),
            )
        })
    };
    diagnostics
        .iter()
        .filter_map(|d| convert::diagnostic(d, &locate))
        .map(|(_, d)| d)
        .collect()
}
