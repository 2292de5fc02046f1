//! Goal mappings: how a believed goal becomes planner goals, as the KB
//! declares it (`section goals { … }`, see docs/kb-language.md).
//!
//! The goal manager knows no predicate, type or action of any domain: what
//! `goal(self, have(H, X), high)` means to the planner (a goal on a known
//! object, or an open-world quantified goal over a type with its sensing
//! action's closure), what a believed place teaches, what an executed step
//! reports and what each urgency is worth are entries of this section,
//! read here into [`GoalMappings`] and interpreted by
//! [`super::GoalManager`].
//!
//! Entries (variables are the KB's; `self` is the robot):
//!
//! - `reward(Priority, N)`: the reward of a goal of that priority (first
//!   match; `_` for any).
//! - `robot_at(at(self, L))`: the problem fact that says where the robot is.
//! - `deadline(Belief, N, U)`: a belief that sets a deadline of `N` units
//!   `U` from when it is heard; `unit(U, Seconds)`: one unit's length.
//! - `hint_failed(ask)` / `hint_failed(widen)`: when the place a hint
//!   named held nothing, ask whether to look elsewhere ("Should I look
//!   elsewhere?", the default) or look everywhere else and say so.
//! - `new_types(T)`: a goal over a type the domain lacks makes it a runtime
//!   subtype of `T`; without this entry the robot says it cannot look for
//!   such a thing (`refused(G, cannot_sense(X))`).
//! - `appearance(O, Feature, Fact)`: a believed `appearance(T, Feature)`
//!   becomes `Fact` of each runtime object `O` sensed for `T`.
//! - `learn(Belief, Condition, place(P), Fact)`: a belief `bel(self,
//!   Belief)` whose condition holds and whose `P` resolves to one known
//!   place becomes the problem fact `Fact` (replacing the facts that differ
//!   from it only in `P`).
//! - `report(Action, When, Term)`: an executed action matching `Action`
//!   reports `Term` (said with the KB's `say(report(Term), …)`) when `When`
//!   holds: `always`, `each_new(X)` (once per new object of X's type),
//!   `none(C…)` with `C` one of `new(X)`, `seen(Atom)`.
//! - `place_word(Word, Type)`: a place description's word (`room` in
//!   `described(room, …)`) stands for the known locations of the domain
//!   type `Type` or below; a word no entry declares is a location's name
//!   ("the kitchen" → `kitchen`).
//! - `door_colour(Part, Property)`: `has(Part, Property(C))` in a place
//!   description (`has(door, hascolor(green))`) picks the known locations
//!   with a door of colour `C`.
//! - `referent(Constraint, E, Type, Closure, Goal)`: a place description
//!   whose constraint matches `Constraint` (`end_of(H)`) and which the
//!   robot's map cannot resolve (it does not know which room ends the
//!   hallway) is a runtime object `E` of `Type` (`endroom`), found by the
//!   sensing action whose closure is `Closure` (`walked(E, H)`) for the
//!   goal `Goal` (`endof(E, H)`); the constraint's other variables name
//!   known places. A search hinted there covers the objects of `Type` (and,
//!   when `Type` is the search's own type, only those the goal fact holds
//!   of). A sixth argument `{over(V, T), word(V, T)}` types the closure's
//!   variables the description does not name (`over`: sensed from each
//!   object of `T`, the planner choosing where) and the description's
//!   words that are not places (`word`: a colour, an object of `T`).
//! - `map(Form, {Clause, …})`: a goal form and how to plan for it. Clauses:
//!   `if(Condition)`, `refuse(Why)`, `as(OtherForm)`, `achieve(Atom)`,
//!   `provided(Atom)`, `meanwhile(Atom)`, `ask(Question)`,
//!   `exists(V, T)` / `forall(V, T)`, `describe(T, Question)`,
//!   `hint(R, Belief)`, `search(Closure, R, Type)`, `within(Atom)` (a
//!   hint's place `R` that is not the search's: the search covers the
//!   places the known fact `Atom` relates to it), `place(P)` (the form's
//!   `P` names a place: resolved in the robot's map first; a place it
//!   does not know is refused as `unknown_place(P)`).
//!
//! Conditions: `object(X, T)` (X is a known object of a subtype of T),
//! `type(X, T)` (X is a type below T), `believed(P)`, `fact(Atom)` (a
//! problem fact, `_` for any argument), `any(C, …)`.

