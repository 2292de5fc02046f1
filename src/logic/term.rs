//! Interned symbols and hash-consed ground terms.
//!
//! A term is a [`TermId`]: structurally equal terms get the same id, so
//! equality is an integer compare and a nested belief such as
//! `want(cmdrX, bel(self, goal(cmdrZ, have(cmdrZ, medkit), high)))` is one
//! id whatever its depth. Depth and size are computed once, when a term is
//! first built, so limits cost nothing to check.

use rustc_hash::{FxHashMap, FxHasher};
use std::fmt;
use std::hash::{Hash, Hasher};

/// An interned name (functor, constant or string contents).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Sym(pub u32);

/// A hash-consed ground term.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TermId(pub u32);

/// The shape of one ground term; arguments are ids of other terms.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Term {
    /// A constant such as `cmdrZ`.
    Sym(Sym),
    /// An integer.
    Int(i64),
    /// A decimal number, stored by its bits so terms stay hashable.
    Float(u64),
    /// A string literal.
    Str(Sym),
    /// `f(t1, …, tn)` with n ≥ 1.
    App(Sym, Args),
}

/// The arguments of a compound term: up to three inline (no allocation,
/// and reading a flat atom's arguments touches only its own slot in the
/// store), more on the heap. Reads as a slice.
#[derive(Clone)]
pub enum Args {
    /// One to three arguments; slots past the length are unused.
    Inline(u8, [TermId; 3]),
    /// Four or more.
    Heap(Box<[TermId]>),
}

impl std::ops::Deref for Args {
    type Target = [TermId];

    #[inline]
    fn deref(&self) -> &[TermId] {
        match self {
            Args::Inline(n, a) => &a[..*n as usize],
            Args::Heap(b) => b,
        }
    }
}

impl From<&[TermId]> for Args {
    fn from(args: &[TermId]) -> Args {
        if args.len() <= 3 {
            let mut a = [TermId(0); 3];
            a[..args.len()].copy_from_slice(args);
            Args::Inline(args.len() as u8, a)
        } else {
            Args::Heap(args.into())
        }
    }
}

impl From<Vec<TermId>> for Args {
    fn from(args: Vec<TermId>) -> Args {
        Args::from(&args[..])
    }
}

impl PartialEq for Args {
    fn eq(&self, other: &Args) -> bool {
        self[..] == other[..]
    }
}

impl Eq for Args {}

impl Hash for Args {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self[..].hash(state)
    }
}

impl fmt::Debug for Args {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

/// Depth (a constant has depth 1) and size (number of nodes) of a term.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TermShape {
    /// Longest path from the root to a leaf, counting nodes.
    pub depth: u32,
    /// Number of nodes.
    pub size: u32,
}

/// The table of symbols and terms. Ids are never freed: a retracted fact's
/// term stays interned, which keeps ids stable for explanations and deltas.
#[derive(Clone, Debug, Default)]
pub struct TermStore {
    names: Vec<String>,
    name_ids: FxHashMap<String, Sym>,
    terms: Vec<Term>,
    shapes: Vec<TermShape>,
    /// Ids of every term except small compounds, by the hash of their
    /// term: each term is stored once, in `terms`.
    ids: hashbrown::HashTable<TermId>,
    /// Ids of compounds with 1 to [`SMALL`] arguments, keyed by functor and
    /// arguments inline: the common flat atom `p(a, b)` is found with one
    /// probe that never dereferences a stored term, and growing the table
    /// never rehashes through `terms`.
    small: SmallTable,
}

/// Most arguments a compound keyed inline in [`TermStore`] has.
const SMALL: usize = 3;

/// Functor and up to [`SMALL`] argument ids, unused slots `u32::MAX` (never
/// a term id, so keys of different arities differ).
type SmallKey = [u32; SMALL + 1];

fn small_key(f: Sym, args: &[TermId]) -> Option<SmallKey> {
    if args.is_empty() || args.len() > SMALL {
        return None;
    }
    let mut key = [u32::MAX; SMALL + 1];
    key[0] = f.0;
    for (slot, a) in key[1..].iter_mut().zip(args) {
        *slot = a.0;
    }
    Some(key)
}

