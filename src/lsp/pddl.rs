//! PDDL files as the editor sees them: a domain alone, or a problem with the
//! domain its `(:domain …)` names (an open document first, then a file next
//! to the problem or one directory up, as `cindy check` pairs them), parsed
//! by `syntax::pddl` and checked by `pddl::lower`.

use super::symbols::{FileSymbols, ItemInfo, Kind, Occurrence, Outline, Role, Symbol};
use super::workspace::Overlay;
use crate::diag::Diagnostic;
use crate::pddl::codes;
use crate::source::{FileLoader, SourceId, Sources, Span};
use crate::syntax::pddl::ast::{
    self, ActionBody, ConGd, ConGdKind, Effect, EffectKind, FExp, Gd, GdKind, InitElement,
    PddlFile, Term, TypeRef, Typed,
};
use crate::syntax::pddl::{ParseLimits, parse};
use lsp_types::SymbolKind;
use std::path::{Path, PathBuf};

/// One analysed PDDL file and the files it goes with.
pub struct PddlUnit {
    /// Every text read.
    pub sources: Sources,
    /// The file asked about first, then its domain (for a problem) or the
    /// open problems that name it (for a domain).
    pub files: Vec<PddlUnitFile>,
    /// The diagnostics of the first file.
    pub diagnostics: Vec<Diagnostic>,
}

/// One file of a [`PddlUnit`].
pub struct PddlUnitFile {
    /// Its path.
    pub path: PathBuf,
    /// Its text's id.
    pub source: SourceId,
    /// Its tree, when it parsed.
    pub ast: Option<PddlFile>,
    /// What it names.
    pub symbols: FileSymbols,
}

/// Most `.pddl` files read while looking for a problem's domain.
const MAX_CANDIDATES: usize = 64;

fn read(
    path: &Path,
    files: &Overlay,
    sources: &mut Sources,
) -> Option<(SourceId, Option<PddlFile>, Vec<Diagnostic>)> {
    let text = files.load(path).ok()?;
    let id = sources.add(path.display().to_string(), text);
    let (ast, diagnostics) = parse(&sources.get(id).text, id, &ParseLimits::default());
    Some((id, ast, diagnostics))
}

fn unit_file(path: PathBuf, source: SourceId, ast: Option<PddlFile>) -> PddlUnitFile {
    let symbols = ast.as_ref().map(index).unwrap_or_default();
    PddlUnitFile {
        path,
        source,
        ast,
        symbols,
    }
}

/// Analyses the PDDL file at `path`.
pub fn analyse(path: &Path, files: &Overlay) -> Option<PddlUnit> {
    let mut sources = Sources::new();
    let (id, ast, mut diagnostics) = read(path, files, &mut sources)?;
    let mut unit_files = Vec::new();
    match &ast {
        Some(PddlFile::Domain(domain)) => {
            diagnostics.extend(crate::pddl::lower(domain, None).1);
            for (problem, _) in open_problems_of(&domain.name.text, path, files, &mut sources) {
                unit_files.push(problem);
            }
        }
        Some(PddlFile::Problem(problem)) => match find_domain(problem, path, files, &mut sources) {
            Some(domain_file) => {
                if let Some(PddlFile::Domain(domain)) = &domain_file.ast {
                    diagnostics.extend(
                        crate::pddl::lower(domain, Some(problem))
                            .1
                            .into_iter()
                            .filter(|d| d.primary_span().is_some_and(|s| s.source == id)),
                    );
                }
                unit_files.push(domain_file);
            }
            None => diagnostics.push(
                Diagnostic::error(
                    codes::E_DOMAIN_MISMATCH,
                    format!(
                        "no domain named `{}` next to this problem",
                        problem.domain.text
                    ),
                )
                .with_primary(problem.domain.span, "this domain is not found")
                .with_help(
                    "put the domain file next to the problem (or one directory up), or open it",
                ),
            ),
        },
        None => {}
    }
    crate::diag::sort(&mut diagnostics);
    diagnostics.dedup();
    unit_files.insert(0, unit_file(path.to_path_buf(), id, ast));
    Some(PddlUnit {
        sources,
        files: unit_files,
        diagnostics,
    })
}

