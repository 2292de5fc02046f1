//! The walk over terms: operator chains with their heights (the depth
//! guard), prefix `-`, primaries, numbers and strings with their escapes.

use super::{Builder, Built, Child, Kind, Syntax, starts_operand};
use crate::diag::Diagnostic;
use crate::source::Span;
use crate::syntax::kb::ast::*;
use crate::syntax::kb::codes;
use pest::iterators::{Pair, Pairs};
use std::iter::Peekable;

impl Builder {
    /// An `expr` pair: see [`Builder::flat_expr`].
    pub(super) fn expr_with_height<R: Syntax>(&mut self, pair: Pair<R>) -> Built<(Term, usize)> {
        let span = self.span(&pair);
        self.flat_expr(&mut pair.into_inner().peekable(), span)
    }

    /// The next child of a node: a whole term, or any other pair. A term is
    /// one `expr` pair from [`KbParser`]; [`FastKbParser`]'s `expr` is
    /// silent, so there its pieces (operands, prefix `-`s, operators) lie
    /// flat among the node's other children, and one term ends at an
    /// operand that no operator follows.
    pub(super) fn child<'i, R: Syntax>(
        &mut self,
        inner: &mut Peekable<Pairs<'i, R>>,
    ) -> Option<Built<Child<'i, R>>> {
        let next = inner.peek()?;
        let kind = next.as_rule().kind();
        if kind == Kind::expr {
            let pair = inner.next()?;
            return Some(self.expr_with_height(pair).map(|(t, h)| Child::Term(t, h)));
        }
        if !starts_operand(kind) {
            return inner.next().map(|p| Ok(Child::Pair(p)));
        }
        let span = self.span(next);
        Some(self.flat_expr(inner, span).map(|(t, h)| Child::Term(t, h)))
    }

    /// One term from `inner` (an `expr` pair's children, a `group`'s, or
    /// the fast parser's flat pieces among a node's children): operands
    /// with prefix `-`s, joined by operators, with precedence applied:
    /// `* / mod` first, then `+ -`, each to the left. `span` is where the
    /// term starts, for the (internal) error when it is malformed.
    pub(super) fn flat_expr<R: Syntax>(
        &mut self,
        inner: &mut Peekable<Pairs<'_, R>>,
        span: Span,
    ) -> Built<(Term, usize)> {
        let first = self.operand(inner, span)?;
        let mut ops: Vec<ArithOp> = Vec::new();
        // Most terms are a single operand: no lists to build.
        if !self.operator(inner, &mut ops) {
            return Ok(first);
        }
        let mut operands = vec![first];
        loop {
            operands.push(self.operand(inner, span)?);
            if !self.operator(inner, &mut ops) {
                break;
            }
        }
        if operands.len() != ops.len() + 1 {
            return Err(Diagnostic::error(codes::SYNTAX, "expected a term").with_primary(span, ""));
        }
        // Fold products into sums' operands, then fold the sums.
        let mut operands = operands.into_iter();
        let Some(first) = operands.next() else {
            return Err(Diagnostic::error(codes::SYNTAX, "expected a term").with_primary(span, ""));
        };
        let mut sum_terms = vec![first];
        let mut sum_ops = Vec::new();
        for (op, operand) in ops.into_iter().zip(operands) {
            if matches!(op, ArithOp::Add | ArithOp::Sub) {
                sum_ops.push(op);
                sum_terms.push(operand);
            } else if let Some(lhs) = sum_terms.pop() {
                sum_terms.push(self.arith(op, lhs, operand)?);
            }
        }
        let mut terms = sum_terms.into_iter();
        let Some(mut acc) = terms.next() else {
            return Err(Diagnostic::error(codes::SYNTAX, "expected a term").with_primary(span, ""));
        };
        for (op, operand) in sum_ops.into_iter().zip(terms) {
            acc = self.arith(op, acc, operand)?;
        }
        Ok(acc)
    }

    /// One operand under its prefix `-`s. Punctuation pairs (the named
    /// parser's parentheses around a nested `expr`) are skipped.
    pub(super) fn operand<R: Syntax>(
        &mut self,
        inner: &mut Peekable<Pairs<'_, R>>,
        span: Span,
    ) -> Built<(Term, usize)> {
        let mut negs = Vec::new();
        for p in inner.by_ref() {
            match p.as_rule().kind() {
                Kind::Other => {}
                Kind::neg => negs.push(self.span(&p)),
                _ => return self.negated(negs, p),
            }
        }
        Err(Diagnostic::error(codes::SYNTAX, "expected a term").with_primary(span, ""))
    }

    /// Takes the operator after an operand, if one follows (skipping the
    /// named parser's closing parenthesis of a nested `expr`).
    pub(super) fn operator<R: Syntax>(
        &mut self,
        inner: &mut Peekable<Pairs<'_, R>>,
        ops: &mut Vec<ArithOp>,
    ) -> bool {
        while inner
            .peek()
            .is_some_and(|p| p.as_rule().kind() == Kind::Other)
        {
            inner.next();
        }
        let Some(p) = inner.next_if(|p| p.as_rule().kind() == Kind::bin_op) else {
            return false;
        };
        ops.push(match p.as_str() {
            "+" => ArithOp::Add,
            "-" => ArithOp::Sub,
            "*" => ArithOp::Mul,
            "/" => ArithOp::Div,
            _ => ArithOp::Mod,
        });
        true
    }

    pub(super) fn arith(
        &self,
        op: ArithOp,
        lhs: (Term, usize),
        rhs: (Term, usize),
    ) -> Built<(Term, usize)> {
        let height = lhs.1.max(rhs.1) + 1;
        let span = lhs.0.span.to(rhs.0.span);
        self.check_depth(height, span)?;
        let kind = TermKind::Arith {
            op,
            lhs: Box::new(lhs.0),
            rhs: Box::new(rhs.0),
        };
        Ok((Term { kind, span }, height))
    }

    pub(super) fn check_depth(&self, height: usize, span: Span) -> Built<()> {
        if height > self.max_depth {
            return Err(Diagnostic::error(codes::TOO_DEEP, "terms nest too deeply")
                .with_primary(
                    span,
                    format!(
                        "this term nests {height} levels deep (the limit is {})",
                        self.max_depth
                    ),
                )
                .with_help("split the expression, or raise the nesting limit (`--max-depth`)"));
        }
        Ok(())
    }

    /// A primary term under the `-`s written before it. A `-` directly on
    /// a number literal folds into the literal (`-3` is the integer −3).
    pub(super) fn negated<R: Syntax>(
        &mut self,
        mut negs: Vec<Span>,
        primary: Pair<R>,
    ) -> Built<(Term, usize)> {
        let negated_literal = !negs.is_empty() && primary.as_rule().kind() == Kind::numeral;
        let (mut term, mut height) = if negated_literal {
            let primary_span = self.span(&primary);
            let minus = negs.pop().unwrap_or(primary_span);
            let (t, h) = self.number(&primary, true)?;
            (
                Term {
                    span: minus.to(t.span),
                    ..t
                },
                h,
            )
        } else {
            self.primary(primary)?
        };
        while let Some(minus) = negs.pop() {
            height += 1;
            let span = minus.to(term.span);
            self.check_depth(height, span)?;
            term = Term {
                kind: TermKind::Neg(Box::new(term)),
                span,
            };
        }
        Ok((term, height))
    }

    pub(super) fn primary<R: Syntax>(&mut self, pair: Pair<R>) -> Built<(Term, usize)> {
        let span = self.span(&pair);
        let leaf = |kind| Ok((Term { kind, span }, 1));
        match pair.as_rule().kind() {
            Kind::numeral => self.number(&pair, false),
            Kind::string => leaf(TermKind::String(self.string(pair)?)),
            Kind::wildcard => leaf(TermKind::Wildcard),
            Kind::variable => Ok((self.variable(&pair), 1)),
            Kind::expr => self.expr_with_height(pair),
            Kind::group => {
                let span = self.span(&pair);
                self.flat_expr(&mut pair.into_inner().peekable(), span)
            }
            Kind::compound => {
                let mut functor = None;
                let mut args = Vec::new();
                let mut height = 0;
                let mut inner = pair.into_inner().peekable();
                while let Some(child) = self.child(&mut inner) {
                    match child? {
                        Child::Term(t, h) => {
                            height = height.max(h);
                            args.push(t);
                        }
                        Child::Pair(p) if p.as_rule().kind() == Kind::symbol => {
                            functor = Some(self.ident(&p)?)
                        }
                        Child::Pair(_) => {}
                    }
                }
                let Some(functor) = functor else {
                    return Err(
                        Diagnostic::error(codes::SYNTAX, "compound term without a name")
                            .with_primary(span, ""),
                    );
                };
                if args.is_empty() {
                    return leaf(TermKind::Symbol(functor.name));
                }
                self.check_depth(height + 1, span)?;
                Ok((
                    Term {
                        kind: TermKind::Compound { functor, args },
                        span,
                    },
                    height + 1,
                ))
            }
            Kind::set => {
                let mut items = Vec::new();
                let mut height = 0;
                let mut inner = pair.into_inner().peekable();
                while let Some(child) = self.child(&mut inner) {
                    if let Child::Term(t, h) = child? {
                        height = height.max(h);
                        items.push(t);
                    }
                }
                self.check_depth(height + 1, span)?;
                Ok((
                    Term {
                        kind: TermKind::Set(items),
                        span,
                    },
                    height + 1,
                ))
            }
            other => Err(self.internal(&pair, other)),
        }
    }

    pub(super) fn number<R: Syntax>(&self, pair: &Pair<R>, negative: bool) -> Built<(Term, usize)> {
        let span = self.span(pair);
        let text = pair.as_str();
        let kind = if !text.contains('.') {
            let value: i128 = text.parse().map_err(|_| number_range(span))?;
            let value = if negative { -value } else { value };
            TermKind::Integer(i64::try_from(value).map_err(|_| number_range(span))?)
        } else {
            let value: f64 = text.parse().map_err(|_| number_range(span))?;
            if !value.is_finite() {
                return Err(number_range(span));
            }
            TermKind::Decimal(if negative { -value } else { value })
        };
        Ok((Term { kind, span }, 1))
    }

    /// Decodes a string literal's escapes: `\"`, `\\`, `\n`, `\t`, `\r`,
    /// `\u{…}`.
    pub(super) fn string<R: Syntax>(&self, pair: Pair<R>) -> Built<String> {
        let body = pair
            .into_inner()
            .find(|p| p.as_rule().kind() == Kind::string_body);
        let Some(body) = body else {
            return Ok(String::new());
        };
        let start = self.offset + body.as_span().start();
        decode_escapes(body.as_str()).map_err(|(at, len)| {
            Diagnostic::error(codes::BAD_ESCAPE, "unknown escape in a string")
                .with_primary(
                    Span::new(self.source, start + at, start + at + len),
                    "not a known escape",
                )
                .with_help("the escapes are `\\\"`, `\\\\`, `\\n`, `\\t`, `\\r` and `\\u{…}`")
        })
    }
}