use crate::diag::Diagnostic;
use crate::source::Span;
use crate::syntax::kb::ast::{Section, Term, TermKind};

/// The code of a malformed entry of `section goals`.
pub const E_MAPPING: &str = "E0840";

/// What the robot does when a hinted place held nothing (`hint_failed`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum HintPolicy {
    /// Says so and asks whether to look elsewhere.
    #[default]
    Ask,
    /// Says so and searches every other place.
    Widen,
}

/// Whether an OWQG is universal or existential.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quant {
    /// Every object of the type (`forall`).
    All,
    /// One object of the type (`exists`).
    One,
}

/// `exists(V, T)` / `forall(V, T)`: the runtime objects' variable and type.
#[derive(Clone, Debug, PartialEq)]
pub struct Open {
    /// Universal or existential.
    pub quantifier: Quant,
    /// The sense variable (`Mk`).
    pub var: String,
    /// The sensed type, a term over the form's variables (`X`).
    pub of: Term,
}

/// `search(Closure, R, Type)`: the sensing action's closure condition and
/// the place variable it ranges over.
#[derive(Clone, Debug, PartialEq)]
pub struct Search {
    /// The closure atom (`lookedfor(Mk, R)`).
    pub closure: Term,
    /// The place variable (`R`).
    pub place: String,
    /// The type quantified over when the place is not known (`room`).
    pub over: Term,
}

/// One `map(Form, {…})` entry.
#[derive(Clone, Debug, PartialEq)]
pub struct Mapping {
    /// The goal form (`have(H, X)`).
    pub form: Term,
    /// `if(C)`: all must hold for the mapping to apply.
    pub conditions: Vec<Term>,
    /// `refuse(Why)`: when a condition fails, refuse with this reason
    /// (otherwise the next mapping of the form is tried).
    pub refuse: Option<Term>,
    /// `as(Form)`: the goal is pursued as this other goal form.
    pub same_as: Option<Term>,
    /// `achieve(Atom)`: the planner goal.
    pub achieve: Option<Term>,
    /// `provided(Atom)`: `achieve` is planned only while this problem fact
    /// holds; until then `meanwhile` is.
    pub provided: Option<Term>,
    /// `meanwhile(Atom)`: what is planned while `provided` does not hold.
    pub meanwhile: Option<Term>,
    /// `ask(Q)`: asked when `meanwhile` is reached and `provided` still
    /// does not hold.
    pub ask: Option<Term>,
    /// `exists(V, T)` / `forall(V, T)`: an OWQG.
    pub open: Option<Open>,
    /// `describe(T, Q)`: the runtime objects' facts come from what is
    /// believed of T's appearance; without any, ask Q.
    pub describe: Option<(Term, Term)>,
    /// `hint(R, Belief)`: where to look, from `owqg_openvar` or a belief.
    pub hint: Option<(String, Term)>,
    /// `search(…)`.
    pub search: Option<Search>,
    /// `within(Atom)`: when the hint's place is not the search's (a room
    /// hinted, containers searched), the search covers only the places
    /// for which these known facts hold of the hinted place
    /// (`within(at(C, R))`).
    pub within: Vec<Term>,
    /// `place(P)`: variables of the form that name places, resolved in the
    /// robot's map before the conditions are checked ("the kitchen" →
    /// `kitchen`).
    pub places: Vec<String>,
    /// The entry.
    pub span: Span,
}

/// `learn(Belief, Condition, place(P), Fact)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Learn {
    /// The belief's pattern, inside `bel(self, …)`.
    pub belief: Term,
    /// What must hold.
    pub condition: Term,
    /// The place variable.
    pub place: String,
    /// The problem fact.
    pub fact: Term,
}

/// When a report is made.
#[derive(Clone, Debug, PartialEq)]
pub enum ReportWhen {
    /// Every time the action succeeds.
    Always,
    /// Once for each new object of the variable's type.
    EachNew(String),
    /// When none of these hold.
    None(Vec<Sighting>),
}

