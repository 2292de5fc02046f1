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

/// Warns about plan steps the simulator will reject (unknown action, wrong
/// number of arguments, another robot, a location the map does not have),
/// pointing into the plan file. Item and human arguments are not checked:
/// plans may name runtime objects such as `medkit!1`.
pub fn check_plan(model: &super::MapModel, plan: &Plan) -> Vec<crate::diag::Diagnostic> {
    use crate::diag::Diagnostic;
    let code = super::map::codes::PLAN_STEP_REJECTED;
    let mut out = Vec::new();
    for step in &plan.steps {
        let name = step.name.text.to_ascii_lowercase();
        let (arity, places): (usize, &[usize]) = match name.as_str() {
            "move" => (3, &[1, 2]),
            "lookfor" => (3, &[2]),
            "pickup" => (3, &[2]),
            "handover" => (4, &[3]),
            _ => {
                out.push(
                    Diagnostic::warning(
                        code,
                        format!("`{}` is not an action the simulator runs", step.name.text),
                    )
                    .with_primary(step.name.span, "will be rejected")
                    .with_help(format!(
                        "the actions are {}",
                        super::model::ACTIONS.join(", ")
                    )),
                );
                continue;
            }
        };
        if step.args.len() != arity {
            out.push(
                Diagnostic::warning(
                    code,
                    format!("`{name}` takes {arity} arguments, not {}", step.args.len()),
                )
                .with_primary(step.span, "will be rejected"),
            );
            continue;
        }
        if step.args[0].text != model.robot {
            out.push(
                Diagnostic::warning(
                    code,
                    format!("`{}` is not the map's robot", step.args[0].text),
                )
                .with_primary(step.args[0].span, "will be rejected")
                .with_help(format!("the robot is `{}`", model.robot)),
            );
        }
        for &i in places {
            let arg = &step.args[i];
            match model.topology.find(&arg.text) {
                None => out.push(
                    Diagnostic::warning(
                        code,
                        format!("`{}` is not a location of the map", arg.text),
                    )
                    .with_primary(arg.span, "will be rejected"),
                ),
                Some(l) if name == "lookfor" && !model.topology.locations[l].kind.is_room() => out
                    .push(
                        Diagnostic::warning(
                            code,
                            format!("`{}` is not a room; `lookfor` searches rooms", arg.text),
                        )
                        .with_primary(arg.span, "will be rejected"),
                    ),
                Some(_) => {}
            }
        }
    }
    out
}