/// The open problems next to the domain at `path` (same directory or
/// `problems/`) that name domain `name`.
fn open_problems_of(
    name: &str,
    path: &Path,
    files: &Overlay,
    sources: &mut Sources,
) -> Vec<(PddlUnitFile, ())> {
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut out = Vec::new();
    for (other, document) in files.documents {
        let near = other.parent() == Some(dir) || other.parent() == Some(&dir.join("problems"));
        if other == path || !near || !super::workspace::has_extension(other, "pddl") {
            continue;
        }
        let id = sources.add(other.display().to_string(), document.text.clone());
        let (ast, _) = parse(&sources.get(id).text, id, &ParseLimits::default());
        if matches!(&ast, Some(PddlFile::Problem(p)) if p.domain.text.eq_ignore_ascii_case(name)) {
            out.push((unit_file(other.clone(), id, ast), ()));
        }
    }
    out
}

/// The domain `problem` names: `domain-<file>` first, then files whose name
/// says `domain`, then the others, in the problem's directory and then its
/// parent.
fn find_domain(
    problem: &ast::Problem,
    path: &Path,
    files: &Overlay,
    sources: &mut Sources,
) -> Option<PddlUnitFile> {
    let own = path
        .file_name()
        .map(|n| format!("domain-{}", n.to_string_lossy()));
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut read_so_far = 0;
    for d in [Some(dir), dir.parent()].into_iter().flatten() {
        let mut candidates: Vec<PathBuf> = files
            .files_in(d, "pddl")
            .into_iter()
            .filter(|p| p != path)
            .collect();
        candidates.sort_by_key(|p| {
            let name = p
                .file_name()
                .map(|n| n.to_string_lossy().to_string())
                .unwrap_or_default();
            (Some(&name) != own.as_ref(), !name.contains("domain"), name)
        });
        for candidate in candidates {
            read_so_far += 1;
            if read_so_far > MAX_CANDIDATES {
                return None;
            }
            let Some((id, ast, _)) = read(&candidate, files, sources) else {
                continue;
            };
            if matches!(&ast, Some(PddlFile::Domain(d)) if d.name.text.eq_ignore_ascii_case(&problem.domain.text))
            {
                return Some(unit_file(candidate, id, ast));
            }
        }
    }
    None
}

/// PDDL names are case-insensitive.
fn key(text: &str) -> String {
    text.to_ascii_lowercase()
}

/// Indexes one PDDL file.
pub fn index(file: &PddlFile) -> FileSymbols {
    let mut walk = Walk::default();
    match file {
        PddlFile::Domain(domain) => walk.domain(domain),
        PddlFile::Problem(problem) => walk.problem(problem),
    }
    walk.symbols.finish()
}

#[derive(Default)]
struct Walk {
    symbols: FileSymbols,
    item: usize,
}

impl Walk {
    fn push(&mut self, name: &ast::Name, kind: Kind, role: Role) {
        self.symbols.occurrences.push(Occurrence {
            range: name.span.range(),
            symbol: Symbol::new(kind, key(&name.text)),
            role,
            item: self.item,
        });
    }

    fn begin(&mut self, label: String, span: Span) {
        self.item = self.symbols.items.len();
        self.symbols.items.push(ItemInfo {
            label,
            range: span.range(),
        });
    }

    fn outline(
        &mut self,
        name: &ast::Name,
        detail: Option<String>,
        kind: SymbolKind,
        span: Span,
    ) -> Outline {
        Outline {
            name: name.text.clone(),
            detail,
            kind,
            range: span.range(),
            selection: name.span.range(),
            children: Vec::new(),
        }
    }

    fn typed(&mut self, list: &[Typed], kind: Option<Kind>) {
        for typed in list {
            if let Some(kind) = kind {
                self.push(&typed.name, kind, Role::Defines);
            }
            self.type_ref(&typed.ty);
        }
    }