/// Something an executed step may have observed.
#[derive(Clone, Debug, PartialEq)]
pub enum Sighting {
    /// A new object of the variable's type.
    New(String),
    /// An atom matching the pattern (objects compared by type).
    Seen(Term),
}

/// `report(Action, When, Term)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// The action pattern (`lookfor(_, X, _)`).
    pub action: Term,
    /// When.
    pub when: ReportWhen,
    /// The report term (`found(type(X))`).
    pub term: Term,
}

/// `appearance(O, Feature, Fact)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Appearance {
    /// The object variable.
    pub object: String,
    /// The believed feature (`hascolor(C)`).
    pub feature: Term,
    /// The fact of the object (`hascolor(O, C)`).
    pub fact: Term,
}

/// The place vocabulary: how the words of a place description
/// (`place_word`, `door_colour` entries) name what the robot's map knows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlaceWords {
    /// `place_word(Word, Type)` in order: the word and the domain type it
    /// stands for, with where the type was written.
    pub kinds: Vec<(String, String, Span)>,
    /// `door_colour(Part, Property)`: the part and the property functor
    /// that say a door's colour.
    pub doors: Vec<(String, String)>,
}

impl PlaceWords {
    /// The domain type a place word stands for.
    pub fn kind(&self, word: &str) -> Option<&str> {
        self.kinds
            .iter()
            .find(|(w, _, _)| w == word)
            .map(|(_, t, _)| t.as_str())
    }

    /// Whether `has(part, property(C))` says a door's colour.
    pub fn is_door_colour(&self, part: &str, property: &str) -> bool {
        self.doors.iter().any(|(p, q)| p == part && q == property)
    }
}

/// `referent(Constraint, E, Type, Closure, Goal)`: how a place the robot
/// cannot yet identify becomes a runtime object it senses for.
#[derive(Clone, Debug, PartialEq)]
pub struct Referent {
    /// The description's constraint (`end_of(H)`).
    pub constraint: Term,
    /// The runtime object's variable (`E`).
    pub var: String,
    /// Its type (`endroom`).
    pub type_name: Term,
    /// The sensing action's closure (`walked(E, H)`).
    pub closure: Term,
    /// The goal that sends the robot to sense (`endof(E, H)`).
    pub goal: Term,
    /// `over(V, Type)`: a variable of the closure the description does not
    /// name, with its type: the place is sensed for from each object of
    /// the type (each hallway), and the planner picks where.
    pub over: Vec<(String, Term)>,
    /// `word(V, Type)`: a variable the description binds to a word that
    /// names an object of `Type` (a colour), which the robot knows of from
    /// the words even before it has seen one.
    pub words: Vec<(String, Term)>,
}

/// The `{over(V, Type), word(V, Type)}` set of a `referent` entry.
#[allow(clippy::type_complexity)]
fn referent_variables(
    set: &Term,
    help: &str,
) -> Result<(Vec<(String, Term)>, Vec<(String, Term)>), Diagnostic> {
    let TermKind::Set(items) = &set.kind else {
        return Err(bad(set, "a referent's last argument is a set `{…}`", help));
    };
    let (mut over, mut words) = (Vec::new(), Vec::new());
    for item in items {
        let typed = match parts(item) {
            Some((name, [v, t])) => match (var_name(v), &t.kind) {
                (Some(v), TermKind::Symbol(_)) => Some((name, (v.to_string(), t.clone()))),
                _ => None,
            },
            _ => None,
        };
        match typed {
            Some(("over", pair)) => over.push(pair),
            Some(("word", pair)) => words.push(pair),
            _ => {
                return Err(bad(
                    item,
                    "a referent's variables are `over(V, Type)` and `word(V, Type)`",
                    help,
                ));
            }
        }
    }
    Ok((over, words))
}

