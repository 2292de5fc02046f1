//! The whole robot: the architecture loop of the paper on one simulated
//! clock.
//!
//! ```text
//! human turn ─▶ dialogue (nl, pragmatics) ─▶ belief changes ─▶ goal manager
//!   ─▶ decisions (ask, say, submit, withdraw, learn, deadline)
//!   ─▶ open-world problem (owq) ─▶ executive: plan, act in the simulator,
//!      observe, update, replan ─▶ reports ─▶ transcript
//! ```
//!
//! A [`Session`] is the robot in its world: `cindy run` plays a
//! scenario's turns through it ([`run`]), `cindy chat` a person's
//! ([`Session::hear_now`], [`Session::advance`]). In a turn the dialogue
//! makes belief changes, the goal manager decides on them, and only then
//! does the robot answer, so it never promises a goal the manager refuses.
//!
//! Human turns arrive at scripted times or right after the robot says
//! something. The executive runs through an [`Interrupting`] world that
//! refuses the next command once a human turn is due, so the robot hears
//! it between two actions (an action is never cut in half), then replans
//! with whatever the turn changed.

pub mod scenario;
mod situation;
pub mod transcript;

pub use scenario::{Expectation, HumanTurn, Scenario, Trigger, parse_scenario};
pub use transcript::{BeliefSign, Entry, EntryKind, Outcome, Transcript};

use crate::diag::Diagnostic;
use crate::dialogue::beliefs::{ChangeKind, EngineBeliefs};
use crate::dialogue::{Dialogue, DialogueKb};
use crate::executive::{ExecConfig, GoalRecord, GoalStatus, StopCause, execute};
use crate::goals::{Context, Decision, GoalManager, GoalMappings, Submission};
use crate::logic::Config;
use crate::nl::discourse::NoMap;
use crate::nl::sem::Sem;
use crate::owq::{
    Domain, Goal, GoalId, GoalSource, Grounder, OpenProblem, OwqgId, problem_from_map,
};
use crate::sim::engine::ItemPlace;
use crate::sim::export::{Knowledge, export, known_map};
use crate::sim::{MapModel, SimConfig, Simulator, load_map};
use crate::source::{FileLoader, LoadError, SourceId, Sources, Span};
use crate::syntax::kb::{LoadOptions, load};
use crate::world::map::KnownMap;
use crate::world::{Command, Observation, Outcome as StepOutcome, Step, Time, World};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Everything a run needs, loaded and checked.
pub struct Prepared {
    /// The scenario.
    pub scenario: Scenario,
    /// The map with the scenario's faults.
    pub model: MapModel,
    /// Lexicon, templates, pragmatic rules.
    pub kb: DialogueKb,
    /// The belief engine with the KB's rules and facts.
    pub beliefs: EngineBeliefs,
    /// The planning domain.
    pub domain: Domain,
    /// How believed goals become planner goals (the KB's `section goals`).
    pub mappings: GoalMappings,
}

/// How a run goes.
#[derive(Clone, Debug, PartialEq)]
pub struct RunConfig {
    /// Record every stage's output as trace entries.
    pub trace: bool,
    /// The executive's (and planner's) configuration.
    pub exec: ExecConfig,
    /// Conclusions below this confidence become questions.
    pub threshold: f64,
}

impl Default for RunConfig {
    fn default() -> RunConfig {
        RunConfig {
            trace: false,
            exec: ExecConfig::default(),
            threshold: 0.5,
        }
    }
}

/// Real time spent per stage of a run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StageTimes {
    /// Loading (KB, map) is measured by the caller; this is the dialogue.
    pub dialogue: Duration,
    /// The goal manager.
    pub goals: Duration,
    /// The executive (planning, acting, updating).
    pub executive: Duration,
    /// Number of planning rounds.
    pub rounds: usize,
}

fn read(
    loader: &dyn FileLoader,
    sources: &mut Sources,
    path: &Path,
    why: &str,
    span: Option<Span>,
) -> Result<(SourceId, String), Diagnostic> {
    match loader.load(path) {
        Ok(text) => Ok((sources.add(path.display().to_string(), text.clone()), text)),
        Err(e) => {
            let reason = match e {
                LoadError::NotFound => "no such file".to_string(),
                LoadError::IsDirectory => "it is a directory".to_string(),
                LoadError::NotUtf8 { offset } => format!("not UTF-8 (bad byte at offset {offset})"),
                LoadError::Io(m) => m,
            };
            let d = Diagnostic::error(
                scenario::codes::E_FILE,
                format!("cannot read the {why} {}: {reason}", path.display()),
            )
            .with_help("paths in a scenario are relative to the scenario file");
            Err(match span {
                Some(s) => d.with_primary(s, "named here"),
                None => d,
            })
        }
    }
}