/// An open-addressing table from [`SmallKey`] to [`TermId`] whose slots
/// hold key and id together. A probe for a new flat atom (the common case
/// when a rule derives millions of facts) touches one cache line, where a
/// table with a separate control array touches two: perf put the two misses
/// at about a third of transitive-closure time.
///
/// A slot is five `u32`s, the key and then the id plus one, so an all-zero
/// slot is empty: a new table is a zeroed allocation, which the allocator
/// takes as fresh pages from the kernel instead of writing an empty marker
/// over the whole table at every growth (the table is most of a large
/// fixpoint's memory).
#[derive(Clone, Debug, Default)]
struct SmallTable {
    /// Power-of-two many slots.
    slots: Vec<SmallSlot>,
    len: usize,
}

/// Key in the first [`SMALL`] + 1 words, id + 1 in the last (0: empty).
type SmallSlot = [u32; SMALL + 2];

/// Index of the id word in a [`SmallSlot`].
const ID: usize = SMALL + 1;

/// The key part of a slot.
#[inline]
fn slot_key(slot: &SmallSlot) -> &SmallKey {
    slot[..ID].try_into().expect("a slot starts with its key")
}

impl SmallTable {
    /// The home slot of a key: the high bits of its Fx hash (the low bits
    /// of a multiplicative hash mix poorly).
    #[inline]
    fn home(&self, key: &SmallKey) -> usize {
        let mut h = FxHasher::default();
        for &k in key {
            h.write_u32(k);
        }
        let bits = self.slots.len().trailing_zeros();
        (h.finish() >> (64 - bits)) as usize
    }

    /// The slot holding `key`, or the empty slot where it would go.
    #[inline]
    fn find(&self, key: &SmallKey) -> usize {
        let mask = self.slots.len() - 1;
        let mut i = self.home(key);
        loop {
            let slot = &self.slots[i];
            if slot[ID] == 0 || slot_key(slot) == key {
                return i;
            }
            i = (i + 1) & mask;
        }
    }

    fn get(&self, key: &SmallKey) -> Option<TermId> {
        if self.slots.is_empty() {
            return None;
        }
        let id = self.slots[self.find(key)][ID];
        (id != 0).then(|| TermId(id - 1))
    }

    /// The id of `key`, storing `make()`'s id on first sight.
    #[inline]
    fn get_or_insert(&mut self, key: SmallKey, make: impl FnOnce() -> TermId) -> TermId {
        // Keep the load at most 5/8 so probe runs stay short.
        if (self.len + 1) * 8 > self.slots.len() * 5 {
            self.grow();
        }
        let i = self.find(&key);
        if self.slots[i][ID] != 0 {
            return TermId(self.slots[i][ID] - 1);
        }
        let id = make();
        let slot = &mut self.slots[i];
        slot[..ID].copy_from_slice(&key);
        slot[ID] = id.0 + 1;
        self.len += 1;
        id
    }

    /// Starts loading the home slot of `key` without waiting for it, so
    /// that a later [`SmallTable::get_or_insert`] finds it in cache: a
    /// batch of touches overlaps the misses a loop of probes would take one
    /// after another.
    #[inline]
    fn touch(&self, key: &SmallKey) {
        if let Some(slot) = self.slots.get(self.home(key)) {
            prefetch(slot);
        }
    }

    fn grow(&mut self) {
        let n = (self.slots.len() * 2).max(64);
        // `vec![[0; _]; n]` is a zeroed allocation (no write pass).
        let old = std::mem::replace(&mut self.slots, vec![[0; SMALL + 2]; n]);
        advise_huge_pages(&self.slots);
        for slot in old.into_iter().filter(|s| s[ID] != 0) {
            let i = self.find(slot_key(&slot));
            self.slots[i] = slot;
        }
    }
}