/// Every entry of the KB's `goals` sections.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GoalMappings {
    /// `reward(Priority, N)` in order.
    pub rewards: Vec<(Term, f64)>,
    /// `robot_at(…)`.
    pub robot_at: Option<Term>,
    /// `appearance(…)`.
    pub appearances: Vec<Appearance>,
    /// `learn(…)`.
    pub learn: Vec<Learn>,
    /// `report(…)`.
    pub reports: Vec<Report>,
    /// `map(…)` in order.
    pub maps: Vec<Mapping>,
    /// `new_types(T)`: a goal over a type the domain lacks declares it a
    /// subtype of `T` (a type some action senses and carries).
    pub new_types: Option<String>,
    /// Where `new_types` was written.
    pub new_types_span: Option<Span>,
    /// `deadline(Belief, N, U)`: a belief that sets a deadline of `N`
    /// units `U` from when it is heard.
    pub deadline: Option<(Term, String, String)>,
    /// `unit(U, Seconds)`: how long one unit of time is.
    pub units: Vec<(String, f64)>,
    /// `hint_failed(ask)` or `hint_failed(widen)`.
    pub hint_failed: HintPolicy,
    /// `place_word(…)` and `door_colour(…)`.
    pub places: PlaceWords,
    /// `referent(…)` in order.
    pub referents: Vec<Referent>,
}

/// The name of a variable term.
pub fn var_name(t: &Term) -> Option<&str> {
    match &t.kind {
        TermKind::Variable(v) => Some(v),
        _ => None,
    }
}

/// The functor and arguments of a compound (or bare symbol) term.
pub fn parts(t: &Term) -> Option<(&str, &[Term])> {
    match &t.kind {
        TermKind::Compound { functor, args } => Some((&functor.name, args)),
        TermKind::Symbol(s) => Some((s, &[])),
        _ => None,
    }
}

fn bad(term: &Term, message: &str, help: &str) -> Diagnostic {
    Diagnostic::error(E_MAPPING, message.to_string())
        .with_primary(term.span, "this entry")
        .with_help(help.to_string())
}

const ENTRIES: &str = "entries are reward/2, robot_at/1, deadline/3, unit/2, hint_failed/1, new_types/1, appearance/3, learn/4, report/3, place_word/2, door_colour/2, referent/5 or referent/6 and map/2 (see docs/kb-language.md, section goals)";

impl GoalMappings {
    /// Reads every `section goals` of `sections`.
    pub fn load(sections: &[&Section]) -> (GoalMappings, Vec<Diagnostic>) {
        let mut m = GoalMappings::default();
        let mut diagnostics = Vec::new();
        for term in sections
            .iter()
            .filter(|s| s.name.name == "goals")
            .flat_map(|s| &s.entries)
        {
            if let Err(d) = m.entry(term) {
                diagnostics.push(d);
            }
        }
        (m, diagnostics)
    }

    /// Whether any mapping's form matches the functor and arity of `form`.
    pub fn covers(&self, functor: &str, arity: usize) -> bool {
        self.maps
            .iter()
            .any(|m| parts(&m.form).is_some_and(|(f, a)| f == functor && a.len() == arity))
    }

