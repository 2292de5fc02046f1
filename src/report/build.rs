//! Builds a [`Report`] from what each command already has: a played
//! scenario ([`crate::play::Played`]), an executive run
//! ([`crate::executive::Execution`]) or a plan ([`crate::planner::FoundPlan`]).

use super::{
    ActionBar, ChatLine, GoalView, KnowledgeEvent, KnowledgeSource, Marker, PlanBar, PlanRound,
    Report, ReportKind, StatusKind,
};
use crate::agent::EntryKind;
use crate::executive::{Event, Execution, GoalRecord, GoalStatus};
use crate::planner::FoundPlan;
use crate::planner::psp::SkippedGoal;
use crate::play::Played;
use crate::sim::trace::EventKind;
use crate::source::SourceId;
use crate::world::Time;

/// Two steps closer than this in time are one moment (the planner's
/// ε-separation is 0.001 s).
const EPSILON: f64 = 1e-6;

/// The report of a scenario run: dialogue, beliefs, plans, actions, the
/// map with everyone's paths and the hidden truth.
pub fn from_run(played: &Played) -> Report {
    let transcript = &played.transcript;
    let robot = &played.model.robot;
    let mut report = empty(
        ReportKind::Run,
        format!("{}: {}", transcript.scenario, transcript.title),
    );
    let mut starts = action_starts(played);
    for entry in &transcript.entries {
        let time = entry.time;
        match &entry.kind {
            EntryKind::Human { speaker, text } => report.chat.push(ChatLine {
                time,
                speaker: speaker.clone(),
                robot: false,
                text: text.clone(),
            }),
            EntryKind::Robot { text } => report.chat.push(ChatLine {
                time,
                speaker: robot.clone(),
                robot: true,
                text: text.clone(),
            }),
            EntryKind::Goal { text } => {
                report
                    .knowledge
                    .push(known(time, KnowledgeSource::Goal, text.clone()))
            }
            EntryKind::Belief {
                change,
                fact,
                confidence,
            } => report.knowledge.push(KnowledgeEvent {
                time,
                source: KnowledgeSource::Belief,
                change: Some(*change),
                text: fact.clone(),
                confidence: Some(confidence.clone()),
            }),
            EntryKind::Trace { stage, text } if stage == "update" => {
                report
                    .knowledge
                    .push(known(time, KnowledgeSource::Update, text.clone()))
            }
            EntryKind::Trace { .. } => {}
            EntryKind::Plan {
                reason,
                steps,
                skipped,
                from,
            } => {
                let round = report.plans.len() + 1;
                let origin = from.unwrap_or(time);
                report
                    .plans
                    .push(plan_round(time, origin, round, reason, steps, skipped));
            }
            EntryKind::Action {
                command,
                outcome,
                observations,
            } => {
                let start = starts.take(command).unwrap_or(time);
                push_action(&mut report, start, time, command, outcome, observations);
            }
        }
    }
    for event in &played.trace {
        if let EventKind::Fault { description } = &event.kind {
            report.faults.push(Marker {
                time: event.time,
                text: description.clone(),
            });
        }
    }
    report.goals = played.goals.iter().map(goal_view).collect();
    report.goals.extend(played.withdrawn.iter().map(|line| {
        let (goal, reward) = split_withdrawn(line);
        GoalView {
            goal,
            reward,
            status: StatusKind::Withdrawn,
            at: None,
            reason: Some("the human withdrew it".into()),
        }
    }));
    report.stop = transcript.outcome.stop.clone();
    report.map = Some(super::map::view(&played.model, &played.history));
    finish(report, transcript.outcome.end)
}

