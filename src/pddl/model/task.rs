//! [`Task`], the whole typed task, and the operations that build and
//! change it: interning names, adding types, objects, facts and goals.

use super::*;

/// A planning task: a domain and (optionally) a problem, resolved and typed.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    /// The domain's name.
    pub domain_name: String,
    /// The problem's name (empty for a domain checked alone).
    pub problem_name: String,
    /// Declared requirements (without `:`), of domain and problem.
    pub requirements: BTreeSet<String>,
    /// Types; index 0 is `object`.
    pub types: Vec<TypeDef>,
    /// Constants, then objects, then runtime objects.
    pub objects: Vec<Object>,
    /// Predicates.
    pub predicates: Vec<Predicate>,
    /// Functions.
    pub functions: Vec<Function>,
    /// Action schemas.
    pub actions: Vec<Action>,
    /// Derived-predicate rules.
    pub axioms: Vec<Axiom>,
    /// The initial state.
    pub init: Init,
    /// The goals.
    pub goals: Goals,
    /// Open-world quantified goals.
    pub open: Vec<OpenGoal>,
    /// The metric, if any.
    pub metric: Option<Metric>,
    /// PDDL3 state-trajectory constraints (domain and problem).
    pub constraints: crate::pddl::constraints::Constraints,
    /// Cost of violating each preference, by name, read off the metric
    /// (positive = worse), in the metric's minimising sense.
    pub preference_costs: BTreeMap<String, f64>,
    index: Index,
}

#[derive(Clone, Debug, Default, PartialEq)]
struct Index {
    types: BTreeMap<String, TypeId>,
    objects: BTreeMap<String, ObjectId>,
    predicates: BTreeMap<String, PredicateId>,
    functions: BTreeMap<String, FunctionId>,
    actions: BTreeMap<String, usize>,
}

/// Case-folded lookup key of a name.
pub fn key(name: &str) -> String {
    name.to_ascii_lowercase()
}

/// Why [`Task::add_type`] or [`Task::add_runtime_object`] refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum AddError {
    /// The name is taken.
    Exists(String),
    /// The parent or object type does not exist.
    UnknownType(String),
}

impl std::fmt::Display for AddError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AddError::Exists(n) => write!(f, "`{n}` is already defined"),
            AddError::UnknownType(n) => write!(f, "there is no type `{n}`"),
        }
    }
}

impl Default for Task {
    /// The same as [`Task::empty`]: every task has the type `object`.
    fn default() -> Task {
        Task::empty()
    }
}

impl Task {
    /// A task with only the type `object`.
    pub fn empty() -> Task {
        let mut index = Index::default();
        index.types.insert("object".into(), TypeId(0));
        Task {
            domain_name: String::new(),
            problem_name: String::new(),
            requirements: BTreeSet::new(),
            types: vec![TypeDef {
                name: "object".into(),
                parent: None,
                origin: Origin::Builtin,
            }],
            objects: Vec::new(),
            predicates: Vec::new(),
            functions: Vec::new(),
            actions: Vec::new(),
            axioms: Vec::new(),
            init: Init::default(),
            goals: Goals::default(),
            open: Vec::new(),
            metric: None,
            constraints: Default::default(),
            preference_costs: BTreeMap::new(),
            index,
        }
    }

    /// The type named `name` (any case).
    pub fn type_id(&self, name: &str) -> Option<TypeId> {
        self.index.types.get(&key(name)).copied()
    }
    /// The object or constant named `name`.
    pub fn object_id(&self, name: &str) -> Option<ObjectId> {
        self.index.objects.get(&key(name)).copied()
    }
    /// The predicate named `name`.
    pub fn predicate_id(&self, name: &str) -> Option<PredicateId> {
        self.index.predicates.get(&key(name)).copied()
    }
    /// The function named `name`.
    pub fn function_id(&self, name: &str) -> Option<FunctionId> {
        self.index.functions.get(&key(name)).copied()
    }
    /// The action named `name`.
    pub fn action(&self, name: &str) -> Option<&Action> {
        self.index
            .actions
            .get(&key(name))
            .map(|&i| &self.actions[i])
    }

    /// A type by id.
    pub fn type_def(&self, id: TypeId) -> &TypeDef {
        &self.types[id.index()]
    }
    /// An object by id.
    pub fn object(&self, id: ObjectId) -> &Object {
        &self.objects[id.index()]
    }
    /// A predicate by id.
    pub fn predicate(&self, id: PredicateId) -> &Predicate {
        &self.predicates[id.index()]
    }
    /// A function by id.
    pub fn function(&self, id: FunctionId) -> &Function {
        &self.functions[id.index()]
    }

    /// Whether `sub` is `sup` or below it.
    pub fn is_subtype(&self, sub: TypeId, sup: TypeId) -> bool {
        let mut t = Some(sub);
        let mut steps = 0;
        while let Some(id) = t {
            if id == sup {
                return true;
            }
            steps += 1;
            if steps > self.types.len() {
                return false;
            }
            t = self.types.get(id.index()).and_then(|d| d.parent);
        }
        false
    }