    fn type_ref(&mut self, ty: &TypeRef) {
        match ty {
            TypeRef::Object => {}
            TypeRef::Named(name) => self.push(name, Kind::PddlType, Role::Uses),
            TypeRef::Either(names, _) => {
                for name in names {
                    self.push(name, Kind::PddlType, Role::Uses);
                }
            }
        }
    }

    fn group(&mut self, name: &str, kind: SymbolKind, span: Span, children: Vec<Outline>) {
        if !children.is_empty() {
            self.symbols.outline.push(Outline {
                name: name.to_string(),
                detail: Some(format!("{}", children.len())),
                kind,
                range: span.range(),
                selection: span.range(),
                children,
            });
        }
    }

    fn domain(&mut self, domain: &ast::Domain) {
        self.begin(format!("domain `{}`", domain.name.text), domain.span);
        self.typed(&domain.types, Some(Kind::PddlType));
        self.typed(&domain.constants, Some(Kind::PddlObject));
        let types: Vec<Outline> = domain
            .types
            .iter()
            .map(|t| self.outline(&t.name, None, SymbolKind::CLASS, t.name.span))
            .collect();
        self.group("types", SymbolKind::NAMESPACE, domain.span, types);
        let mut predicates = Vec::new();
        for signature in &domain.predicates {
            self.push(&signature.name, Kind::PddlPredicate, Role::Defines);
            self.typed(&signature.params, None);
            let arity = format!("{} parameter(s)", signature.params.len());
            predicates.push(self.outline(
                &signature.name,
                Some(arity),
                SymbolKind::INTERFACE,
                signature.span,
            ));
        }
        self.group("predicates", SymbolKind::NAMESPACE, domain.span, predicates);
        let mut functions = Vec::new();
        for function in &domain.functions {
            self.push(&function.signature.name, Kind::PddlFunction, Role::Defines);
            self.typed(&function.signature.params, None);
            functions.push(self.outline(
                &function.signature.name,
                None,
                SymbolKind::PROPERTY,
                function.signature.span,
            ));
        }
        self.group("functions", SymbolKind::NAMESPACE, domain.span, functions);
        for action in &domain.actions {
            self.begin(format!("action `{}`", action.name.text), action.span);
            self.push(&action.name, Kind::PddlAction, Role::Defines);
            self.typed(&action.params, None);
            match &action.body {
                ActionBody::Instant {
                    precondition,
                    effect,
                } => {
                    self.gd_opt(precondition.as_ref());
                    self.effect_opt(effect.as_ref());
                }
                ActionBody::Durative {
                    condition, effect, ..
                } => {
                    self.gd_opt(condition.as_ref());
                    self.effect_opt(effect.as_ref());
                }
            }
            let detail = format!("{} parameter(s)", action.params.len());
            let outline = self.outline(&action.name, Some(detail), SymbolKind::METHOD, action.span);
            self.symbols.outline.push(outline);
        }
        for derived in &domain.derived {
            self.begin(
                format!("derived `{}`", derived.head.name.text),
                derived.span,
            );
            self.push(&derived.head.name, Kind::PddlPredicate, Role::Defines);
            self.typed(&derived.head.params, None);
            self.gd(&derived.body);
            let outline = self.outline(
                &derived.head.name,
                Some("derived".into()),
                SymbolKind::FUNCTION,
                derived.span,
            );
            self.symbols.outline.push(outline);
        }
        for constraint in &domain.trajectory {
            self.con_gd(constraint);
        }
    }

    fn problem(&mut self, problem: &ast::Problem) {
        self.begin(format!("problem `{}`", problem.name.text), problem.span);
        self.typed(&problem.types, Some(Kind::PddlType));
        self.typed(&problem.objects, Some(Kind::PddlObject));
        let objects: Vec<Outline> = problem
            .objects
            .iter()
            .map(|o| self.outline(&o.name, None, SymbolKind::CONSTANT, o.name.span))
            .collect();
        self.group("objects", SymbolKind::NAMESPACE, problem.span, objects);
        for element in &problem.init {
            self.init(element);
        }
        for goal in &problem.goals {
            self.gd(&goal.formula);
        }
        for open in &problem.open {
            self.typed(&open.vars, None);
            self.type_ref(&open.sense.ty);
            for atom in std::iter::once(&open.closure).chain(&open.facts) {
                self.atom(atom, Kind::PddlPredicate);
            }
            for goal in &open.goals {
                self.gd(&goal.formula);
            }
        }
        for constraint in &problem.trajectory {
            self.con_gd(constraint);
        }
        if let Some(metric) = &problem.metric {
            self.fexp(&metric.expr);
        }
    }