/// Loads a scenario and everything it names through `loader`.
pub fn prepare(
    path: &Path,
    loader: &dyn FileLoader,
    sources: &mut Sources,
) -> (Option<Prepared>, Vec<Diagnostic>) {
    let (id, text) = match read(loader, sources, path, "scenario", None) {
        Ok(x) => x,
        Err(d) => return (None, vec![d]),
    };
    let (scenario, mut diagnostics) = parse_scenario(&text, id);
    let Some(mut scenario) = scenario else {
        return (None, diagnostics);
    };
    if scenario.name.is_empty() {
        scenario.name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
    }
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let line_of = |needle: &str| {
        text.find(needle)
            .map(|at| Span::new(id, at, at + needle.len()))
    };
    // The map, with the scenario's faults added.
    let map_path = base.join(&scenario.map);
    let model = match read(loader, sources, &map_path, "map", line_of(&scenario.map)) {
        Ok((map_id, map_text)) => {
            let (model, more) = load_map(&map_text, map_id);
            diagnostics.extend(more);
            model.map(|mut m| {
                let (faults, more) = crate::sim::map::parse_faults(&scenario.fault_text, id);
                diagnostics.extend(more);
                crate::sim::model::add_faults(&mut m, &faults, &mut diagnostics);
                m
            })
        }
        Err(d) => {
            diagnostics.push(d);
            None
        }
    };
    // The executive plans with the scenario's own domain file, lowered
    // through the typed task model (the parser requires the line).
    let mut planning_domain = None;
    let mut domain_task = None;
    if let Some(domain) = &scenario.domain {
        planning_domain = match read(
            loader,
            sources,
            &base.join(domain),
            "domain",
            line_of(domain),
        ) {
            Ok((id, text)) => load_planning_domain(&text, id, &mut diagnostics, &mut domain_task),
            Err(d) => {
                diagnostics.push(d);
                None
            }
        };
    }
    let (kb, beliefs, mappings) = load_kb(
        &base.join(&scenario.kb),
        loader,
        sources,
        &mut diagnostics,
        line_of(&scenario.kb),
    );
    // The KB's goal mappings must speak the domain's language.
    if let Some(task) = &domain_task {
        let vocabulary = crate::lint::DomainVocabulary::of_task(task);
        diagnostics.extend(crate::lint::check_mappings(&mappings, &vocabulary));
    }
    crate::diag::sort(&mut diagnostics);
    if diagnostics.iter().any(Diagnostic::is_error) {
        return (None, diagnostics);
    }
    match (model, kb, beliefs, planning_domain) {
        (Some(model), Some(kb), Some(beliefs), Some(domain)) => (
            Some(Prepared {
                scenario,
                model,
                kb,
                beliefs,
                domain,
                mappings,
            }),
            diagnostics,
        ),
        _ => (None, diagnostics),
    }
}

/// The planning domain of a domain file: PDDL → typed task → the
/// open-world planner's domain. Errors are the front end's diagnostics.
fn load_planning_domain(
    text: &str,
    id: SourceId,
    diagnostics: &mut Vec<Diagnostic>,
    typed: &mut Option<crate::pddl::Task>,
) -> Option<Domain> {
    let (task, found) = crate::pddl::load_domain(text, id);
    // Lints of the domain on its own (e.g. predicates only problems use)
    // are `cindy check`'s business; a run reports what stops it.
    diagnostics.extend(found.into_iter().filter(Diagnostic::is_error));
    let task = task?;
    let lowered = crate::owq::from_task(&task);
    *typed = Some(task);
    match lowered {
        Ok((domain, _)) => Some(domain),
        Err(errors) => {
            diagnostics.extend(errors);
            None
        }
    }
}