/// The report of `cindy execute`: plans, actions, sensing, updates and
/// goal statuses (no map: the world is an observation file).
pub fn from_execution(title: &str, run: &Execution) -> Report {
    let mut report = empty(ReportKind::Execute, title.to_string());
    let mut dispatched: Vec<(String, f64)> = Vec::new();
    let mut end = 0.0f64;
    for event in &run.events {
        match event {
            Event::Plan {
                at,
                round,
                reason,
                steps,
                skipped,
                from,
                ..
            } => {
                let origin = from.unwrap_or(*at).seconds();
                report.plans.push(plan_round(
                    at.seconds(),
                    origin,
                    *round,
                    &reason.to_string(),
                    steps,
                    skipped,
                ));
            }
            Event::Dispatch { at, command } => {
                dispatched.push((command.to_string(), at.seconds()));
            }
            Event::Result {
                at,
                command,
                outcome,
                observations,
            } => {
                let command = command.to_string();
                let start = dispatched
                    .iter()
                    .rposition(|(c, _)| *c == command)
                    .map(|k| dispatched.remove(k).1)
                    .unwrap_or(at.seconds());
                let observations: Vec<String> =
                    observations.iter().map(ToString::to_string).collect();
                push_action(
                    &mut report,
                    start,
                    at.seconds(),
                    &command,
                    &outcome.to_string(),
                    &observations,
                );
            }
            Event::Update { at, changes } => {
                for c in changes {
                    report
                        .knowledge
                        .push(known(at.seconds(), KnowledgeSource::Update, c.clone()));
                }
            }
            Event::Stop { at, cause } => {
                end = end.max(at.seconds());
                report.stop = cause.to_string();
            }
        }
    }
    report.goals = run.goals.values().map(goal_view).collect();
    finish(report, end)
}

/// The report of `cindy plan`: the plan as a Gantt chart, one lane per
/// concurrently running action, with its makespan and skipped soft goals.
pub fn from_plan(title: &str, found: &FoundPlan, skipped: &[SkippedGoal], stop: &str) -> Report {
    let mut report = empty(ReportKind::Plan, title.to_string());
    let steps: Vec<(f64, f64, String)> = found
        .plan
        .steps
        .iter()
        .map(|s| (s.time, s.duration.unwrap_or(0.0), s.name.clone()))
        .collect();
    report.plans.push(PlanRound {
        time: 0.0,
        round: 1,
        reason: "plan".into(),
        steps: in_lanes(steps),
        skipped: skipped
            .iter()
            .map(|s| format!("{} [{}]: {}", s.name, s.reward, s.reason))
            .collect(),
    });
    report.goals = skipped
        .iter()
        .map(|s| GoalView {
            goal: s.name.clone(),
            reward: Some(s.reward),
            status: StatusKind::Skipped,
            at: None,
            reason: Some(s.reason.to_string()),
        })
        .collect();
    report.makespan = Some(found.value.makespan);
    report.stop = stop.to_string();
    finish(report, found.value.makespan)
}

fn empty(kind: ReportKind, title: String) -> Report {
    Report {
        kind,
        title,
        end: 0.0,
        map: None,
        chat: Vec::new(),
        actions: Vec::new(),
        plans: Vec::new(),
        knowledge: Vec::new(),
        faults: Vec::new(),
        goals: Vec::new(),
        stop: String::new(),
        makespan: None,
        concurrency: 0,
    }
}

/// The time line ends at the last thing that happened, and never before
/// `end`.
fn finish(mut report: Report, end: f64) -> Report {
    let mut last = end;
    for a in &report.actions {
        last = last.max(a.end);
    }
    for p in &report.plans {
        for s in &p.steps {
            last = last.max(s.start + s.duration);
        }
    }
    report.end = last;
    report.concurrency = report
        .plans
        .iter()
        .flat_map(|p| p.steps.iter().map(|s| s.lane + 1))
        .max()
        .unwrap_or(0);
    report
}

fn known(time: f64, source: KnowledgeSource, text: String) -> KnowledgeEvent {
    KnowledgeEvent {
        time,
        source,
        change: None,
        text,
        confidence: None,
    }
}

fn push_action(
    report: &mut Report,
    start: f64,
    end: f64,
    command: &str,
    outcome: &str,
    observations: &[String],
) {
    for o in observations {
        report
            .knowledge
            .push(known(end, KnowledgeSource::Sensed, o.clone()));
    }
    report.actions.push(ActionBar {
        start,
        end,
        command: command.to_string(),
        outcome: outcome.to_string(),
        ok: outcome == crate::world::Outcome::Succeeded.to_string(),
        observations: observations.to_vec(),
    });
}

