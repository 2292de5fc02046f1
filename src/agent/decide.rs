//! One human turn and what the goal manager makes of it: the dialogue's
//! belief changes go to the goal manager, and its decisions are applied to
//! the open-world problem (through owq's named operations) and to what the
//! robot says.

use super::{EntryKind, HumanTurn, Session};
use crate::dialogue::beliefs::ChangeKind;
use crate::executive::{GoalRecord, GoalStatus};
use crate::goals::{BeliefKey, Context, Decision, GoalManager, Submission};
use crate::nl::sem::Sem;
use crate::owq::{Goal, GoalFormula, GoalId, GoalSource, OwqgId};
use crate::world::World;
use std::collections::BTreeMap;
use std::time::Instant;

use super::transcript::BeliefSign;

/// What the agent did with a belief goal: which planner goals and OWQG it
/// became.
#[derive(Clone, Debug, Default)]
pub(super) struct Submitted {
    pub(super) goals: Vec<GoalId>,
    pub(super) owqg: Option<OwqgId>,
    /// The OWQG that senses for a place the search needs first (the room
    /// at the end of the hallway).
    pub(super) referent: Option<OwqgId>,
}

/// What the robot has asked the planner for, and how it went.
#[derive(Clone, Debug, Default)]
pub(super) struct Ledger {
    /// Per belief goal, what it became.
    pub(super) submitted: BTreeMap<BeliefKey, Submitted>,
    /// Each planner goal's latest status from the executive.
    pub(super) records: BTreeMap<GoalId, GoalRecord>,
    /// Planner goals dropped because the human withdrew their goal.
    pub(super) withdrawn: Vec<String>,
    /// The deadline every goal has (seconds), once one is set.
    pub(super) deadline: Option<f64>,
    /// The last way the world made a command fail (a blocked door, a
    /// person not there): the reason a goal that became unreachable gives.
    pub(super) last_failure: Option<crate::world::Failure>,
    /// Belief goals whose arrival was said ("I am in room 3 now.").
    pub(super) announced: std::collections::BTreeSet<BeliefKey>,
}

