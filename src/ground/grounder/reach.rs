//! Relaxed reachability: the fixpoint over the delete relaxation, whose
//! schemas' bindings come from joins of their positive preconditions
//! against the atoms reached so far (semi-naive after the first join of a
//! conjunctive schema).

use super::schema::{
    conjunctive_schema, effects_of, has_free_parameter, join_atoms, predicates_in,
    schema_conditions,
};
use super::{Binding, Gf, GroundStats, Grounder, Mode, codes};
use crate::diag::Diagnostic;
use crate::pddl::{self, Action, ActionBody, Atom, EffectKind, GroundAtom, ObjectId, Term};

/// One join: schema `ai`'s join atoms, atom `i` against the tuples in
/// `ranges[i]`; with `new_object`, only bindings with a new object in a
/// parameter no atom binds.
struct JoinQuery<'q> {
    ai: usize,
    atoms: &'q [&'q Atom],
    ranges: &'q [(usize, usize)],
    new_object: bool,
}

impl Grounder<'_> {
    fn relaxed_applicable(&mut self, a: &Action, b: &mut Binding) -> bool {
        let conds: Vec<&pddl::Condition> = match &a.body {
            ActionBody::Instant { precondition, .. } => vec![precondition],
            ActionBody::Durative(d) => vec![&d.at_start, &d.over_all, &d.at_end],
        };
        // Over-all and at-end atoms the action's own start adds hold.
        let mut extra = Vec::new();
        if let ActionBody::Durative(d) = &a.body {
            for e in &d.start_effects {
                if let (EffectKind::Add(at), true) = (&e.kind, e.forall.is_empty())
                    && let Some(g) = Self::ground_atom(at, b)
                    && self.fix.reached.insert(g.clone())
                {
                    extra.push(g);
                }
            }
        }
        let ok = conds
            .iter()
            .all(|c| self.cond(c, &a.vars, b, Mode::Relaxed, true) != Gf::False);
        for g in extra {
            self.fix.reached.remove(&g);
        }
        ok
    }

    fn add_reached(&mut self, g: GroundAtom, changed: &mut [bool]) {
        if !self.statics.pred[g.predicate.index()] && self.fix.reached.insert(g.clone()) {
            changed[g.predicate.index()] = true;
            self.fix.by_pred[g.predicate.index()].push(g.args);
        }
    }

    pub(super) fn reach(&mut self, stats: &mut GroundStats) -> Result<(), Diagnostic> {
        let task = self.task;
        let mut dirty = vec![true; task.actions.len()];
        let join_preds: Vec<Vec<usize>> = task
            .actions
            .iter()
            .map(|a| {
                join_atoms(a)
                    .iter()
                    .map(|at| at.predicate.index())
                    .collect()
            })
            .collect();
        let conjunctive: Vec<bool> = task.actions.iter().map(conjunctive_schema).collect();
        // Schemas with a parameter no join atom binds: only they can gain
        // bindings over old tuples from a new object alone.
        let free: Vec<bool> = task.actions.iter().map(has_free_parameter).collect();
        // Schemas whose conditions mention no predicate at all are only
        // dirty once; others when a predicate they read changes.
        let reads: Vec<Vec<usize>> = task
            .actions
            .iter()
            .map(|a| {
                let mut p = Vec::new();
                for c in schema_conditions(a) {
                    predicates_in(c, &mut p);
                }
                p
            })
            .collect();
        loop {
            stats.rounds += 1;
            let mut changed = vec![false; task.predicates.len()];
            let mut any = false;
            for (ai, a) in task.actions.iter().enumerate() {
                if !dirty[ai] {
                    continue;
                }
                dirty[ai] = false;
                let atoms = join_atoms(a);
                let lengths: Vec<usize> = atoms
                    .iter()
                    .map(|at| self.fix.by_pred[at.predicate.index()].len())
                    .collect();
                self.index.sync(&self.fix.by_pred);
                let found = match (&self.fix.joined[ai], conjunctive[ai]) {
                    (Some(before), true) => {
                        let pass = std::mem::take(&mut self.object_pass[ai]) && free[ai];
                        self.join_delta(ai, &atoms, before, &lengths, pass)
                    }
                    _ => {
                        let ranges: Vec<(usize, usize)> = lengths.iter().map(|&n| (0, n)).collect();
                        let mut found = Vec::new();
                        let mut b: Binding = vec![None; a.vars.len()];
                        let mut used = vec![false; atoms.len()];
                        let q = JoinQuery {
                            ai,
                            atoms: &atoms,
                            ranges: &ranges,
                            new_object: false,
                        };
                        self.join(&q, &mut used, &mut b, &mut found);
                        self.object_pass[ai] = false;
                        found
                    }
                };
                self.fix.joined[ai] = Some(lengths);
                for args in found {
                    if self.fix.seen.contains(&(ai, args.clone())) {
                        continue;
                    }
                    let mut b: Binding = vec![None; a.vars.len()];
                    for (k, p) in a.params.iter().enumerate() {
                        b[p.index()] = Some(args[k]);
                    }
                    if !self.relaxed_applicable(a, &mut b) {
                        continue;
                    }
                    self.fix.seen.insert((ai, args.clone()));
                    self.fix.order.push((ai, args));
                    if self.fix.order.len() > self.options.max_actions {
                        return Err(Diagnostic::error(
                            codes::E_TOO_LARGE,
                            format!("grounding exceeds {} actions", self.options.max_actions),
                        )
                        .with_help("the problem is too large for this machine's grounder limit"));
                    }
                    any = true;
                    for e in effects_of(a) {
                        if let EffectKind::Add(at) = &e.kind {
                            let mut eb = b.clone();
                            let forall = e.forall.clone();
                            let vars = &a.vars;
                            let mut adds = Vec::new();
                            self.for_each_binding(&forall, vars, &mut eb, &mut |_, eb| {
                                if let Some(g) = Self::ground_atom(at, eb) {
                                    adds.push(g);
                                }
                            });
                            for g in adds {
                                self.add_reached(g, &mut changed);
                            }
                        }
                    }
                }
            }
            for (ai, preds) in reads.iter().enumerate() {
                if preds.iter().chain(&join_preds[ai]).any(|p| changed[*p]) {
                    dirty[ai] = true;
                }
            }
            if !any || !dirty.iter().any(|d| *d) {
                break;
            }
        }
        Ok(())
    }

    /// The bindings of a conjunctive schema that use at least one join
    /// tuple newer than `before` (semi-naive evaluation: for each atom k,
    /// atom k takes only new tuples, atoms before it only old ones), and,
    /// when `object_pass`, those over old tuples only that put a new object
    /// in a parameter no join atom binds.
    fn join_delta(
        &self,
        ai: usize,
        atoms: &[&Atom],
        before: &[usize],
        now: &[usize],
        object_pass: bool,
    ) -> Vec<Vec<ObjectId>> {
        let a = &self.task.actions[ai];
        let mut found = Vec::new();
        let mut b: Binding = vec![None; a.vars.len()];
        let mut used = vec![false; atoms.len()];
        for k in 0..atoms.len() {
            if before[k] >= now[k] {
                continue;
            }
            let ranges: Vec<(usize, usize)> = (0..atoms.len())
                .map(|j| match j.cmp(&k) {
                    std::cmp::Ordering::Less => (0, before[j]),
                    std::cmp::Ordering::Equal => (before[j], now[j]),
                    std::cmp::Ordering::Greater => (0, now[j]),
                })
                .collect();
            let q = JoinQuery {
                ai,
                atoms,
                ranges: &ranges,
                new_object: false,
            };
            self.join(&q, &mut used, &mut b, &mut found);
        }
        if object_pass && self.new_objects.iter().any(|n| *n) {
            let ranges: Vec<(usize, usize)> = before.iter().map(|&n| (0, n)).collect();
            let q = JoinQuery {
                ai,
                atoms,
                ranges: &ranges,
                new_object: true,
            };
            self.join(&q, &mut used, &mut b, &mut found);
        }
        found
    }

    /// Enumerates parameter bindings that satisfy the join atoms against
    /// reached (and static) atoms — atom `i` against the tuples in
    /// `ranges[i]` — then fills unbound parameters by type (when
    /// `new_object`, keeping only bindings with a new object). A join atom
    /// with a bound argument visits only the tuples the argument index
    /// lists for it, in tuple order, so the bindings come in the order a
    /// full scan would find them.
    fn join(
        &self,
        q: &JoinQuery<'_>,
        used: &mut [bool],
        b: &mut Binding,
        out: &mut Vec<Vec<ObjectId>>,
    ) {
        // Pick the unused atom with the most bound arguments, then the
        // smallest extension.
        let mut best: Option<(usize, usize, usize)> = None;
        for (i, at) in q.atoms.iter().enumerate() {
            if used[i] {
                continue;
            }
            let bound = at
                .args
                .iter()
                .filter(|t| Self::resolve(t, b).is_some())
                .count();
            let size = q.ranges[i].1 - q.ranges[i].0;
            let better = match best {
                None => true,
                Some((_, bb, bs)) => bound > bb || (bound == bb && size < bs),
            };
            if better {
                best = Some((i, bound, size));
            }
        }
        let Some((i, _, _)) = best else {
            let mut params = Vec::new();
            self.fill_params(q.ai, 0, b, &mut params);
            if q.new_object {
                params.retain(|args| {
                    args.iter()
                        .any(|o| self.new_objects.get(o.index()).copied().unwrap_or(false))
                });
            }
            out.extend(params);
            return;
        };
        used[i] = true;
        let at = q.atoms[i];
        let p = at.predicate.index();
        let (lo, hi) = q.ranges[i];
        let tuples = &self.fix.by_pred[p];
        // The bound argument with the fewest matching tuples, if any.
        let mut narrowest: Option<&[u32]> = None;
        for (pos, t) in at.args.iter().enumerate() {
            if let Some(o) = Self::resolve(t, b) {
                let m = self.index.matching(p, pos, o, lo, hi);
                if narrowest.is_none_or(|n| m.len() < n.len()) {
                    narrowest = Some(m);
                }
            }
        }
        let mut visit = |tuple: &Vec<ObjectId>, b: &mut Binding, used: &mut [bool]| {
            let mut newly = Vec::new();
            let mut ok = true;
            for (t, &o) in at.args.iter().zip(tuple) {
                match t {
                    Term::Object(x) => {
                        if *x != o {
                            ok = false;
                            break;
                        }
                    }
                    Term::Var(v) => match b[v.index()] {
                        Some(x) if x != o => {
                            ok = false;
                            break;
                        }
                        Some(_) => {}
                        None => {
                            if !self.members[q.ai][v.index()][o.index()] {
                                ok = false;
                                break;
                            }
                            b[v.index()] = Some(o);
                            newly.push(v.index());
                        }
                    },
                }
            }
            if ok {
                self.join(q, used, b, out);
            }
            for v in newly {
                b[v] = None;
            }
        };
        match narrowest {
            Some(positions) => {
                for &k in positions {
                    visit(&tuples[k as usize], b, used);
                }
            }
            None => {
                for tuple in &tuples[lo..hi] {
                    visit(tuple, b, used);
                }
            }
        }
        used[i] = false;
    }

    fn fill_params(&self, ai: usize, k: usize, b: &mut Binding, out: &mut Vec<Vec<ObjectId>>) {
        let a = &self.task.actions[ai];
        if k == a.params.len() {
            out.push(a.params.iter().filter_map(|p| b[p.index()]).collect());
            return;
        }
        let p = a.params[k].index();
        if b[p].is_some() {
            self.fill_params(ai, k + 1, b, out);
            return;
        }
        for (o, member) in self.members[ai][p].iter().enumerate() {
            if *member {
                b[p] = Some(ObjectId(o as u32));
                self.fill_params(ai, k + 1, b, out);
            }
        }
        b[p] = None;
    }
}