fn load_kb(
    path: &Path,
    loader: &dyn FileLoader,
    sources: &mut Sources,
    diagnostics: &mut Vec<Diagnostic>,
    span: Option<Span>,
) -> (Option<DialogueKb>, Option<EngineBeliefs>, GoalMappings) {
    let is_file = path.extension().is_some_and(|e| e == "kb");
    let entry: PathBuf = if is_file {
        path.to_path_buf()
    } else {
        path.join("robot.kb")
    };
    if let Err(d) = read(loader, sources, &entry, "knowledge base", span) {
        diagnostics.push(d.with_note("`kb` names a directory with robot.kb, or a .kb file"));
        return (None, None, GoalMappings::default());
    }
    let root = entry.parent().map(Path::to_path_buf).unwrap_or_default();
    let (loaded, more) = load(&[entry], loader, sources, &LoadOptions::with_root(root));
    diagnostics.extend(more);
    let files: Vec<_> = loaded.files.iter().map(|f| &f.ast).collect();
    let (kb, more) = DialogueKb::from_files(&files);
    diagnostics.extend(more);
    let config = Config {
        threshold: EngineBeliefs::kb_threshold(&files).unwrap_or(0.0),
        ..Config::default()
    };
    let (beliefs, more) = EngineBeliefs::from_files(&files, config);
    diagnostics.extend(more);
    let sections: Vec<_> = files
        .iter()
        .flat_map(|f| &f.items)
        .filter_map(|i| match i {
            crate::syntax::kb::ast::Item::Section(s) => Some(s),
            _ => None,
        })
        .collect();
    let (mappings, more) = GoalMappings::load(&sections);
    diagnostics.extend(more);
    (Some(kb), beliefs, mappings)
}

/// A world that refuses the next command once a human turn is due, so the
/// executive stops between two actions and the agent can listen.
pub struct Interrupting<'w> {
    world: &'w mut Simulator,
    until: Option<Time>,
    /// Robot lines that would wake a waiting `after` turn stop the run too.
    wake_on: Vec<String>,
    /// Puts a report term in words (the KB's `say` templates).
    phrase: &'w dyn Fn(&Sem) -> String,
    /// Which steps report what.
    mappings: &'w GoalMappings,
    /// The types of the objects the robot knows, and of those it senses.
    types: BTreeMap<String, String>,
    /// Set when a command was refused.
    pub interrupted: bool,
    /// Progress reports produced by the steps, with their times.
    pub reports: Vec<(f64, String)>,
}

impl World for Interrupting<'_> {
    fn now(&self) -> Time {
        self.world.now()
    }

    fn execute(&mut self, command: &Command) -> Step {
        let due = self.until.is_some_and(|t| self.world.now() >= t);
        let woken = self
            .reports
            .iter()
            .any(|(_, r)| self.wake_on.iter().any(|w| contains(r, w)));
        if due || woken {
            self.interrupted = true;
            let now = self.world.now();
            return Step {
                command: command.clone(),
                start: now,
                end: now,
                outcome: StepOutcome::Rejected {
                    reason: "interrupted: a human turn is due".into(),
                },
                observations: Vec::new(),
            };
        }
        let step = self.world.execute(command);
        for o in &step.observations {
            if let Observation::NewObject { name, type_name } = o {
                self.types.insert(name.clone(), type_name.clone());
            }
        }
        let types = &self.types;
        let type_of = |name: &str| types.get(name).cloned();
        for report in crate::goals::reports(self.mappings, &step, &type_of) {
            self.reports
                .push((step.end.seconds(), (self.phrase)(&report)));
        }
        step
    }

    fn wait_until(&mut self, time: Time) -> Vec<Observation> {
        self.world.wait_until(time)
    }
}

fn contains(text: &str, needle: &str) -> bool {
    text.to_lowercase().contains(&needle.to_lowercase())
}

/// What the agent did with a belief goal: which planner goals and OWQG it
/// became.
#[derive(Clone, Debug, Default)]
struct Submitted {
    goals: Vec<GoalId>,
    owqg: Option<OwqgId>,
}