/// Asks the kernel to back a large, not yet touched table with 2 MB pages
/// where it can (Linux transparent huge pages in `madvise` mode, the
/// default of many distributions). Every probe of a hash table of millions
/// of atoms lands on a random page; with 4 KB pages nearly each one also
/// misses the TLB and walks the page tables, and the first touch of each
/// page is a fault. With 2 MB pages a table of a gigabyte needs a few
/// hundred TLB entries and a fault per 2 MB. Only advice: contents and
/// meaning are unchanged, and where huge pages are off it does nothing.
fn advise_huge_pages<T>(table: &[T]) {
    const HUGE: usize = 2 << 20;
    let bytes = std::mem::size_of_val(table);
    if bytes < 4 * HUGE {
        return;
    }
    let start = table.as_ptr() as usize;
    let (from, to) = (start.next_multiple_of(HUGE), (start + bytes) / HUGE * HUGE);
    #[cfg(target_os = "linux")]
    if from < to {
        // SAFETY: `madvise(MADV_HUGEPAGE)` neither moves, frees nor changes
        // memory: it only sets how the kernel backs the range, which lies
        // inside `table`'s live allocation and is page-aligned. A failure
        // (no transparent huge pages) leaves everything as it was.
        unsafe {
            libc::madvise(from as *mut libc::c_void, to - from, libc::MADV_HUGEPAGE);
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = (from, to);
}

/// Asks the processor to start loading the cache line of `value`; a hint
/// with no effect on the program's state (a no-op off x86-64).
#[inline]
pub(crate) fn prefetch<T>(value: &T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch never faults and changes no memory; the pointer
    // comes from a live reference anyway.
    unsafe {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        _mm_prefetch::<_MM_HINT_T0>((value as *const T).cast::<i8>());
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = value;
}

fn hash_term(term: &Term) -> u64 {
    match term {
        Term::App(f, args) => hash_app(*f, args),
        other => {
            let mut h = FxHasher::default();
            other.hash(&mut h);
            h.finish()
        }
    }
}

fn hash_app(f: Sym, args: &[TermId]) -> u64 {
    let mut h = FxHasher::default();
    h.write_u32(u32::MAX);
    h.write_u32(f.0);
    for a in args {
        h.write_u32(a.0);
    }
    h.finish()
}

/// Stores a term not stored yet, with its shape.
fn push_term(terms: &mut Vec<Term>, shapes: &mut Vec<TermShape>, term: Term) -> TermId {
    let shape = match &term {
        Term::App(_, args) => {
            let mut depth = 0;
            let mut size = 1u32;
            for &a in args.iter() {
                let s = shapes[a.0 as usize];
                depth = depth.max(s.depth);
                size = size.saturating_add(s.size);
            }
            TermShape {
                depth: depth + 1,
                size,
            }
        }
        _ => TermShape { depth: 1, size: 1 },
    };
    let id = TermId(terms.len() as u32);
    terms.push(term);
    shapes.push(shape);
    id
}

impl TermStore {
    /// An empty store.
    pub fn new() -> TermStore {
        TermStore::default()
    }

    /// The symbol for `name`, interning it on first use.
    pub fn sym(&mut self, name: &str) -> Sym {
        if let Some(&sym) = self.name_ids.get(name) {
            return sym;
        }
        let sym = Sym(self.names.len() as u32);
        self.names.push(name.to_string());
        self.name_ids.insert(name.to_string(), sym);
        sym
    }

    /// The symbol for `name` if it was ever interned.
    pub fn find_sym(&self, name: &str) -> Option<Sym> {
        self.name_ids.get(name).copied()
    }

    /// The text of a symbol.
    pub fn name(&self, sym: Sym) -> &str {
        &self.names[sym.0 as usize]
    }

    /// The id of `term`, interning it on first use.
    pub fn intern(&mut self, term: Term) -> TermId {
        if let Term::App(f, args) = &term
            && let Some(key) = small_key(*f, args)
        {
            let (terms, shapes) = (&mut self.terms, &mut self.shapes);
            return self
                .small
                .get_or_insert(key, || push_term(terms, shapes, term));
        }
        let hash = hash_term(&term);
        if let Some(&id) = self.ids.find(hash, |id| self.terms[id.0 as usize] == term) {
            return id;
        }
        let id = push_term(&mut self.terms, &mut self.shapes, term);
        let terms = &self.terms;
        self.ids
            .insert_unique(hash, id, |id| hash_term(&terms[id.0 as usize]));
        id
    }

    /// The id of `f(args)`, interning it on first use; allocates only for
    /// a new term.
    pub fn intern_app(&mut self, f: Sym, args: &[TermId]) -> TermId {
        if args.is_empty() {
            return self.intern(Term::Sym(f));
        }
        if let Some(key) = small_key(f, args) {
            let (terms, shapes) = (&mut self.terms, &mut self.shapes);
            return self
                .small
                .get_or_insert(key, || push_term(terms, shapes, Term::App(f, args.into())));
        }
        let hash = hash_app(f, args);
        let found = self.ids.find(hash, |id| match &self.terms[id.0 as usize] {
            Term::App(g, a) => *g == f && a[..] == *args,
            _ => false,
        });
        match found {
            Some(&id) => id,
            None => self.intern(Term::App(f, args.into())),
        }
    }

    /// A hint that `f(args)` will be interned soon: starts loading where
    /// its id is kept (see [`SmallTable::touch`]). Changes nothing.
    #[inline]
    pub fn touch_app(&self, f: Sym, args: &[TermId]) {
        if let Some(key) = small_key(f, args) {
            self.small.touch(&key);
        }
    }

    /// The id of `term` if it exists, without interning it.
    pub fn lookup(&self, term: &Term) -> Option<TermId> {
        if let Term::App(f, args) = term
            && let Some(key) = small_key(*f, args)
        {
            return self.small.get(&key);
        }
        self.ids
            .find(hash_term(term), |id| self.terms[id.0 as usize] == *term)
            .copied()
    }

    /// The id of `f(args)` if it exists, without interning or allocating.
    pub fn find_app(&self, f: Sym, args: &[TermId]) -> Option<TermId> {
        if args.is_empty() {
            return self.lookup(&Term::Sym(f));
        }
        if let Some(key) = small_key(f, args) {
            return self.small.get(&key);
        }
        self.ids
            .find(hash_app(f, args), |id| match &self.terms[id.0 as usize] {
                Term::App(g, a) => *g == f && a[..] == *args,
                _ => false,
            })
            .copied()
    }

    /// A constant.
    pub fn constant(&mut self, name: &str) -> TermId {
        let sym = self.sym(name);
        self.intern(Term::Sym(sym))
    }

    /// An integer term.
    pub fn int(&mut self, value: i64) -> TermId {
        self.intern(Term::Int(value))
    }

    /// A decimal term.
    pub fn float(&mut self, value: f64) -> TermId {
        self.intern(Term::Float(value.to_bits()))
    }

    /// A string term.
    pub fn string(&mut self, value: &str) -> TermId {
        let sym = self.sym(value);
        self.intern(Term::Str(sym))
    }

    /// `functor(args…)`; with no arguments, the constant `functor`.
    pub fn app(&mut self, functor: &str, args: &[TermId]) -> TermId {
        let sym = self.sym(functor);
        self.app_sym(sym, args)
    }

    /// Like [`TermStore::app`] with an interned functor.
    pub fn app_sym(&mut self, functor: Sym, args: &[TermId]) -> TermId {
        self.intern_app(functor, args)
    }

    /// The shape of a term.
    pub fn get(&self, id: TermId) -> &Term {
        &self.terms[id.0 as usize]
    }

    /// Depth and size of a term.
    pub fn shape(&self, id: TermId) -> TermShape {
        self.shapes[id.0 as usize]
    }

    /// The arguments of a compound term (empty for anything else).
    pub fn args(&self, id: TermId) -> &[TermId] {
        match self.get(id) {
            Term::App(_, args) => args,
            _ => &[],
        }
    }

    /// The predicate key of a term used as an atom: functor and arity, or
    /// the constant itself with arity 0. Numbers and strings are not atoms.
    pub fn pred_of(&self, id: TermId) -> Option<Pred> {
        match self.get(id) {
            Term::Sym(s) => Some(Pred { name: *s, arity: 0 }),
            Term::App(f, args) => Some(Pred {
                name: *f,
                arity: args.len() as u32,
            }),
            _ => None,
        }
    }

    /// The number a term denotes, if it is one.
    pub fn number(&self, id: TermId) -> Option<Number> {
        match self.get(id) {
            Term::Int(i) => Some(Number::Int(*i)),
            Term::Float(bits) => Some(Number::Float(f64::from_bits(*bits))),
            _ => None,
        }
    }

    /// A displayable view of a term.
    pub fn show(&self, id: TermId) -> Show<'_> {
        Show { store: self, id }
    }

    /// Total order on terms used for sorted output: numbers by value, then
    /// symbols and strings by text, then compounds by functor, arity and
    /// arguments. Independent of interning order, so output is stable.
    pub fn compare(&self, a: TermId, b: TermId) -> std::cmp::Ordering {
        use std::cmp::Ordering;
        if a == b {
            return Ordering::Equal;
        }
        let rank = |t: &Term| match t {
            Term::Int(_) | Term::Float(_) => 0,
            Term::Sym(_) => 1,
            Term::Str(_) => 2,
            Term::App(..) => 3,
        };
        let (ta, tb) = (self.get(a), self.get(b));
        match (ta, tb) {
            (Term::Sym(x), Term::Sym(y)) | (Term::Str(x), Term::Str(y)) => {
                self.name(*x).cmp(self.name(*y))
            }
            (Term::App(f, xs), Term::App(g, ys)) => self
                .name(*f)
                .cmp(self.name(*g))
                .then_with(|| xs.len().cmp(&ys.len()))
                .then_with(|| {
                    for (x, y) in xs.iter().zip(ys.iter()) {
                        let o = self.compare(*x, *y);
                        if o != Ordering::Equal {
                            return o;
                        }
                    }
                    Ordering::Equal
                }),
            _ => match (self.number(a), self.number(b)) {
                (Some(x), Some(y)) => x.partial_cmp(&y).unwrap_or(Ordering::Equal),
                _ => rank(ta).cmp(&rank(tb)),
            },
        }
    }
}

/// A predicate: name and arity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Pred {
    /// Functor.
    pub name: Sym,
    /// Number of arguments.
    pub arity: u32,
}

/// A number for built-in arithmetic and comparison.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Number {
    /// Exact integer.
    Int(i64),
    /// Decimal.
    Float(f64),
}