    fn init(&mut self, element: &InitElement) {
        match element {
            InitElement::Fact(atom) | InitElement::NotFact(atom) => {
                self.atom(atom, Kind::PddlPredicate)
            }
            InitElement::Value(atom, _, _) => self.atom(atom, Kind::PddlFunction),
            InitElement::Timed(_, inner, _) => self.init(inner),
        }
    }

    fn atom(&mut self, atom: &ast::Atom, kind: Kind) {
        self.push(&atom.name, kind, Role::Uses);
        for term in &atom.args {
            if let Term::Name(name) = term {
                self.push(name, Kind::PddlObject, Role::Uses);
            }
        }
    }

    fn gd_opt(&mut self, gd: Option<&Gd>) {
        if let Some(gd) = gd {
            self.gd(gd);
        }
    }

    fn gd(&mut self, gd: &Gd) {
        match &gd.kind {
            GdKind::And(items) | GdKind::Or(items) => items.iter().for_each(|g| self.gd(g)),
            GdKind::Not(inner)
            | GdKind::Preference(_, inner)
            | GdKind::Timed(_, inner)
            | GdKind::Within(_, inner) => self.gd(inner),
            GdKind::Imply(a, b) => {
                self.gd(a);
                self.gd(b);
            }
            GdKind::Exists(vars, inner) | GdKind::Forall(vars, inner) => {
                self.typed(vars, None);
                self.gd(inner);
            }
            GdKind::Atom(atom) => self.atom(atom, Kind::PddlPredicate),
            GdKind::Equal(a, b) => {
                for term in [a, b] {
                    if let Term::Name(name) = term {
                        self.push(name, Kind::PddlObject, Role::Uses);
                    }
                }
            }
            GdKind::Compare(_, a, b) => {
                self.fexp(a);
                self.fexp(b);
            }
        }
    }

    fn con_gd(&mut self, constraint: &ConGd) {
        match &constraint.kind {
            ConGdKind::And(items) => items.iter().for_each(|c| self.con_gd(c)),
            ConGdKind::Forall(vars, inner) => {
                self.typed(vars, None);
                self.con_gd(inner);
            }
            ConGdKind::Preference(_, inner) => self.con_gd(inner),
            ConGdKind::AtEnd(g)
            | ConGdKind::Always(g)
            | ConGdKind::Sometime(g)
            | ConGdKind::Within(_, g)
            | ConGdKind::AtMostOnce(g)
            | ConGdKind::HoldDuring(_, _, g)
            | ConGdKind::HoldAfter(_, g) => self.gd(g),
            ConGdKind::SometimeAfter(a, b)
            | ConGdKind::SometimeBefore(a, b)
            | ConGdKind::AlwaysWithin(_, a, b) => {
                self.gd(a);
                self.gd(b);
            }
        }
    }

    fn effect_opt(&mut self, effect: Option<&Effect>) {
        if let Some(effect) = effect {
            self.effect(effect);
        }
    }

    fn effect(&mut self, effect: &Effect) {
        match &effect.kind {
            EffectKind::And(items) => items.iter().for_each(|e| self.effect(e)),
            EffectKind::Add(atom) | EffectKind::Delete(atom) => {
                self.atom(atom, Kind::PddlPredicate)
            }
            EffectKind::Forall(vars, inner) => {
                self.typed(vars, None);
                self.effect(inner);
            }
            EffectKind::When(condition, inner) => {
                self.gd(condition);
                self.effect(inner);
            }
            EffectKind::Numeric(_, atom, value) => {
                self.atom(atom, Kind::PddlFunction);
                self.fexp(value);
            }
            EffectKind::Timed(_, inner) => self.effect(inner),
        }
    }

