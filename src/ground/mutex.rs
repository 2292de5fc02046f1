//! Mutex pruning by h² reachability on the ground task.
//!
//! h² (Haslum & Geffner 2000) over-approximates which *pairs* of facts can
//! hold together in a reachable state: a pair is reached when the initial
//! state has both, when an operator whose precondition pairs are all reached
//! adds both, or when it adds one and the other is reached together with
//! every precondition and not deleted. Pairs never reached are mutex, so an
//! action whose precondition needs a mutex pair (or an unreached fact) is
//! never applicable and can go. This is what Fast Downward's translator gets
//! from its lifted mutex invariants (blocksworld's `stack ?x ?x` needs
//! `(holding ?x)` and `(clear ?x)`), computed on the ground task instead, so
//! it needs no unification and covers every domain the grounder takes.
//!
//! Soundness under everything the ground task has: each action part (an
//! instantaneous action, the start and the end of a durative one) and each
//! timed initial literal is one operator. Every reachable state of a plan
//! (happenings at one time are non-mutex, so they serialise) is reached by
//! a sequence of these operators, and the relaxation only adds pairs:
//! negative and numeric conditions, over-all conditions and `when`
//! conditions are ignored, conditional adds count as adds and conditional
//! deletes as no deletes. Only positive preconditions of one part, which
//! must hold together in one state, are tested against the mutexes.
//!
//! The pair table is a bit matrix (`facts²` bits), so tasks with more facts
//! than [`super::GroundOptions::mutex_max_facts`] skip the analysis.

use super::task::{Condition, FactId, GroundAction, GroundTask};

/// What the analysis did.
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct MutexOutcome {
    /// Whether the task was too large and the analysis did not run.
    pub skipped: bool,
    /// Mutex pairs among reachable facts.
    pub mutex_pairs: usize,
    /// Facts no operator sequence reaches.
    pub unreachable_facts: usize,
    /// Actions removed because their precondition needs a mutex pair or an
    /// unreachable fact.
    pub pruned_actions: usize,
}

/// An operator of the relaxation: positive precondition, adds, deletes.
struct Op {
    pre: Vec<u32>,
    add: Vec<u32>,
    del: Vec<u32>,
}

/// A square bit matrix over facts: bit (p, q) set when the pair is
/// reachable; the diagonal holds the reachable facts. Each row carries the
/// clock tick of its last change, so an operator is revisited only when a
/// row it reads changed.
struct Pairs {
    words: usize,
    bits: Vec<u64>,
    changed: Vec<u64>,
    clock: u64,
}

impl Pairs {
    fn new(facts: usize) -> Pairs {
        let words = facts.div_ceil(64).max(1);
        Pairs {
            words,
            bits: vec![0; words * facts],
            changed: vec![0; facts],
            clock: 1,
        }
    }

    fn row(&self, p: u32) -> &[u64] {
        let start = p as usize * self.words;
        &self.bits[start..start + self.words]
    }

    fn get(&self, p: u32, q: u32) -> bool {
        self.row(p)[q as usize / 64] >> (q % 64) & 1 == 1
    }

    /// Sets (p, q) and (q, p); whether the pair is new.
    fn set(&mut self, p: u32, q: u32) -> bool {
        let (w, bit) = (p as usize * self.words + q as usize / 64, 1u64 << (q % 64));
        if self.bits[w] & bit != 0 {
            return false;
        }
        self.bits[w] |= bit;
        self.bits[q as usize * self.words + p as usize / 64] |= 1u64 << (p % 64);
        self.clock += 1;
        self.changed[p as usize] = self.clock;
        self.changed[q as usize] = self.clock;
        true
    }

    /// Whether every fact and pair of `facts` is reachable.
    fn all_reached(&self, facts: &[u32]) -> bool {
        facts
            .iter()
            .enumerate()
            .all(|(i, &p)| facts[i..].iter().all(|&q| self.get(p, q)))
    }
}

fn snap_op(pre: &Condition, snap: &super::task::Snap) -> Op {
    let mut add: Vec<u32> = snap.eff.add.iter().map(|f| f.0).collect();
    for ce in &snap.cond_eff {
        add.extend(ce.effect.add.iter().map(|f| f.0));
    }
    add.sort_unstable();
    add.dedup();
    Op {
        pre: pre.pos.iter().map(|f| f.0).collect(),
        add,
        del: snap.eff.del.iter().map(|f| f.0).collect(),
    }
}