    fn entry(&mut self, term: &Term) -> Result<(), Diagnostic> {
        let Some((name, args)) = parts(term) else {
            return Err(bad(term, "a goals entry must be a term", ENTRIES));
        };
        match (name, args) {
            ("reward", [priority, amount]) => {
                let n = match amount.kind {
                    TermKind::Integer(i) => i as f64,
                    TermKind::Decimal(x) => x,
                    _ => {
                        return Err(bad(
                            amount,
                            "a reward must be a number",
                            "write `reward(high, 200).`",
                        ));
                    }
                };
                self.rewards.push((priority.clone(), n));
            }
            ("robot_at", [pattern]) => self.robot_at = Some(pattern.clone()),
            ("deadline", [belief, amount, unit]) => {
                let help = "write `deadline(bel(_, deadline(N, U)), N, U).`";
                let (Some(n), Some(u)) = (var_name(amount), var_name(unit)) else {
                    return Err(bad(
                        term,
                        "`deadline` names its amount and unit by variables",
                        help,
                    ));
                };
                self.deadline = Some((belief.clone(), n.to_string(), u.to_string()));
            }
            ("hint_failed", [policy]) => {
                self.hint_failed = match parts(policy) {
                    Some(("ask", [])) => HintPolicy::Ask,
                    Some(("widen", [])) => HintPolicy::Widen,
                    _ => {
                        return Err(bad(
                            policy,
                            "`hint_failed` is `ask` or `widen`",
                            "write `hint_failed(ask).` (ask whether to look elsewhere) or `hint_failed(widen).` (look everywhere else and say so)",
                        ));
                    }
                };
            }
            ("unit", [name, seconds]) => {
                let help = "write `unit(minute, 60).`";
                let TermKind::Symbol(u) = &name.kind else {
                    return Err(bad(name, "a time unit is a word", help));
                };
                let n = match seconds.kind {
                    TermKind::Integer(i) if i > 0 => i as f64,
                    TermKind::Decimal(x) if x > 0.0 && x.is_finite() => x,
                    _ => {
                        return Err(bad(
                            seconds,
                            "a unit's length is a positive number of seconds",
                            help,
                        ));
                    }
                };
                self.units.push((u.clone(), n));
            }
            ("new_types", [parent]) => {
                let TermKind::Symbol(t) = &parent.kind else {
                    return Err(bad(
                        parent,
                        "`new_types` takes a type name",
                        "write `new_types(item).`",
                    ));
                };
                self.new_types = Some(t.clone());
                self.new_types_span = Some(parent.span);
            }
            ("appearance", [object, feature, fact]) => {
                let Some(o) = var_name(object) else {
                    return Err(bad(
                        object,
                        "the first argument of `appearance` must be a variable",
                        "write `appearance(O, hascolor(C), hascolor(O, C)).`",
                    ));
                };
                self.appearances.push(Appearance {
                    object: o.to_string(),
                    feature: feature.clone(),
                    fact: fact.clone(),
                });
            }
            ("learn", [belief, condition, place, fact]) => {
                let Some(("place", [p])) = parts(place) else {
                    return Err(bad(
                        place,
                        "the third argument of `learn` must be `place(P)`",
                        "write `learn(at(H, P), object(H, human), place(P), at(H, P)).`",
                    ));
                };
                let Some(p) = var_name(p) else {
                    return Err(bad(
                        place,
                        "`place(P)` takes a variable",
                        "write `place(P)`",
                    ));
                };
                self.learn.push(Learn {
                    belief: belief.clone(),
                    condition: condition.clone(),
                    place: p.to_string(),
                    fact: fact.clone(),
                });
            }
            ("report", [action, when, report]) => {
                let when = report_when(when)?;
                self.reports.push(Report {
                    action: action.clone(),
                    when,
                    term: report.clone(),
                });
            }
            ("place_word", [word, kind]) => {
                let help = "write `place_word(room, room).` (the word, then the domain type it stands for)";
                let (TermKind::Symbol(w), TermKind::Symbol(t)) = (&word.kind, &kind.kind) else {
                    return Err(bad(term, "`place_word` takes a word and a type name", help));
                };
                self.places.kinds.push((w.clone(), t.clone(), kind.span));
            }
            ("door_colour", [part, property]) => {
                let help = "write `door_colour(door, hascolor).` (the part, then the property that gives its colour)";
                let (TermKind::Symbol(p), TermKind::Symbol(q)) = (&part.kind, &property.kind)
                else {
                    return Err(bad(term, "`door_colour` takes two words", help));
                };
                self.places.doors.push((p.clone(), q.clone()));
            }
            ("referent", [constraint, var, kind, closure, goal, rest @ ..]) if rest.len() <= 1 => {
                let help = "write `referent(end_of(H), E, endroom, walked(E, H), endof(E, H)).`, or with `{over(V, Type), word(V, Type)}` last";
                let (Some(v), TermKind::Symbol(_)) = (var_name(var), &kind.kind) else {
                    return Err(bad(
                        term,
                        "`referent` takes a constraint, the runtime object's variable and its type",
                        help,
                    ));
                };
                if parts(closure).is_none() || parts(goal).is_none() {
                    return Err(bad(term, "a referent's closure and goal are atoms", help));
                }
                let (over, words) = match rest.first() {
                    Some(set) => referent_variables(set, help)?,
                    None => (Vec::new(), Vec::new()),
                };
                self.referents.push(Referent {
                    constraint: constraint.clone(),
                    var: v.to_string(),
                    type_name: kind.clone(),
                    closure: closure.clone(),
                    goal: goal.clone(),
                    over,
                    words,
                });
            }
            ("map", [form, clauses]) => self.maps.push(mapping(term, form, clauses)?),
            _ => {
                return Err(bad(
                    term,
                    &format!("unknown goals entry `{name}/{}`", args.len()),
                    ENTRIES,
                ));
            }
        }
        Ok(())
    }
}