/// A lone term used as a condition: an atom (name or compound) or a
/// variable.
pub(super) fn term_literal(term: Term) -> Built<Literal> {
    let span = term.span;
    match term.kind {
        TermKind::Compound { functor, args } => Ok(Literal::Positive(Atom {
            predicate: functor,
            args,
            span,
        })),
        TermKind::Symbol(name) => Ok(Literal::Positive(Atom {
            predicate: Ident { name, span },
            args: Vec::new(),
            span,
        })),
        TermKind::Variable(_) | TermKind::Wildcard => Ok(Literal::Variable(term)),
        _ => Err(Diagnostic::error(codes::SYNTAX, "this is not a condition")
            .with_primary(span, "a term on its own")
            .with_help("a condition is an atom such as `p(X)`, `not p(X)`, a comparison such as `X < 3`, or a variable bound to an atom")),
    }
}

/// Decodes escapes; on failure returns the byte offset and length of the bad
/// escape within `body`.
pub(super) fn decode_escapes(body: &str) -> Result<String, (usize, usize)> {
    let mut out = String::with_capacity(body.len());
    let mut chars = body.char_indices();
    while let Some((i, c)) = chars.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        let Some((_, e)) = chars.next() else {
            return Err((i, 1));
        };
        match e {
            '"' => out.push('"'),
            '\\' => out.push('\\'),
            'n' => out.push('\n'),
            't' => out.push('\t'),
            'r' => out.push('\r'),
            'u' => {
                let rest = &body[i + 2..];
                let close = rest.find('}');
                let code = close
                    .filter(|_| rest.starts_with('{'))
                    .and_then(|end| u32::from_str_radix(&rest[1..end], 16).ok())
                    .and_then(char::from_u32);
                match (code, close) {
                    (Some(ch), Some(end)) => {
                        out.push(ch);
                        // Skip `{…}`.
                        for _ in 0..rest[..=end].chars().count() {
                            chars.next();
                        }
                    }
                    _ => return Err((i, 2)),
                }
            }
            other => return Err((i, 1 + other.len_utf8())),
        }
    }
    Ok(out)
}

pub(super) fn number_range(span: Span) -> Diagnostic {
    Diagnostic::error(codes::NUMBER_RANGE, "number out of range")
        .with_primary(span, "too large")
        .with_help("integers are 64-bit (up to 9223372036854775807); decimals must be finite")
}