fn operators(task: &GroundTask) -> Vec<Op> {
    let mut ops = Vec::new();
    for a in &task.actions {
        ops.push(snap_op(&a.start.pre, &a.start));
        if a.is_durative() {
            ops.push(snap_op(&a.end.pre, &a.end));
        }
    }
    for t in &task.timed_literals {
        let f = vec![t.fact.0];
        let (add, del) = if t.value {
            (f, Vec::new())
        } else {
            (Vec::new(), f)
        };
        ops.push(Op {
            pre: Vec::new(),
            add,
            del,
        });
    }
    ops
}

/// Computes the h² pair table of `task` to its fixpoint.
fn reachable_pairs(task: &GroundTask, ops: &[Op]) -> Pairs {
    let n = task.facts.len();
    let mut pairs = Pairs::new(n);
    let mut reached = vec![0u64; pairs.words];
    for &p in &task.init {
        reached[p.0 as usize / 64] |= 1 << (p.0 % 64);
        for &q in &task.init {
            pairs.set(p.0, q.0);
        }
    }
    let mut applicable = vec![false; ops.len()];
    // The clock when each operator was last looked at (0: never).
    let mut visited = vec![0u64; ops.len()];
    // When a fact was last reached (what operators without precondition read).
    let mut reached_changed = 1u64;
    let mut mask = vec![0u64; pairs.words];
    let mut changed = true;
    while changed {
        changed = false;
        for (i, op) in ops.iter().enumerate() {
            let last_read = op
                .pre
                .iter()
                .map(|&p| pairs.changed[p as usize])
                .max()
                .unwrap_or(reached_changed);
            if visited[i] >= last_read {
                continue;
            }
            visited[i] = pairs.clock;
            if !applicable[i] {
                if !pairs.all_reached(&op.pre) {
                    continue;
                }
                applicable[i] = true;
            }
            // Facts that can hold with the whole precondition and survive.
            match op.pre.split_first() {
                None => mask.copy_from_slice(&reached),
                Some((&first, rest)) => {
                    mask.copy_from_slice(pairs.row(first));
                    for &p in rest {
                        for (m, r) in mask.iter_mut().zip(pairs.row(p)) {
                            *m &= r;
                        }
                    }
                }
            }
            for &d in &op.del {
                mask[d as usize / 64] &= !(1u64 << (d % 64));
            }
            for &p in &op.add {
                if reached[p as usize / 64] & 1 << (p % 64) == 0 {
                    reached[p as usize / 64] |= 1 << (p % 64);
                    reached_changed = pairs.clock + 1;
                    changed = true;
                }
                for &q in &op.add {
                    changed |= pairs.set(p, q);
                }
                changed |= spread(&mut pairs, p, &mask);
            }
        }
    }
    pairs
}

/// Sets (p, q) for every q in `mask`; whether any pair was new.
fn spread(pairs: &mut Pairs, p: u32, mask: &[u64]) -> bool {
    let mut any = false;
    for (w, &m) in mask.iter().enumerate() {
        let mut new = m & !pairs.row(p)[w];
        while new != 0 {
            let bit = new.trailing_zeros();
            new &= new - 1;
            pairs.set(p, (w * 64) as u32 + bit);
            any = true;
        }
    }
    any
}

/// Whether some part of `a` needs a mutex pair or an unreachable fact.
fn never_applicable(a: &GroundAction, pairs: &Pairs) -> bool {
    let pos = |c: &Condition| c.pos.iter().map(|f| f.0).collect::<Vec<u32>>();
    !pairs.all_reached(&pos(&a.start.pre))
        || (a.is_durative() && !pairs.all_reached(&pos(&a.end.pre)))
}