/// The whole robot in its world, on one simulated clock: `cindy run`
/// plays a scenario's turns through it, `cindy chat` a person's.
pub struct Session<'k> {
    dialogue: Dialogue<'k, EngineBeliefs>,
    goals: GoalManager,
    problem: OpenProblem,
    grounder: Grounder,
    sim: Simulator,
    /// The building as the robot knows it: all cognition sees of the map.
    map: KnownMap,
    /// The robot's name in the planning problem.
    robot: String,
    transcript: Transcript,
    submitted: BTreeMap<String, Submitted>,
    records: BTreeMap<GoalId, GoalRecord>,
    /// Planner goals dropped because the human withdrew their goal.
    withdrawn: Vec<String>,
    deadline: Option<f64>,
    waiting_after: Vec<(usize, HumanTurn)>,
    timed: Vec<(usize, HumanTurn)>,
    due: Vec<HumanTurn>,
    sources: Sources,
    config: RunConfig,
    times: StageTimes,
    dirty: bool,
    /// Set when the goal manager submitted something after the executive
    /// stopped: run it again.
    dirty_again: bool,
    /// The executive stops before a command that would start at or after
    /// this time (`cindy chat` lets time pass in steps).
    horizon: Option<Time>,
    stop: String,
}

/// Runs a prepared scenario; returns the transcript and the real time per
/// stage.
pub fn run(prepared: Prepared, config: &RunConfig) -> (Transcript, StageTimes) {
    let played = play(prepared, config);
    (played.transcript, played.times)
}

/// A finished run with what a view of it needs beyond the transcript: the
/// map, the simulator's hidden history, and each goal's typed record.
pub struct Played {
    /// The transcript.
    pub transcript: Transcript,
    /// Real time per stage.
    pub times: StageTimes,
    /// The map with the scenario's faults.
    pub model: MapModel,
    /// The simulator's events (actions, observations, faults).
    pub trace: Vec<crate::sim::trace::TraceEvent>,
    /// The simulator's hidden state at every change.
    pub history: Vec<crate::sim::engine::State>,
    /// Each planner goal and its final status, in goal order.
    pub goals: Vec<GoalRecord>,
    /// Planner goals dropped because their human withdrew them (lines).
    pub withdrawn: Vec<String>,
}

/// Runs a prepared scenario like [`run`] and keeps the world's history.
pub fn play(prepared: Prepared, config: &RunConfig) -> Played {
    let Prepared {
        scenario,
        model,
        kb,
        beliefs,
        domain,
        mappings,
    } = prepared;
    let mut session = Session::new(&scenario, &model, &kb, beliefs, domain, mappings, config);
    session.script(&scenario.turns);
    session.run(scenario.limit);
    session.finish(&scenario.expect);
    let Session {
        transcript,
        times,
        sim,
        records,
        withdrawn,
        ..
    } = session;
    Played {
        transcript,
        times,
        trace: sim.trace().to_vec(),
        history: sim.history().to_vec(),
        model,
        goals: records.into_values().collect(),
        withdrawn,
    }
}

fn turn_time(t: &HumanTurn) -> Time {
    match t.trigger {
        Trigger::At { at } => at,
        Trigger::After { .. } => Time(0),
    }
}