fn report_when(t: &Term) -> Result<ReportWhen, Diagnostic> {
    let help = "write `always`, `each_new(X)` or `none(new(X), seen(found(X, _)))`";
    match parts(t) {
        Some(("always", [])) => Ok(ReportWhen::Always),
        Some(("each_new", [x])) => var_name(x)
            .map(|v| ReportWhen::EachNew(v.to_string()))
            .ok_or_else(|| bad(x, "`each_new` takes a variable", help)),
        Some(("none", cs)) => cs
            .iter()
            .map(|c| match parts(c) {
                Some(("new", [x])) => var_name(x)
                    .map(|v| Sighting::New(v.to_string()))
                    .ok_or_else(|| bad(x, "`new` takes a variable", help)),
                Some(("seen", [a])) => Ok(Sighting::Seen(a.clone())),
                _ => Err(bad(c, "unknown sighting", help)),
            })
            .collect::<Result<_, _>>()
            .map(ReportWhen::None),
        _ => Err(bad(t, "unknown report condition", help)),
    }
}

const CLAUSES: &str = "clauses are if/1, refuse/1, as/1, place/1, achieve/1, provided/1, meanwhile/1, ask/1, exists/2, forall/2, describe/2, hint/2, within/1 and search/3";

fn mapping(entry: &Term, form: &Term, clauses: &Term) -> Result<Mapping, Diagnostic> {
    if parts(form).is_none() {
        return Err(bad(
            form,
            "a mapping's form must be a term such as `have(H, X)`",
            CLAUSES,
        ));
    }
    let TermKind::Set(items) = &clauses.kind else {
        return Err(bad(clauses, "a mapping's clauses are a set `{…}`", CLAUSES));
    };
    let mut m = Mapping {
        form: form.clone(),
        conditions: Vec::new(),
        refuse: None,
        same_as: None,
        achieve: None,
        provided: None,
        meanwhile: None,
        ask: None,
        open: None,
        describe: None,
        hint: None,
        search: None,
        within: Vec::new(),
        places: Vec::new(),
        span: entry.span,
    };
    for c in items {
        let Some((name, args)) = parts(c) else {
            return Err(bad(c, "a clause must be a term", CLAUSES));
        };
        let var = |t: &Term| {
            var_name(t)
                .map(str::to_string)
                .ok_or_else(|| bad(t, "a variable is expected here", CLAUSES))
        };
        match (name, args) {
            ("if", [x]) => m.conditions.push(x.clone()),
            ("refuse", [x]) => m.refuse = Some(x.clone()),
            ("as", [x]) => m.same_as = Some(x.clone()),
            ("achieve", [x]) => m.achieve = Some(x.clone()),
            ("provided", [x]) => m.provided = Some(x.clone()),
            ("meanwhile", [x]) => m.meanwhile = Some(x.clone()),
            ("ask", [x]) => m.ask = Some(x.clone()),
            ("exists" | "forall", [v, t]) => {
                m.open = Some(Open {
                    quantifier: if name == "exists" {
                        Quant::One
                    } else {
                        Quant::All
                    },
                    var: var(v)?,
                    of: t.clone(),
                })
            }
            ("describe", [t, q]) => m.describe = Some((t.clone(), q.clone())),
            ("hint", [r, b]) => m.hint = Some((var(r)?, b.clone())),
            ("within", [x]) if parts(x).is_some() => m.within.push(x.clone()),
            ("place", [p]) => m.places.push(var(p)?),
            ("search", [closure, r, over]) => {
                m.search = Some(Search {
                    closure: closure.clone(),
                    place: var(r)?,
                    over: over.clone(),
                })
            }
            _ => {
                return Err(bad(
                    c,
                    &format!("unknown mapping clause `{name}/{}`", args.len()),
                    CLAUSES,
                ));
            }
        }
    }
    if m.achieve.is_none() && m.same_as.is_none() {
        return Err(bad(
            entry,
            "a mapping needs `achieve(Atom)` (what the planner is to make true) or `as(Form)`",
            CLAUSES,
        ));
    }
    let apart = match (&m.hint, &m.search) {
        (Some((h, _)), Some(s)) => *h != s.place,
        _ => false,
    };
    if apart && m.within.is_empty() {
        return Err(bad(
            entry,
            "a hint whose place is not the search's needs `within(Atom)` to relate them",
            "write `within(at(C, R))`: the search covers the places C the hinted place R holds",
        ));
    }
    if m.open.is_some() && m.search.is_none() {
        return Err(bad(
            entry,
            "an open-world mapping (`exists`/`forall`) needs `search(Closure, R, Type)`",
            "the closure is the sensing action's effect, e.g. `search(lookedfor(Mk, R), R, room)`",
        ));
    }
    Ok(m)
}

