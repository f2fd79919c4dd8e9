//! Prints a recorded graph as straight-line Rust or C: one `let` (or
//! `const double`) per operation reachable from an output, in the order the
//! trace made them (operands first), inputs and constants inline.

use std::fmt::Write as _;

use super::expr::{Graph, Node};
use crate::math::trig;

/// The language printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Lang {
    Rust,
    C,
}

/// Which nodes an output set needs, and the name each gets.
pub(crate) struct Listing<'g> {
    graph: &'g Graph,
    lang: Lang,
    /// `Some(n)`: the node is printed as the variable `x{n}`.
    var: Vec<Option<u32>>,
    /// The nodes printed, in order.
    pub order: Vec<u32>,
    /// Rust: the temporaries are declared in groups (see [`LET_GROUP`]).
    pub grouped: bool,
    /// Rust: the path of the `kane` crate, whose `codegen::{sin, cos}` the
    /// code calls (C: the `kane_sin`, `kane_cos` printed by `c_trig::trig_functions`).
    kane: String,
}

/// Above this many operations a Rust listing declares its temporaries
/// [`LET_GROUP`] at a time (`let (x0, x1, ...);`, each assigned once
/// later) instead of a `let` each: every `let` opens a lexical scope nested
/// in the previous one, and LLVM's debug-info emission recurses once per
/// nesting level (a few thousand overflow the compiler's stack).
pub(crate) const MAX_LETS: usize = 1000;

/// Temporaries per grouped declaration.
pub(crate) const LET_GROUP: usize = 128;

impl<'g> Listing<'g> {
    /// The nodes the `roots` need, operations only (inputs and constants
    /// print inline).
    pub fn new(graph: &'g Graph, roots: &[u32], lang: Lang) -> Listing<'g> {
        let n = graph.nodes.len();
        let mut needed = vec![false; n];
        let mut stack: Vec<u32> = roots.to_vec();
        while let Some(i) = stack.pop() {
            if std::mem::replace(&mut needed[i as usize], true) {
                continue;
            }
            stack.extend(operands(&graph.nodes[i as usize]));
        }
        let mut var = vec![None; n];
        let mut order = Vec::new();
        for (i, node) in graph.nodes.iter().enumerate() {
            let is_op = !matches!(node, Node::Const(_) | Node::Time | Node::Q(_) | Node::U(_));
            if needed[i] && is_op {
                var[i] = Some(order.len() as u32);
                order.push(i as u32);
            }
        }
        let grouped = lang == Lang::Rust && order.len() > MAX_LETS;
        Listing {
            graph,
            lang,
            var,
            order,
            grouped,
            kane: "kane".to_owned(),
        }
    }

    /// Whether the listing computes a sine, and a cosine.
    pub fn uses_sin_cos(&self) -> (bool, bool) {
        let node = |i: &u32| &self.graph.nodes[*i as usize];
        (
            self.order.iter().any(|i| matches!(node(i), Node::Sin(_))),
            self.order.iter().any(|i| matches!(node(i), Node::Cos(_))),
        )
    }

    /// The listing with `kane` as the path of the `kane` crate (Rust).
    pub fn with_kane_path(mut self, kane: &str) -> Listing<'g> {
        self.kane = kane.to_owned();
        self
    }

    /// How node `i` is referred to.
    pub fn name(&self, i: u32) -> String {
        if let Some(v) = self.var[i as usize] {
            return format!("x{v}");
        }
        match self.graph.nodes[i as usize] {
            Node::Const(bits) => literal(f64::from_bits(bits), self.lang),
            Node::Time => "t".to_owned(),
            Node::Q(k) => format!("q[{k}]"),
            Node::U(k) => format!("u[{k}]"),
            _ => unreachable!("operations are variables"),
        }
    }

