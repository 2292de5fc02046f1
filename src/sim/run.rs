//! Running a plan open-loop: every step at its start time (or as soon as the
//! robot is free, if an earlier step ran long), whatever the outcomes, with
//! renderings at fixed intervals of simulated time.

use super::engine::{Simulator, State};
use super::render;
use crate::syntax::plan::Plan;
use crate::world::{Command, Outcome, Step, Time, World};

/// The state of the world at one rendered moment.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// When.
    pub time: Time,
    /// The hidden world and the robot's view of it.
    pub state: State,
}

/// What an open-loop run did.
#[derive(Clone, Debug, PartialEq)]
pub struct RunReport {
    /// Every executed step, in order.
    pub steps: Vec<Step>,
    /// Moments rendered: time 0, every `render_every`, and the end.
    pub frames: Vec<Frame>,
    /// Steps that failed or were rejected.
    pub failures: usize,
}

/// Runs `plan` in `sim` open-loop. With `render_every`, a frame is taken at
/// every multiple of it (a moment inside an action shows the state when the
/// action started, with the action named as running).
pub fn run_plan(sim: &mut Simulator, plan: &Plan, render_every: Option<Time>) -> RunReport {
    let mut steps_in_order: Vec<_> = plan.steps.iter().collect();
    steps_in_order.sort_by_key(|s| Time::from_seconds(s.start));
    let mut frames = vec![frame(sim)];
    let mut next_frame = render_every.filter(|t| t.0 > 0);
    let mut report_steps = Vec::new();
    let mut failures = 0;
    for step in steps_in_order {
        let start = Time::from_seconds(step.start).max(sim.now());
        take_frames_until(sim, start, render_every, &mut next_frame, &mut frames, None);
        sim.wait_until(start);
        let command = Command {
            name: step.name.text.to_ascii_lowercase(),
            args: step.args.iter().map(|a| a.text.clone()).collect(),
        };
        let before = sim.state().clone();
        let done = sim.execute(&command);
        if !matches!(done.outcome, Outcome::Succeeded) {
            failures += 1;
        }
        let mut running = before;
        running.running = Some(command);
        take_frames_until(
            sim,
            done.end,
            render_every,
            &mut next_frame,
            &mut frames,
            Some(&running),
        );
        report_steps.push(done);
    }
    if frames
        .last()
        .is_none_or(|f| f.time != sim.now() || f.state != *sim.state())
    {
        frames.push(frame(sim));
    }
    RunReport {
        steps: report_steps,
        frames,
        failures,
    }
}

fn frame(sim: &Simulator) -> Frame {
    Frame {
        time: sim.now(),
        state: sim.state().clone(),
    }
}

/// Frames for every multiple of `every` strictly before `until` (idle
/// moments advance the world; moments inside an action use `during`).
fn take_frames_until(
    sim: &mut Simulator,
    until: Time,
    every: Option<Time>,
    next: &mut Option<Time>,
    frames: &mut Vec<Frame>,
    during: Option<&State>,
) {
    let Some(every) = every.filter(|t| t.0 > 0) else {
        return;
    };
    while let Some(at) = *next {
        if at >= until {
            break;
        }
        let state = match during {
            Some(s) => State {
                now: at,
                ..s.clone()
            },
            None => {
                sim.wait_until(at);
                sim.state().clone()
            }
        };
        frames.push(Frame { time: at, state });
        *next = Some(at.after(every));
    }
}

impl RunReport {
    /// Every frame rendered as ASCII, separated by blank lines.
    pub fn ascii_frames(&self, sim: &Simulator) -> String {
        self.frames
            .iter()
            .map(|f| render::ascii(sim.model(), &f.state))
            .collect::<Vec<_>>()
            .join("\n")
    }
}

/// Warns about plan steps the simulator will reject (an action the domain
/// lacks, the wrong number of arguments, an argument the world does not have
/// or of the wrong type), pointing into the plan file. Runtime objects such
/// as `medkit!1` are accepted where a sensing action looks for them.
pub fn check_plan(
    model: &super::MapModel,
    domain: &crate::pddl::Task,
    plan: &Plan,
) -> Vec<crate::diag::Diagnostic> {
    use crate::diag::Diagnostic;
    let truth = super::truth::Truth::of_map(model, domain);
    let code = super::map::codes::PLAN_STEP_REJECTED;
    let mut out = Vec::new();
    for step in &plan.steps {
        let name = step.name.text.to_ascii_lowercase();
        let args: Vec<String> = step.args.iter().map(|a| a.text.clone()).collect();
        if let Err(rejection) = super::act::bind(domain, &truth, &name, &args) {
            let span = match rejection.arg {
                Some(k) => step.args[k].span,
                None if domain.action(&name).is_none() => step.name.span,
                None => step.span,
            };
            out.push(
                Diagnostic::warning(code, rejection.reason).with_primary(span, "will be rejected"),
            );
        }
    }
    out
}