    fn fexp(&mut self, expression: &FExp) {
        match expression {
            FExp::Fluent(atom) => self.atom(atom, Kind::PddlFunction),
            FExp::Neg(inner, _) => self.fexp(inner),
            FExp::Op(_, items, _) => items.iter().for_each(|e| self.fexp(e)),
            FExp::Number(..) | FExp::Var(_) | FExp::IsViolated(..) => {}
        }
    }
}

/// The hover text of a PDDL definition `symbol`, from the unit's trees.
pub fn describe(unit: &PddlUnit, symbol: &Symbol) -> Option<String> {
    let text_of = |span: Span| -> &str {
        unit.sources
            .get(span.source)
            .text
            .get(span.range())
            .unwrap_or("")
    };
    let params = |list: &[Typed]| -> String {
        list.iter()
            .map(|t| match &t.ty {
                TypeRef::Object => format!("?{}", t.name.text),
                TypeRef::Named(n) => format!("?{} - {}", t.name.text, n.text),
                TypeRef::Either(_, span) => format!("?{} - {}", t.name.text, text_of(*span)),
            })
            .collect::<Vec<_>>()
            .join(" ")
    };
    for file in &unit.files {
        let Some(PddlFile::Domain(domain)) = &file.ast else {
            continue;
        };
        match symbol.kind {
            Kind::PddlAction => {
                let action = domain
                    .actions
                    .iter()
                    .find(|a| key(&a.name.text) == symbol.name)?;
                let mut out = match &action.body {
                    ActionBody::Durative { .. } => {
                        format!("(:durative-action {})", action.name.text)
                    }
                    ActionBody::Instant { .. } => format!("(:action {})", action.name.text),
                };
                out.push_str(&format!("\n\nparameters: `{}`", params(&action.params)));
                if let ActionBody::Durative {
                    duration: Some(d), ..
                } = &action.body
                {
                    let span = match d {
                        ast::DurationConstraint::And(_, s)
                        | ast::DurationConstraint::Compare { span: s, .. } => *s,
                    };
                    out.push_str(&format!("\n\nduration: `{}`", text_of(span)));
                }
                return Some(out);
            }
            Kind::PddlPredicate => {
                if let Some(s) = domain
                    .predicates
                    .iter()
                    .find(|p| key(&p.name.text) == symbol.name)
                {
                    return Some(format!(
                        "predicate `({} {})`",
                        s.name.text,
                        params(&s.params)
                    ));
                }
            }
            Kind::PddlFunction => {
                if let Some(f) = domain
                    .functions
                    .iter()
                    .find(|f| key(&f.signature.name.text) == symbol.name)
                {
                    return Some(format!(
                        "function `({} {})`",
                        f.signature.name.text,
                        params(&f.signature.params)
                    ));
                }
            }
            _ => {}
        }
    }
    let typed_in = |file: &PddlUnitFile| -> Option<(String, &'static str)> {
        let (list, what): (&[Typed], _) = match (&file.ast, symbol.kind) {
            (Some(PddlFile::Domain(d)), Kind::PddlType) => (&d.types, "type"),
            (Some(PddlFile::Domain(d)), Kind::PddlObject) => (&d.constants, "constant"),
            (Some(PddlFile::Problem(p)), Kind::PddlType) => (&p.types, "type"),
            (Some(PddlFile::Problem(p)), Kind::PddlObject) => (&p.objects, "object"),
            _ => return None,
        };
        let t = list.iter().find(|t| key(&t.name.text) == symbol.name)?;
        let parent = match &t.ty {
            TypeRef::Object => "object".to_string(),
            TypeRef::Named(n) => n.text.clone(),
            TypeRef::Either(_, span) => text_of(*span).to_string(),
        };
        Some((format!("{} - {parent}", t.name.text), what))
    };
    unit.files
        .iter()
        .find_map(typed_in)
        .map(|(shown, what)| format!("{what} `{shown}`"))
}