    /// The right-hand side of node `i`'s definition.
    pub fn definition(&self, i: u32) -> String {
        let n = |a: u32| self.name(a);
        // The crate's own sine and cosine in both languages, the same
        // operations (src/math/trig.rs), so Rust, C and the interpreter
        // agree bit for bit.
        let call = |f: &str, a: u32| match self.lang {
            Lang::Rust => format!("{}::codegen::{f}({})", self.kane, n(a)),
            Lang::C => format!("kane_{f}({})", n(a)),
        };
        match self.graph.nodes[i as usize] {
            Node::Add(a, b) => format!("{} + {}", n(a), n(b)),
            Node::Sub(a, b) => format!("{} - {}", n(a), n(b)),
            Node::Mul(a, b) => format!("{} * {}", n(a), n(b)),
            Node::Div(a, b) => format!("{} / {}", n(a), n(b)),
            Node::Neg(a) => format!("-{}", n(a)),
            Node::Sin(a) => call("sin", a),
            Node::Cos(a) => call("cos", a),
            _ => n(i),
        }
    }

    /// The definitions, one per line, each with `indent`.
    pub fn body(&self, indent: &str) -> String {
        self.body_of(indent, |_| true)
    }

    /// The operations of the listing that depend on `t` alone (no `q`, no
    /// `u`), and of those the ones the rest of the listing or the `roots`
    /// use: the prescribed motions' terms, which all evaluations at one
    /// time share.
    pub fn time_only(&self, roots: &[u32]) -> (Vec<bool>, Vec<u32>) {
        let nodes = &self.graph.nodes;
        let mut time_only = vec![false; nodes.len()];
        for (i, node) in nodes.iter().enumerate() {
            time_only[i] = match node {
                Node::Const(_) | Node::Time => true,
                Node::Q(_) | Node::U(_) => false,
                op => operands(op).iter().all(|&a| time_only[a as usize]),
            };
        }
        let mut used = vec![false; nodes.len()];
        for &i in &self.order {
            if !time_only[i as usize] {
                for a in operands(&nodes[i as usize]) {
                    used[a as usize] = true;
                }
            }
        }
        for &r in roots {
            used[r as usize] = true;
        }
        let frontier = self
            .order
            .iter()
            .copied()
            .filter(|&i| time_only[i as usize] && used[i as usize])
            .collect();
        (time_only, frontier)
    }

    /// The definitions of the nodes `keep` selects, one per line, each with
    /// `indent` (in a grouped listing, all of them: see [`LET_GROUP`]).
    pub fn body_of(&self, indent: &str, keep: impl Fn(u32) -> bool) -> String {
        let mut out = String::new();
        let pairs = self.sin_cos_pairs();
        for (n, &i) in self.order.iter().enumerate() {
            if !self.grouped && !keep(i) {
                continue;
            }
            let v = self.var[i as usize].unwrap_or_default();
            if let Some(&(first, sin, cos, a)) = pairs.get(&i) {
                // Rust: the sine and cosine of one argument in one call (one
                // reduction), at the first of the two; the same bits.
                if first {
                    let _ = writeln!(
                        out,
                        "{indent}let ({}, {}) = {}::codegen::sin_cos({});",
                        self.name(sin),
                        self.name(cos),
                        self.kane,
                        self.name(a)
                    );
                }
                continue;
            }
            let rhs = self.definition(i);
            if self.grouped && n % LET_GROUP == 0 {
                let end = (n + LET_GROUP).min(self.order.len());
                let names: Vec<String> = (n..end).map(|k| format!("x{k}")).collect();
                let _ = writeln!(out, "{indent}let ({},);", names.join(", "));
            }
            match self.lang {
                Lang::Rust if self.grouped => writeln!(out, "{indent}x{v} = {rhs};"),
                Lang::Rust => writeln!(out, "{indent}let x{v} = {rhs};"),
                Lang::C => writeln!(out, "{indent}const double x{v} = {rhs};"),
            }
            .unwrap_or(());
        }
        out
    }
}