/// Every predicate (name, arity), type and action a mapping names, with
/// where: what the domain lint checks against the planning domain.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Vocabulary {
    /// Predicates.
    pub predicates: Vec<(String, usize, Span)>,
    /// Types.
    pub types: Vec<(String, Span)>,
    /// Actions.
    pub actions: Vec<(String, usize, Span)>,
}

impl GoalMappings {
    /// What the mappings name of the planning domain.
    pub fn vocabulary(&self) -> Vocabulary {
        let mut v = Vocabulary::default();
        let atom = |t: &Term, v: &mut Vocabulary| {
            if let Some((f, args)) = parts(t) {
                v.predicates.push((f.to_string(), args.len(), t.span));
            }
        };
        if let Some(r) = &self.robot_at {
            atom(r, &mut v);
        }
        if let (Some(t), Some(span)) = (&self.new_types, self.new_types_span) {
            v.types.push((t.clone(), span));
        }
        for (_, t, span) in &self.places.kinds {
            v.types.push((t.clone(), *span));
        }
        for r in &self.referents {
            for t in
                std::iter::once(&r.type_name).chain(r.over.iter().chain(&r.words).map(|(_, t)| t))
            {
                if let TermKind::Symbol(name) = &t.kind {
                    v.types.push((name.clone(), t.span));
                }
            }
            atom(&r.closure, &mut v);
            atom(&r.goal, &mut v);
        }
        for a in &self.appearances {
            atom(&a.fact, &mut v);
        }
        for l in &self.learn {
            atom(&l.fact, &mut v);
            condition_vocabulary(&l.condition, &mut v);
        }
        for r in &self.reports {
            if let Some((f, args)) = parts(&r.action) {
                v.actions.push((f.to_string(), args.len(), r.action.span));
            }
            if let ReportWhen::None(cs) = &r.when {
                for c in cs {
                    if let Sighting::Seen(a) = c {
                        atom(a, &mut v);
                    }
                }
            }
        }
        for m in &self.maps {
            for t in [&m.achieve, &m.provided, &m.meanwhile]
                .into_iter()
                .flatten()
                .chain(&m.within)
            {
                atom(t, &mut v);
            }
            if let Some(s) = &m.search {
                atom(&s.closure, &mut v);
                if let TermKind::Symbol(t) = &s.over.kind {
                    v.types.push((t.clone(), s.over.span));
                }
            }
            for c in &m.conditions {
                condition_vocabulary(c, &mut v);
            }
        }
        v
    }
}

fn condition_vocabulary(c: &Term, v: &mut Vocabulary) {
    match parts(c) {
        Some(("object" | "type", [_, t])) => {
            if let TermKind::Symbol(name) = &t.kind {
                v.types.push((name.clone(), t.span));
            }
        }
        Some(("fact", [a])) => {
            if let Some((f, args)) = parts(a) {
                v.predicates.push((f.to_string(), args.len(), a.span));
            }
        }
        Some(("any", cs)) => cs.iter().for_each(|c| condition_vocabulary(c, v)),
        _ => {}
    }
}