    /// Whether object `o` belongs to one of `types`.
    pub fn object_has_type(&self, o: ObjectId, types: &[TypeId]) -> bool {
        self.object(o)
            .types
            .iter()
            .any(|&t| types.iter().any(|&s| self.is_subtype(t, s)))
    }

    /// Every object belonging to one of `types`, in id order.
    pub fn objects_of(&self, types: &[TypeId]) -> Vec<ObjectId> {
        (0..self.objects.len() as u32)
            .map(ObjectId)
            .filter(|&o| self.object_has_type(o, types))
            .collect()
    }

    /// Adds a subtype of `parent` (cindy extension: problems and the
    /// dialogue add types such as `fire-extinguisher - item`).
    pub fn add_type(
        &mut self,
        name: &str,
        parent: TypeId,
        origin: Origin,
    ) -> Result<TypeId, AddError> {
        if self.type_id(name).is_some() {
            return Err(AddError::Exists(name.into()));
        }
        if parent.index() >= self.types.len() {
            return Err(AddError::UnknownType(format!("#{}", parent.0)));
        }
        let id = TypeId(self.types.len() as u32);
        self.types.push(TypeDef {
            name: name.into(),
            parent: Some(parent),
            origin,
        });
        self.index.types.insert(key(name), id);
        Ok(id)
    }

    /// Adds an object of type `ty`.
    pub fn add_object(
        &mut self,
        name: &str,
        ty: TypeId,
        origin: Origin,
    ) -> Result<ObjectId, AddError> {
        if self.object_id(name).is_some() {
            return Err(AddError::Exists(name.into()));
        }
        if ty.index() >= self.types.len() {
            return Err(AddError::UnknownType(format!("#{}", ty.0)));
        }
        let id = ObjectId(self.objects.len() as u32);
        self.objects.push(Object {
            name: name.into(),
            types: vec![ty],
            origin,
        });
        self.index.objects.insert(key(name), id);
        Ok(id)
    }

    /// Adds a system-generated object such as `medkit!1`: the first free
    /// name `BASE!N`.
    pub fn add_runtime_object(&mut self, base: &str, ty: TypeId) -> Result<ObjectId, AddError> {
        let mut n = 1;
        while self.object_id(&format!("{base}!{n}")).is_some() {
            n += 1;
        }
        self.add_object(&format!("{base}!{n}"), ty, Origin::Runtime)
    }

    /// The ground atom `(predicate args…)` by names, checking that the
    /// predicate exists, the count, and that each object fits its parameter.
    pub fn ground_atom(&self, predicate: &str, args: &[&str]) -> Result<GroundAtom, String> {
        let p = self
            .predicate_id(predicate)
            .ok_or_else(|| format!("there is no predicate `{predicate}`"))?;
        let params = &self.predicate(p).params;
        if params.len() != args.len() {
            return Err(format!(
                "predicate `{predicate}` takes {} arguments, not {}",
                params.len(),
                args.len()
            ));
        }
        let mut ids = Vec::with_capacity(args.len());
        for (name, param) in args.iter().zip(params) {
            let o = self
                .object_id(name)
                .ok_or_else(|| format!("there is no object `{name}`"))?;
            if !self.object_has_type(o, &param.types) {
                return Err(format!(
                    "`{name}` does not fit parameter `?{}` of `{predicate}`",
                    param.name
                ));
            }
            ids.push(o);
        }
        Ok(GroundAtom {
            predicate: p,
            args: ids,
        })
    }

    pub(crate) fn add_predicate(&mut self, p: Predicate) -> Result<PredicateId, AddError> {
        if self.predicate_id(&p.name).is_some() {
            return Err(AddError::Exists(p.name));
        }
        let id = PredicateId(self.predicates.len() as u32);
        self.index.predicates.insert(key(&p.name), id);
        self.predicates.push(p);
        Ok(id)
    }

    pub(crate) fn add_function(&mut self, f: Function) -> Result<FunctionId, AddError> {
        if self.function_id(&f.name).is_some() {
            return Err(AddError::Exists(f.name));
        }
        let id = FunctionId(self.functions.len() as u32);
        self.index.functions.insert(key(&f.name), id);
        self.functions.push(f);
        Ok(id)
    }

    pub(crate) fn add_action(&mut self, a: Action) -> Result<(), AddError> {
        if self.action(&a.name).is_some() {
            return Err(AddError::Exists(a.name));
        }
        self.index.actions.insert(key(&a.name), self.actions.len());
        self.actions.push(a);
        Ok(())
    }

    pub(crate) fn set_type_parent(&mut self, t: TypeId, parent: TypeId) {
        self.types[t.index()].parent = Some(parent);
    }
}