/// A round's steps (IPC lines, times relative to `origin`) on the run's
/// clock.
fn plan_round(
    time: f64,
    origin: f64,
    round: usize,
    reason: &str,
    steps: &[String],
    skipped: &[String],
) -> PlanRound {
    let (plan, _) = crate::syntax::plan::parse_plan(&steps.join("\n"), SourceId(0));
    let steps = plan
        .steps
        .iter()
        .map(|s| {
            (
                origin + s.start,
                s.duration.unwrap_or(0.0),
                s.action_text().trim_matches(['(', ')']).to_string(),
            )
        })
        .collect();
    PlanRound {
        time,
        round,
        reason: reason.to_string(),
        steps: in_lanes(steps),
        skipped: skipped.to_vec(),
    }
}

/// Puts each step in the first lane free at its start (steps sorted by
/// start): the number of lanes is the most steps running at once.
fn in_lanes(mut steps: Vec<(f64, f64, String)>) -> Vec<PlanBar> {
    steps.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut lane_ends: Vec<f64> = Vec::new();
    steps
        .into_iter()
        .map(|(start, duration, action)| {
            let lane = match lane_ends.iter().position(|&e| e <= start + EPSILON) {
                Some(k) => k,
                None => {
                    lane_ends.push(0.0);
                    lane_ends.len() - 1
                }
            };
            lane_ends[lane] = start + duration;
            PlanBar {
                start,
                duration,
                action,
                lane,
            }
        })
        .collect()
}

/// The simulator's start times of the robot's actions, matched in order
/// to the transcript's results (which carry only the end).
struct Starts(Vec<(String, f64)>);

impl Starts {
    fn take(&mut self, command: &str) -> Option<f64> {
        let k = self.0.iter().position(|(c, _)| c == command)?;
        let drained: Vec<_> = self.0.drain(..=k).collect();
        drained.last().map(|(_, t)| *t)
    }
}

fn action_starts(played: &Played) -> Starts {
    Starts(
        played
            .trace
            .iter()
            .filter_map(|e| match &e.kind {
                EventKind::Start { command, .. } => Some((command.clone(), e.time)),
                _ => None,
            })
            .collect(),
    )
}

fn goal_view(record: &GoalRecord) -> GoalView {
    let (status, at, reason) = match &record.status {
        GoalStatus::Achieved { at } => (StatusKind::Achieved, Some(*at), None),
        GoalStatus::Pursuing => (StatusKind::Pursuing, None, None),
        GoalStatus::Skipped { cause } => (StatusKind::Skipped, None, Some(cause.to_string())),
        GoalStatus::Failed { reason } => (StatusKind::Failed, None, Some(reason.clone())),
        GoalStatus::Dropped { at } => (StatusKind::Dropped, Some(*at), None),
        GoalStatus::Replaced { .. } => {
            (StatusKind::Replaced, None, Some(record.status.to_string()))
        }
    };
    GoalView {
        goal: record.goal.to_string(),
        reward: record.reward,
        status,
        at: at.map(Time::seconds),
        reason,
    }
}

/// `(has cmdrZ medkit!1) [200]: withdrawn` → the goal and its reward.
fn split_withdrawn(line: &str) -> (String, Option<f64>) {
    let body = line.strip_suffix(": withdrawn").unwrap_or(line);
    match body.rsplit_once(" [") {
        Some((goal, reward)) => (goal.to_string(), reward.trim_end_matches(']').parse().ok()),
        None => (body.to_string(), None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlapping_steps_get_their_own_lanes() {
        let bars = in_lanes(vec![
            (0.0, 4.0, "a".into()),
            (1.0, 2.0, "b".into()),
            (3.0, 1.0, "c".into()),
            (4.0, 1.0, "d".into()),
        ]);
        let lanes: Vec<usize> = bars.iter().map(|b| b.lane).collect();
        assert_eq!(lanes, [0, 1, 1, 0]);
    }

    #[test]
    fn a_withdrawn_line_splits_into_goal_and_reward() {
        assert_eq!(
            split_withdrawn("(has cmdrZ mk1) [200]: withdrawn"),
            ("(has cmdrZ mk1)".to_string(), Some(200.0))
        );
        assert_eq!(
            split_withdrawn("(has cmdrZ mk1) [hard]: withdrawn"),
            ("(has cmdrZ mk1)".to_string(), None)
        );
    }
}