impl<W: World> Session<'_, W> {
    /// One human turn: the dialogue makes belief changes, the goal manager
    /// decides on them, then the robot answers, so that it announces only
    /// goals the manager accepted.
    pub(super) fn hear(&mut self, turn: &HumanTurn) {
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
        // After the withdrawals: "Stop." ends a pause with nothing to go on with.
        let paused = self.pause_changes(&added, &removed);
        spoken.extend(paused);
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

    /// Whether `term` is `withdrawn(G)` for a goal G already reached.
    fn says_reached_withdrawn(&self, term: &Sem) -> bool {
        matches!(term.functor(), Some(("withdrawn", [goal])) if self.reached(&BeliefKey::from(goal)))
    }

    /// Whether `belief` is `goal(self, G, _)` with a form neither a goal
    /// mapping nor the goal manager itself takes.
    fn unmapped_own_goal(&self, belief: &Sem) -> bool {
        !super::control::is_pause(belief)
            && matches!(belief.functor(), Some(("goal", [me, wanted, _]))
            if me.as_sym() == Some("self")
                && wanted
                    .functor()
                    .is_some_and(|(f, args)| {
                        !self.goals.mappings().covers(f, args.len())
                            && !crate::goals::is_manager_form(f, args.len())
                    }))
    }

    /// Asks the goal manager (`decide` or `after_execution`) with the
    /// world as the robot knows it.
    pub(super) fn consult(
        &mut self,
        ask: fn(&mut GoalManager, &Context<'_>) -> Vec<Decision>,
    ) -> Vec<Decision> {
        let ctx = Context {
            map: &self.map,
            robot: &self.robot,
            problem: &self.problem,
            now: self.world.now().seconds(),
        };
        ask(&mut self.goals, &ctx)
    }

    /// Applies one decision; what the robot is to say is added to `spoken`.
    pub(super) fn apply(&mut self, decision: Decision, spoken: &mut Vec<String>) {
        let now = self.now().seconds();
        if !matches!(
            decision,
            Decision::Ask(_) | Decision::AskAgain(_) | Decision::Say(_) | Decision::Commit(_)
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
            Decision::AskAgain(q) => spoken.extend(self.dialogue.ask_again(&q)),
            // A goal with no `say` template is taken on silently.
            Decision::Commit(goal) => spoken.extend(self.dialogue.say(&goal)),
            // A goal already reached is not given up when it is dropped.
            Decision::Say(term) if self.says_reached_withdrawn(&term) => {}
            Decision::Say(term) => {
                let text = self.dialogue.say(&term);
                spoken.push(text.unwrap_or_else(|| format!("({term})")));
            }
            Decision::Submit { key, submission } => self.submit(&key, submission),
            Decision::Withdraw { key } => {
                if let Some(s) = self.ledger.submitted.remove(&BeliefKey::from(&key)) {
                    self.withdraw(&s);
                    self.progress.dirty = true;
                }
            }
            Decision::Learn { fact, replaces } => {
                self.problem.replace_facts(&replaces, fact);
                self.progress.dirty = true;
            }
            Decision::Deadline(at) => {
                self.ledger.deadline = Some(at);
                self.problem.set_deadline_everywhere(Some(at));
                self.progress.dirty = true;
            }
            Decision::Declare { name, parent } => self.problem.add_type(&name, &parent),
            Decision::Object { name, type_name } => {
                if !self.problem.objects.contains_key(&name) {
                    self.problem
                        .add_object(&name, &type_name, crate::owq::Origin::Known);
                }
            }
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
                        self.ledger.records.remove(&id);
                    }
                }
                let id = self.problem.add_goal(Goal {
                    formula: GoalFormula::atom(&atom),
                    reward: Some(reward),
                    deadline: self.ledger.deadline,
                    source: GoalSource::Given,
                });
                entry.goals.push(id);
            }
            Submission::Referent { mut find, then } => {
                for g in &mut find.goals {
                    g.deadline = self.ledger.deadline;
                }
                entry.referent = Some(self.problem.submit_owqg(*find));
                self.submit_owqg(key, *then, &mut entry);
            }
            Submission::Owqg(o) => self.submit_owqg(key, o, &mut entry),
        }
        let slot = self
            .ledger
            .submitted
            .entry(BeliefKey::from(key))
            .or_default();
        slot.goals.extend(entry.goals);
        slot.owqg = slot.owqg.or(entry.owqg);
        slot.referent = slot.referent.or(entry.referent);
        self.progress.dirty = true;
        self.progress.dirty_again = true;
    }

    /// Submits a goal's OWQG; a new search for the same goal replaces the
    /// old one.
    fn submit_owqg(&mut self, key: &Sem, mut o: crate::owq::Owqg, entry: &mut Submitted) {
        for g in &mut o.goals {
            g.deadline = self.ledger.deadline;
        }
        // A new search for the same goal (wider, after a hint proved
        // wrong) replaces the old one and does not look again where the
        // old one found nothing.
        let before = self
            .ledger
            .submitted
            .get_mut(&BeliefKey::from(key))
            .and_then(|s| s.owqg.take());
        let id = self.problem.submit_owqg(o);
        if let Some(old) = before {
            let searched = self.problem.owqg_progress(old).empty;
            self.problem
                .withdraw_owqg(old, "a wider search replaces it");
            self.problem.skip_searched(id, &searched);
        }
        entry.owqg = Some(id);
    }

    /// Drops every planner goal, runtime object and OWQG goal a belief
    /// goal became; the next planning round no longer pursues them.
    fn withdraw(&mut self, s: &Submitted) {
        for id in &s.goals {
            self.problem.remove_goal(*id);
        }
        for k in s.owqg.iter().chain(&s.referent) {
            self.problem.withdraw_owqg(*k, "the goal was withdrawn");
        }
        // Goals the executive was pursuing and the problem no longer has
        // end as withdrawn, not as still pursued.
        let gone: Vec<GoalId> = self
            .ledger
            .records
            .iter()
            .filter(|(id, r)| {
                !self.problem.goals.contains_key(id) && matches!(r.status, GoalStatus::Pursuing)
            })
            .map(|(id, _)| *id)
            .collect();
        for id in gone {
            if let Some(r) = self.ledger.records.remove(&id) {
                let reward = r
                    .reward
                    .map_or_else(|| "hard".to_string(), |x| x.to_string());
                self.ledger
                    .withdrawn
                    .push(format!("{} [{reward}]: withdrawn", r.goal));
            }
        }
    }
}