impl Listing<'_> {
    /// Rust, not grouped: the listed `Sin(a)` and `Cos(a)` nodes of one
    /// argument `a`, each mapped to (whether it comes first, the sine, the
    /// cosine, `a`). (A grouped listing declares its variables group by
    /// group, so it keeps the two calls.)
    fn sin_cos_pairs(&self) -> std::collections::HashMap<u32, (bool, u32, u32, u32)> {
        let mut pairs = std::collections::HashMap::new();
        if self.lang != Lang::Rust || self.grouped {
            return pairs;
        }
        let (mut sin_of, mut cos_of) = (
            std::collections::HashMap::new(),
            std::collections::HashMap::new(),
        );
        for &i in &self.order {
            match self.graph.nodes[i as usize] {
                Node::Sin(a) => {
                    sin_of.insert(a, i);
                }
                Node::Cos(a) => {
                    cos_of.insert(a, i);
                }
                _ => {}
            }
        }
        for (a, &s) in &sin_of {
            if let Some(&c) = cos_of.get(a) {
                // Nodes are listed in creation order: the lower index first.
                pairs.insert(s, (s < c, s, c, *a));
                pairs.insert(c, (c < s, s, c, *a));
            }
        }
        pairs
    }
}

fn operands(node: &Node) -> Vec<u32> {
    match *node {
        Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) => vec![a, b],
        Node::Neg(a) | Node::Sin(a) | Node::Cos(a) => vec![a],
        _ => vec![],
    }
}

/// A constant that reads back as the same `f64` (the shortest such
/// decimal), negative ones in parentheses.
fn literal(x: f64, lang: Lang) -> String {
    if x.is_nan() {
        return match lang {
            Lang::Rust => "f64::NAN".into(),
            Lang::C => "NAN".into(),
        };
    }
    if x.is_infinite() {
        let s = match lang {
            Lang::Rust => "f64::INFINITY",
            Lang::C => "INFINITY",
        };
        return if x > 0.0 { s.into() } else { format!("(-{s})") };
    }
    let s = format!("{x:?}");
    // `{:?}` writes `1e-13`, `2.0`, `0.1`: all valid in both languages.
    if x < 0.0 { format!("({s})") } else { s }
}

/// Counts of the operations a listing performs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OperationCount {
    /// Additions.
    pub add: usize,
    /// Subtractions.
    pub sub: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Negations.
    pub neg: usize,
    /// Sines and cosines.
    pub functions: usize,
}

impl OperationCount {
    /// All operations: `+ − · / neg` and function calls.
    pub fn total(&self) -> usize {
        self.add + self.sub + self.mul + self.div + self.neg + self.functions
    }

    pub(crate) fn of(listing: &Listing<'_>) -> OperationCount {
        let mut c = OperationCount::default();
        for &i in &listing.order {
            match listing.graph.nodes[i as usize] {
                Node::Add(..) => c.add += 1,
                Node::Sub(..) => c.sub += 1,
                Node::Mul(..) => c.mul += 1,
                Node::Div(..) => c.div += 1,
                Node::Neg(..) => c.neg += 1,
                Node::Sin(_) | Node::Cos(_) => c.functions += 1,
                _ => {}
            }
        }
        c
    }
}

/// Evaluates the listed nodes at `(t, q, u)`: the graph read as a program
/// (the reference the printed code is checked against).
pub(crate) fn interpret(graph: &Graph, t: f64, q: &[f64], u: &[f64]) -> Vec<f64> {
    let mut v = vec![0.0; graph.nodes.len()];
    for (i, node) in graph.nodes.iter().enumerate() {
        let x = |a: u32| v[a as usize];
        v[i] = match *node {
            Node::Const(bits) => f64::from_bits(bits),
            Node::Time => t,
            Node::Q(k) => q[k as usize],
            Node::U(k) => u[k as usize],
            Node::Add(a, b) => x(a) + x(b),
            Node::Sub(a, b) => x(a) - x(b),
            Node::Mul(a, b) => x(a) * x(b),
            Node::Div(a, b) => x(a) / x(b),
            Node::Neg(a) => -x(a),
            Node::Sin(a) => trig::sin(x(a)),
            Node::Cos(a) => trig::cos(x(a)),
        };
    }
    v
}