/// Removes never-applicable actions, conditional effects that can never
/// fire, and deletes and negative conditions on facts that are never true.
pub(super) fn prune(task: &mut GroundTask, max_facts: usize) -> MutexOutcome {
    let n = task.facts.len();
    if n > max_facts {
        return MutexOutcome {
            skipped: true,
            ..MutexOutcome::default()
        };
    }
    let ops = operators(task);
    let pairs = reachable_pairs(task, &ops);
    let reachable = |f: &FactId| pairs.get(f.0, f.0);
    let before = task.actions.len();
    task.actions.retain(|a| !never_applicable(a, &pairs));
    for a in &mut task.actions {
        for snap in [&mut a.start, &mut a.end] {
            let pre = snap.pre.pos.clone();
            snap.eff.del.retain(reachable);
            snap.pre.neg.retain(reachable);
            snap.cond_eff.retain_mut(|ce| {
                ce.when.neg.retain(reachable);
                ce.effect.del.retain(reachable);
                let mut need: Vec<u32> = pre.iter().chain(&ce.when.pos).map(|f| f.0).collect();
                need.sort_unstable();
                need.dedup();
                pairs.all_reached(&need) && !ce.effect.is_empty()
            });
        }
        a.over_all.neg.retain(reachable);
    }
    let reach: Vec<bool> = (0..n as u32).map(|p| pairs.get(p, p)).collect();
    let reached = reach.iter().filter(|r| **r).count();
    let mut reached_pairs = 0;
    for p in 0..n as u32 {
        if reach[p as usize] {
            reached_pairs += (p + 1..n as u32).filter(|&q| pairs.get(p, q)).count();
        }
    }
    MutexOutcome {
        skipped: false,
        mutex_pairs: reached * reached.saturating_sub(1) / 2 - reached_pairs,
        unreachable_facts: n - reached,
        pruned_actions: before - task.actions.len(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::task::{Effect, GroundFact, Snap};

    fn action(name: &str, pre: &[u32], add: &[u32], del: &[u32]) -> GroundAction {
        let ids = |v: &[u32]| v.iter().map(|&f| FactId(f)).collect::<Vec<_>>();
        GroundAction {
            name: name.into(),
            call: None,
            duration: None,
            start: Snap {
                pre: Condition {
                    pos: ids(pre),
                    ..Condition::default()
                },
                eff: Effect {
                    add: ids(add),
                    del: ids(del),
                    num: Vec::new(),
                },
                cond_eff: Vec::new(),
            },
            over_all: Condition::default(),
            end: Snap::default(),
            cost: 0.0,
            artificial: false,
        }
    }

    /// One block and a hand: 0 = (clear b), 1 = (holding b), 2 = (ontable b),
    /// 3 = (handempty), 4 = (on b b).
    fn one_block() -> GroundTask {
        GroundTask {
            facts: [
                "(clear b)",
                "(holding b)",
                "(ontable b)",
                "(handempty)",
                "(on b b)",
            ]
            .map(GroundFact::named)
            .to_vec(),
            init: vec![FactId(0), FactId(2), FactId(3)],
            actions: vec![
                action("pick-up b", &[0, 2, 3], &[1], &[0, 2, 3]),
                action("put-down b", &[1], &[0, 2, 3], &[1]),
                action("stack b b", &[1, 0], &[0, 3, 4], &[1, 0]),
                action("unstack b b", &[4, 0, 3], &[1, 0], &[4, 0, 3]),
            ],
            ..GroundTask::default()
        }
    }

    #[test]
    fn actions_needing_a_mutex_pair_go_and_their_adds_stay_unreached() {
        let mut task = one_block();
        let out = prune(&mut task, 100);
        let names: Vec<&str> = task.actions.iter().map(|a| a.name.as_str()).collect();
        assert_eq!(names, ["pick-up b", "put-down b"]);
        assert_eq!(out.pruned_actions, 2);
        assert_eq!(out.unreachable_facts, 1, "(on b b) is never reached");
        // clear/holding, holding/ontable, holding/handempty are mutex.
        assert_eq!(out.mutex_pairs, 3);
    }

    #[test]
    fn a_pair_added_by_one_action_is_reached() {
        let mut task = one_block();
        // put-down adds clear, ontable and handempty together; a variant
        // that also adds holding makes clear/holding reachable.
        task.actions[1].start.eff.add.push(FactId(1));
        task.actions[1].start.eff.del.clear();
        let out = prune(&mut task, 100);
        assert_eq!(out.pruned_actions, 0);
        assert_eq!(out.unreachable_facts, 0);
    }

    #[test]
    fn timed_literals_make_facts_reachable() {
        let mut task = one_block();
        task.timed_literals.push(crate::ground::TimedLiteral {
            time: 5.0,
            fact: FactId(4),
            value: true,
        });
        let out = prune(&mut task, 100);
        // (on b b) can now hold with anything reachable, so unstack stays,
        // and it adds holding and clear together, so stack stays too.
        assert_eq!(out.unreachable_facts, 0);
        assert_eq!(out.pruned_actions, 0);
    }

    #[test]
    fn large_tasks_skip_the_analysis() {
        let mut task = one_block();
        let out = prune(&mut task, 3);
        assert!(out.skipped);
        assert_eq!(task.actions.len(), 4);
    }

    /// Random walks over the action parts of real IPC tasks (ignoring
    /// negative and numeric conditions, so they stay inside what h² relaxes)
    /// never meet an action part whose precondition the analysis calls
    /// unreachable: the pruning only removes what no state allows.
    #[test]
    fn no_walk_reaches_a_pruned_action() {
        let root = std::env::var_os("CINDY_IPC_DIR")
            .map(std::path::PathBuf::from)
            .unwrap_or_else(|| {
                std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/benchmarks/ipc")
            });
        if !root.is_dir() {
            eprintln!(
                "skipped no_walk_reaches_a_pruned_action: no IPC benchmarks at {}; set CINDY_IPC_DIR",
                root.display()
            );
            return;
        }
        let problems = [
            "classical/blocksworld-2000/p10",
            "softgoals/pegsol-netbenefit-2008/p09",
            "softgoals/tpp-simplepref-2006/p05",
            "softgoals/storage-simplepref-2006/p03",
            "temporal/elevators-2008/p01",
            "temporal/sokoban-2008/p01",
        ];
        for name in problems {
            let pf = root.join(format!("{name}.pddl"));
            let df = pf.with_file_name("domain.pddl");
            let (Ok(dt), Ok(pt)) = (std::fs::read_to_string(&df), std::fs::read_to_string(&pf))
            else {
                continue;
            };
            let ids = crate::source::SourceId(0);
            let (task, _) = crate::pddl::load(&dt, ids, &pt, crate::source::SourceId(1));
            let task = task.expect("loads");
            let options = crate::ground::GroundOptions {
                mutex_max_facts: 0,
                ..Default::default()
            };
            let (g, _, _) = crate::ground::ground(&task, &options).expect("grounds");
            let pairs = reachable_pairs(&g, &operators(&g));
            let ok =
                |pre: &[FactId]| pairs.all_reached(&pre.iter().map(|f| f.0).collect::<Vec<_>>());
            let mut seed = 0x2545_f491_4f6c_dd1du64;
            for _ in 0..30 {
                let mut state = vec![false; g.facts.len()];
                for f in &g.init {
                    state[f.0 as usize] = true;
                }
                for _ in 0..60 {
                    let holds = |pre: &[FactId], s: &[bool]| pre.iter().all(|f| s[f.0 as usize]);
                    let mut moves = Vec::new();
                    for a in &g.actions {
                        for snap in [&a.start, &a.end] {
                            if holds(&snap.pre.pos, &state) {
                                assert!(ok(&snap.pre.pos), "{name}: {} is applicable", a.name);
                                moves.push(snap);
                            }
                        }
                    }
                    if moves.is_empty() {
                        break;
                    }
                    seed ^= seed << 13;
                    seed ^= seed >> 7;
                    seed ^= seed << 17;
                    let snap = moves[(seed % moves.len() as u64) as usize];
                    let before = state.clone();
                    let mut effects = vec![&snap.eff];
                    effects.extend(
                        snap.cond_eff
                            .iter()
                            .filter(|c| holds(&c.when.pos, &before))
                            .map(|c| &c.effect),
                    );
                    for e in &effects {
                        e.del.iter().for_each(|f| state[f.0 as usize] = false);
                    }
                    for e in &effects {
                        e.add.iter().for_each(|f| state[f.0 as usize] = true);
                    }
                }
            }
        }
    }
}