impl<'k> Session<'k> {
    /// The robot at the start of `scenario`'s world (its map, faults and
    /// seed), with no human turns yet: add the scenario's with
    /// [`Session::script`], or speak with [`Session::hear_now`].
    pub fn new(
        scenario: &Scenario,
        model: &'k MapModel,
        kb: &'k DialogueKb,
        beliefs: EngineBeliefs,
        domain: Domain,
        mappings: GoalMappings,
        config: &RunConfig,
    ) -> Session<'k> {
        let knowledge = Knowledge::of_map(model);
        let problem = problem_from_map(&scenario.name, &domain, &export(model, &knowledge));
        let sim = Simulator::new(
            model.clone(),
            SimConfig {
                seed: scenario.seed,
            },
        );
        let mut dialogue = Dialogue::new(kb, &NoMap, beliefs);
        dialogue.defer_commitments = true;
        Session {
            dialogue,
            goals: GoalManager::new(mappings),
            problem,
            grounder: Grounder::new(domain),
            sim,
            map: known_map(model, &knowledge),
            robot: model.robot.clone(),
            transcript: Transcript {
                scenario: scenario.name.clone(),
                title: scenario.title.clone(),
                ..Transcript::default()
            },
            submitted: BTreeMap::new(),
            records: BTreeMap::new(),
            withdrawn: Vec::new(),
            deadline: None,
            waiting_after: Vec::new(),
            timed: Vec::new(),
            due: Vec::new(),
            sources: Sources::new(),
            config: config.clone(),
            times: StageTimes::default(),
            dirty: false,
            dirty_again: false,
            horizon: None,
            stop: String::new(),
        }
    }

    /// Adds scripted human turns (a scenario's `at` and `after` lines).
    pub fn script(&mut self, turns: &[HumanTurn]) {
        for (k, t) in turns.iter().enumerate() {
            match t.trigger {
                Trigger::At { .. } => self.timed.push((k, t.clone())),
                Trigger::After { .. } => self.waiting_after.push((k, t.clone())),
            }
        }
        self.timed
            .sort_by(|a, b| turn_time(&a.1).cmp(&turn_time(&b.1)).then(a.0.cmp(&b.0)));
    }

    /// The simulated time.
    pub fn now(&self) -> Time {
        self.sim.now()
    }

    /// The transcript so far.
    pub fn transcript(&self) -> &Transcript {
        &self.transcript
    }

    /// Real time spent per stage so far.
    pub fn times(&self) -> &StageTimes {
        &self.times
    }

    /// Whether the robot has something to do (a plan to run or make).
    pub fn busy(&self) -> bool {
        self.dirty
    }

    /// A human turn now: the robot hears it between two actions (it is
    /// between actions whenever this can be called).
    pub fn hear_now(&mut self, speaker: &str, text: &str) {
        let source = self.sources.add("<chat>", text.to_string());
        let turn = HumanTurn {
            trigger: Trigger::At { at: self.now() },
            speaker: speaker.to_string(),
            text: text.to_string(),
            span: Span::new(source, 0, text.len()),
        };
        self.hear(&turn);
    }

    /// Lets simulated time pass until `until`: the robot acts, hears
    /// scripted turns that fall due, and waits when it has nothing to do.
    /// An action under way at `until` runs to its end. Ends, since every
    /// round either acts (the executive's rounds are bounded) or moves the
    /// clock to the next turn or to `until`, in whole milliseconds.
    pub fn advance(&mut self, until: Time) {
        self.horizon = Some(until);
        loop {
            if let Some(turn) = self.next_due() {
                self.hear(&turn);
                continue;
            }
            if self.dirty && self.now() < until {
                let before = (self.now(), self.transcript.entries.len());
                self.act();
                let moved = self.now() > before.0 || self.transcript.entries.len() > before.1;
                if moved {
                    continue;
                }
            }
            if self.now() >= until {
                break;
            }
            let next = self
                .timed
                .first()
                .map_or(until, |(_, t)| turn_time(t).min(until));
            let _ = self.sim.wait_until(next);
        }
        self.horizon = None;
    }

    fn run(&mut self, limit: Time) {
        loop {
            if self.now() > limit {
                self.stop = format!("the time limit of {} s was reached", limit.seconds());
                return;
            }
            if let Some(turn) = self.next_due() {
                self.hear(&turn);
                continue;
            }
            if self.dirty {
                self.act();
                continue;
            }
            match self.timed.first() {
                Some((_, t)) => {
                    let _ = self.sim.wait_until(turn_time(t).min(limit.after(Time(1))));
                }
                None => {
                    if self.stop.is_empty() {
                        self.stop = "nothing left to do and nobody speaks".into();
                    }
                    return;
                }
            }
        }
    }

    /// The next turn to hear now, if any.
    fn next_due(&mut self) -> Option<HumanTurn> {
        if !self.due.is_empty() {
            return Some(self.due.remove(0));
        }
        let now = self.now();
        if self.timed.first().is_some_and(|(_, t)| turn_time(t) <= now) {
            return Some(self.timed.remove(0).1);
        }
        None
    }

    fn say(&mut self, text: String) {
        // `after` turns are heard in file order: only the first waiting one
        // listens, so two turns waiting for the same words take turns.
        let mut woken = Vec::new();
        let mut first = true;
        self.waiting_after.retain(|(_, t)| match &t.trigger {
            _ if !std::mem::replace(&mut first, false) => true,
            Trigger::After { said } if woken.is_empty() && contains(&text, said) => {
                woken.push(t.clone());
                false
            }
            _ => true,
        });
        self.due.extend(woken);
        let now = self.now().seconds();
        self.transcript.push(now, EntryKind::Robot { text });
    }

    fn trace(&mut self, stage: &str, text: String) {
        if self.config.trace {
            let now = self.now().seconds();
            self.transcript.push(
                now,
                EntryKind::Trace {
                    stage: stage.into(),
                    text,
                },
            );
        }
    }

    /// One human turn: the dialogue makes belief changes, the goal manager
    /// decides on them, then the robot answers, so that it announces only
    /// goals the manager accepted.
    fn hear(&mut self, turn: &HumanTurn) {
        let now = self.now().seconds();
        self.transcript.push(
            now,
            EntryKind::Human {
                speaker: turn.speaker.clone(),
                text: turn.text.clone(),
            },
        );
        let started = Instant::now();
        let source = self.sources.add("<turn>", turn.text.clone());
        self.dialogue.situation = self.situation();
        let report = self
            .dialogue
            .hear(&Sem::sym(&turn.speaker), &turn.text, source);
        self.times.dialogue += started.elapsed();
        let mut added = Vec::new();
        let mut removed = Vec::new();
        for s in &report.sentences {
            for c in &s.changes {
                let change = match c.kind {
                    ChangeKind::Added => {
                        added.push(c.fact.clone());
                        BeliefSign::Added
                    }
                    ChangeKind::Removed => {
                        removed.push(c.fact.clone());
                        BeliefSign::Removed
                    }
                    ChangeKind::Changed => BeliefSign::Changed,
                };
                if self.config.trace {
                    let (fact, confidence) = (c.fact.to_string(), c.confidence.clone());
                    self.transcript.push(
                        now,
                        EntryKind::Belief {
                            change,
                            fact,
                            confidence,
                        },
                    );
                }
            }
        }
        let started = Instant::now();
        self.goals.observe(&added, &removed);
        let decisions = self.consult(GoalManager::decide);
        let learned = decisions
            .iter()
            .any(|d| matches!(d, Decision::Learn { .. }));
        let mut spoken = Vec::new();
        for d in decisions {
            self.apply(d, &mut spoken);
        }
        // A goal of the robot's that no mapping covers is not planned for:
        // say so, rather than let "Okay." pass for a promise.
        let unmapped: Vec<Sem> = added
            .iter()
            .filter(|g| self.unmapped_own_goal(g))
            .cloned()
            .collect();
        for goal in unmapped {
            let refusal = Sem::app("refused", vec![goal, Sem::sym("no_mapping")]);
            spoken.extend(self.dialogue.say(&refusal));
        }
        // What the turn taught (where someone is) may complete a goal the
        // manager was holding back: decide on it now, before the next plan.
        if learned {
            for d in self.consult(GoalManager::after_execution) {
                self.apply(d, &mut spoken);
            }
        }
        self.times.goals += started.elapsed();
        if let Some(line) = report.parts.line_with(&spoken) {
            self.say(line);
        }
    }

    /// Whether `belief` is `goal(self, G, _)` with a form no goal mapping
    /// covers.
    fn unmapped_own_goal(&self, belief: &Sem) -> bool {
        matches!(belief.functor(), Some(("goal", [me, wanted, _]))
            if me.as_sym() == Some("self")
                && wanted
                    .functor()
                    .is_some_and(|(f, args)| !self.goals.mappings().covers(f, args.len())))
    }

    /// Asks the goal manager (`decide` or `after_execution`) with the
    /// world as it stands.
    fn consult(
        &mut self,
        ask: fn(&mut GoalManager, &Context<'_>) -> Vec<Decision>,
    ) -> Vec<Decision> {
        let ctx = Context {
            map: &self.map,
            robot: &self.robot,
            problem: &self.problem,
            now: self.sim.now().seconds(),
        };
        ask(&mut self.goals, &ctx)
    }

    /// Applies one decision; what the robot is to say is added to `spoken`.
    fn apply(&mut self, decision: Decision, spoken: &mut Vec<String>) {
        let now = self.now().seconds();
        if !matches!(
            decision,
            Decision::Ask(_) | Decision::Say(_) | Decision::Commit(_)
        ) {
            self.transcript.push(
                now,
                EntryKind::Goal {
                    text: decision.to_string(),
                },
            );
        }
        match decision {
            Decision::Ask(q) => spoken.extend(self.dialogue.ask(&q)),
            // A goal with no `say` template is taken on silently.
            Decision::Commit(goal) => spoken.extend(self.dialogue.say(&goal)),
            Decision::Say(term) => {
                let text = self.dialogue.say(&term);
                spoken.push(text.unwrap_or_else(|| format!("({term})")));
            }
            Decision::Submit { key, submission } => self.submit(&key, submission),
            Decision::Withdraw { key } => {
                if let Some(s) = self.submitted.remove(&key.to_string()) {
                    self.withdraw(&s);
                    self.dirty = true;
                }
            }
            Decision::Learn { fact, replaces } => {
                self.problem.replace_facts(&replaces, fact);
                self.dirty = true;
            }
            Decision::Deadline(at) => {
                self.deadline = Some(at);
                self.problem.set_deadline_everywhere(Some(at));
                self.dirty = true;
            }
            Decision::Declare { name, parent } => self.problem.add_type(&name, &parent),
        }
    }

    fn submit(&mut self, key: &Sem, submission: Submission) {
        let mut entry = Submitted::default();
        match submission {
            Submission::Goal {
                atom,
                reward,
                replaces,
            } => {
                // A handover supersedes the fetch goal on the same item.
                if let Some(stage) = &replaces {
                    for id in self.problem.goals_on(stage) {
                        self.problem.remove_goal(id);
                        self.records.remove(&id);
                    }
                }
                let id = self.problem.add_goal(Goal {
                    formula: crate::owq::GoalFormula::atom(&atom),
                    reward: Some(reward),
                    deadline: self.deadline,
                    source: GoalSource::Given,
                });
                entry.goals.push(id);
            }
            Submission::Owqg(mut o) => {
                for g in &mut o.goals {
                    g.deadline = self.deadline;
                }
                entry.owqg = Some(self.problem.submit_owqg(o));
            }
        }
        let slot = self.submitted.entry(key.to_string()).or_default();
        slot.goals.extend(entry.goals);
        slot.owqg = slot.owqg.or(entry.owqg);
        self.dirty = true;
        self.dirty_again = true;
    }

    /// Drops every planner goal, runtime object and OWQG goal a belief
    /// goal became; the next planning round no longer pursues them.
    fn withdraw(&mut self, s: &Submitted) {
        for id in &s.goals {
            self.problem.remove_goal(*id);
        }
        if let Some(k) = s.owqg {
            self.problem.withdraw_owqg(k, "the goal was withdrawn");
        }
        // Goals the executive was pursuing and the problem no longer has
        // end as withdrawn, not as still pursued.
        let gone: Vec<GoalId> = self
            .records
            .iter()
            .filter(|(id, r)| {
                !self.problem.goals.contains_key(id) && matches!(r.status, GoalStatus::Pursuing)
            })
            .map(|(id, _)| *id)
            .collect();
        for id in gone {
            if let Some(r) = self.records.remove(&id) {
                let reward = r
                    .reward
                    .map_or_else(|| "hard".to_string(), |x| x.to_string());
                self.withdrawn
                    .push(format!("{} [{reward}]: withdrawn", r.goal));
            }
        }
    }

    /// Runs the executive until it is done or a human turn is due.
    fn act(&mut self) {
        let next_turn = self.timed.first().map(|(_, t)| turn_time(t));
        let until = match (next_turn, self.horizon) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        let wake_on: Vec<String> = self
            .waiting_after
            .iter()
            .take(1)
            .filter_map(|(_, t)| match &t.trigger {
                Trigger::After { said } => Some(said.clone()),
                Trigger::At { .. } => None,
            })
            .collect();
        self.dirty_again = false;
        let started = Instant::now();
        let dialogue = &self.dialogue;
        let phrase = |term: &Sem| dialogue.phrase(term).unwrap_or_else(|| format!("({term})"));
        let mut world = Interrupting {
            world: &mut self.sim,
            until,
            wake_on,
            phrase: &phrase,
            mappings: self.goals.mappings(),
            types: self
                .problem
                .objects
                .iter()
                .map(|(n, o)| (n.clone(), o.type_name.clone()))
                .collect(),
            interrupted: false,
            reports: Vec::new(),
        };
        let execution = execute(
            &mut world,
            &mut self.grounder,
            &mut self.problem,
            &self.config.exec,
        );
        let interrupted = world.interrupted;
        let mut reports = std::mem::take(&mut world.reports);
        self.times.executive += started.elapsed();
        self.times.rounds += execution.rounds.len();
        for event in &execution.events {
            self.record(event, &mut reports);
        }
        for (time, text) in reports {
            self.say_at(time, text);
        }
        for (id, r) in execution.goals {
            self.records.insert(id, r);
        }
        let decisions = self.consult(GoalManager::after_execution);
        let mut spoken = Vec::new();
        for d in decisions {
            self.apply(d, &mut spoken);
        }
        if !spoken.is_empty() {
            self.say(spoken.join(" "));
        }
        if !interrupted && !self.dirty_again {
            self.dirty = false;
            self.stop = execution.stop.to_string();
            if let StopCause::Rejected { reason, .. } = &execution.stop {
                self.trace("executive", reason.clone());
            }
        }
    }

    /// Adds an executive event to the transcript, and the reports due
    /// before it.
    fn record(&mut self, event: &crate::executive::Event, reports: &mut Vec<(f64, String)>) {
        use crate::executive::Event;
        let (time, kind) = match event {
            Event::Plan {
                at,
                reason,
                steps,
                skipped,
                from,
                ..
            } => (
                at.seconds(),
                EntryKind::Plan {
                    reason: reason.to_string(),
                    steps: steps.clone(),
                    skipped: skipped.clone(),
                    from: from.map(Time::seconds),
                },
            ),
            Event::Result {
                at,
                command,
                outcome,
                observations,
            } => {
                if outcome.starts_with("rejected: interrupted") {
                    return;
                }
                (
                    at.seconds(),
                    EntryKind::Action {
                        command: command.clone(),
                        outcome: outcome.clone(),
                        observations: observations.clone(),
                    },
                )
            }
            Event::Update { at, changes } => {
                let text = changes.join("; ");
                if self.config.trace {
                    (
                        at.seconds(),
                        EntryKind::Trace {
                            stage: "update".into(),
                            text,
                        },
                    )
                } else {
                    return;
                }
            }
            Event::Dispatch { .. } | Event::Stop { .. } => return,
        };
        while reports.first().is_some_and(|(t, _)| *t <= time + 1e-9) {
            let (t, text) = reports.remove(0);
            self.say_at(t, text);
        }
        self.transcript.push(time, kind);
    }

    fn say_at(&mut self, time: f64, text: String) {
        let before = self.transcript.entries.len();
        self.say(text);
        if let Some(e) = self.transcript.entries.get_mut(before) {
            e.time = time;
        }
    }

    /// The world as it stands: where the robot is, who has what, each
    /// planner goal's status, and which of `expect` fail.
    pub fn outcome(&self, expect: &[Expectation]) -> Outcome {
        let state = self.sim.state();
        let model = self.sim.model();
        let mut holdings = Vec::new();
        for (k, place) in state.items.iter().enumerate() {
            let name = &model.items[k].name;
            match place {
                ItemPlace::With(h) => holdings.push(format!("{} has {name}", model.humans[*h].0)),
                ItemPlace::Held => holdings.push(format!("{} holds {name}", model.robot)),
                ItemPlace::At(_) | ItemPlace::Gone => {}
            }
        }
        let said: Vec<&str> = self.transcript.robot_lines().collect();
        let mut failed = Vec::new();
        for e in expect {
            let ok = match e {
                Expectation::Has { human, item } => {
                    holdings.contains(&format!("{human} has {item}"))
                }
                Expectation::NobodyHas { item } => !holdings
                    .iter()
                    .any(|h| h.ends_with(&format!(" has {item}"))),
                Expectation::Said { text } => said.iter().any(|s| contains(s, text)),
                Expectation::NotSaid { text } => !said.iter().any(|s| contains(s, text)),
            };
            if !ok {
                failed.push(e.to_string());
            }
        }
        Outcome {
            goals: self
                .records
                .values()
                .map(ToString::to_string)
                .chain(self.withdrawn.iter().cloned())
                .collect(),
            holdings,
            robot_at: model.location_name(state.robot_at).to_string(),
            end: self.now().seconds(),
            stop: self.stop.clone(),
            failed_expectations: failed,
        }
    }

    /// Ends the run: the transcript gets its outcome.
    pub fn finish(&mut self, expect: &[Expectation]) {
        self.transcript.outcome = self.outcome(expect);
    }
}