impl Number {
    /// As a float (integers convert exactly up to 2^53).
    pub fn as_f64(self) -> f64 {
        match self {
            Number::Int(i) => i as f64,
            Number::Float(f) => f,
        }
    }
}

impl PartialOrd for Number {
    fn partial_cmp(&self, other: &Number) -> Option<std::cmp::Ordering> {
        match (self, other) {
            (Number::Int(a), Number::Int(b)) => Some(a.cmp(b)),
            _ => self.as_f64().partial_cmp(&other.as_f64()),
        }
    }
}

/// A term with the store needed to print it.
pub struct Show<'a> {
    store: &'a TermStore,
    id: TermId,
}

impl fmt::Display for Show<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_term(self.store, self.id, f)
    }
}

fn write_term(store: &TermStore, id: TermId, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    match store.get(id) {
        Term::Sym(s) => f.write_str(store.name(*s)),
        Term::Int(i) => write!(f, "{i}"),
        Term::Float(bits) => write_float(f64::from_bits(*bits), f),
        Term::Str(s) => write!(f, "{:?}", store.name(*s)),
        Term::App(functor, args) => {
            f.write_str(store.name(*functor))?;
            f.write_str("(")?;
            for (i, &a) in args.iter().enumerate() {
                if i > 0 {
                    f.write_str(", ")?;
                }
                write_term(store, a, f)?;
            }
            f.write_str(")")
        }
    }
}

/// Decimals always print with a point so they read back as decimals.
pub(crate) fn write_float(value: f64, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    if value.fract() == 0.0 && value.is_finite() && value.abs() < 1e15 {
        write!(f, "{value:.1}")
    } else {
        write!(f, "{value}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_terms_share_an_id_and_know_their_shape() {
        let mut store = TermStore::new();
        let z = store.constant("cmdrZ");
        let mk = store.constant("medkit");
        let have = store.app("have", &[z, mk]);
        let have2 = store.app("have", &[z, mk]);
        assert_eq!(have, have2);
        let high = store.constant("high");
        let goal = store.app("goal", &[z, have, high]);
        assert_eq!(store.shape(goal), TermShape { depth: 3, size: 6 });
        assert_eq!(
            store.show(goal).to_string(),
            "goal(cmdrZ, have(cmdrZ, medkit), high)"
        );
        assert_ne!(store.int(1), store.float(1.0));
        assert_eq!(store.lookup(&Term::Float(2f64.to_bits())), None);
    }

    #[test]
    fn flat_atoms_keep_their_ids_across_table_growth() {
        let mut store = TermStore::new();
        let ns: Vec<TermId> = (0..300).map(|i| store.int(i)).collect();
        let mut ids = Vec::new();
        for &a in &ns {
            for &b in ns.iter().step_by(7) {
                ids.push(((a, b), store.app("edge", &[a, b])));
            }
        }
        let distinct: std::collections::HashSet<TermId> = ids.iter().map(|x| x.1).collect();
        assert_eq!(distinct.len(), ids.len());
        let edge = store.sym("edge");
        for &((a, b), id) in &ids {
            assert_eq!(store.app("edge", &[a, b]), id);
            assert_eq!(store.find_app(edge, &[a, b]), Some(id));
            assert_eq!(store.args(id), &[a, b]);
        }
        assert_eq!(store.find_app(edge, &[ns[1], ns[1], ns[1]]), None);
    }

    #[test]
    fn comparison_orders_numbers_by_value_and_names_by_text() {
        let mut store = TermStore::new();
        let b = store.constant("b");
        let a = store.constant("a");
        let ten = store.int(10);
        let two = store.float(2.5);
        assert!(store.compare(a, b).is_lt());
        assert!(store.compare(two, ten).is_lt());
        assert!(store.compare(ten, a).is_lt());
    }
}
