//! The expression graph a tracing run records: a hash-consed DAG of scalar
//! operations on the inputs `t`, `q`, `u` and constants.
//!
//! Every node is created once (a second `a * b` returns the first one's
//! handle), which is common-subexpression elimination by construction.
//! Operations on constants are folded, and the exact identities of IEEE
//! arithmetic on finite values are applied as nodes are made: `x + 0 = x`,
//! `x · 1 = x`, `x · 0 = 0`, `x · (−1) = −x`, `x − x = 0`, `−(−x) = x`,
//! `x + (−y) = x − y`, `(−x) · y = −(x · y)`, `x / 1 = x`, `0 / x = 0`.
//! None of them changes a finite result: the graph computes what the traced
//! algorithm computes, with the zero entries of inertias and axes and the
//! unit factors gone. Operands of `+` and `·` are ordered so that `a + b`
//! and `b + a` are one node.

use std::cell::RefCell;
use std::collections::HashMap;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// One operation of the graph; operands are indices of earlier nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum Node {
    /// A constant (its bits, so that the node hashes).
    Const(u64),
    /// The time `t`.
    Time,
    /// `q[i]`.
    Q(u32),
    /// `u[i]`.
    U(u32),
    Add(u32, u32),
    Sub(u32, u32),
    Mul(u32, u32),
    Div(u32, u32),
    Neg(u32),
    Sin(u32),
    Cos(u32),
}

/// The graph: nodes in creation order (operands before their uses) and the
/// index of every node by its content.
#[derive(Debug, Default)]
pub(crate) struct Graph {
    pub nodes: Vec<Node>,
    index: HashMap<Node, u32>,
}

// Guards, not float patterns: `x == 0.0` says which zeros match (both).
#[allow(clippy::redundant_guards)]
impl Graph {
    fn intern(&mut self, node: Node) -> u32 {
        if let Some(&i) = self.index.get(&node) {
            return i;
        }
        let i = self.nodes.len() as u32;
        self.nodes.push(node);
        self.index.insert(node, i);
        i
    }

    fn constant_of(&self, i: u32) -> Option<f64> {
        match self.nodes[i as usize] {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    fn negated(&self, i: u32) -> Option<u32> {
        match self.nodes[i as usize] {
            Node::Neg(a) => Some(a),
            _ => None,
        }
    }

    fn constant(&mut self, x: f64) -> u32 {
        // One zero: −0 and +0 give the same results wherever the graph
        // uses them (sums and products of finite values).
        let x = if x == 0.0 { 0.0 } else { x };
        self.intern(Node::Const(x.to_bits()))
    }

    fn add(&mut self, a: u32, b: u32) -> u32 {
        match (self.constant_of(a), self.constant_of(b)) {
            (Some(x), Some(y)) => return self.constant(x + y),
            (Some(x), None) if x == 0.0 => return b,
            (None, Some(y)) if y == 0.0 => return a,
            _ => {}
        }
        if let Some(nb) = self.negated(b) {
            return self.sub(a, nb);
        }
        if let Some(na) = self.negated(a) {
            return self.sub(b, na);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Add(a, b))
    }

    fn sub(&mut self, a: u32, b: u32) -> u32 {
        if a == b {
            return self.constant(0.0);
        }
        match (self.constant_of(a), self.constant_of(b)) {
            (Some(x), Some(y)) => return self.constant(x - y),
            (Some(x), None) if x == 0.0 => return self.neg(b),
            (None, Some(y)) if y == 0.0 => return a,
            _ => {}
        }
        if let Some(nb) = self.negated(b) {
            return self.add(a, nb);
        }
        self.intern(Node::Sub(a, b))
    }

    fn mul(&mut self, a: u32, b: u32) -> u32 {
        match (self.constant_of(a), self.constant_of(b)) {
            (Some(x), Some(y)) => return self.constant(x * y),
            (Some(x), _) | (_, Some(x)) if x == 0.0 => return self.constant(0.0),
            (Some(x), None) if x == 1.0 => return b,
            (None, Some(y)) if y == 1.0 => return a,
            (Some(x), None) if x == -1.0 => return self.neg(b),
            (None, Some(y)) if y == -1.0 => return self.neg(a),
            _ => {}
        }
        match (self.negated(a), self.negated(b)) {
            (Some(na), Some(nb)) => return self.mul(na, nb),
            (Some(na), None) => {
                let p = self.mul(na, b);
                return self.neg(p);
            }
            (None, Some(nb)) => {
                let p = self.mul(a, nb);
                return self.neg(p);
            }
            (None, None) => {}
        }
        // A negative constant factor comes out as a negation, so that
        // `(−2) x` and `2 x` share their product.
        if let Some(x) = self.constant_of(a).filter(|x| *x < 0.0) {
            let c = self.constant(-x);
            let p = self.mul(c, b);
            return self.neg(p);
        }
        if let Some(y) = self.constant_of(b).filter(|y| *y < 0.0) {
            let c = self.constant(-y);
            let p = self.mul(a, c);
            return self.neg(p);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Mul(a, b))
    }

    fn div(&mut self, a: u32, b: u32) -> u32 {
        match (self.constant_of(a), self.constant_of(b)) {
            (Some(x), Some(y)) => return self.constant(x / y),
            (Some(x), None) if x == 0.0 => return self.constant(0.0),
            (None, Some(y)) if y == 1.0 => return a,
            _ => {}
        }
        self.intern(Node::Div(a, b))
    }

    fn neg(&mut self, a: u32) -> u32 {
        if let Some(x) = self.constant_of(a) {
            return self.constant(-x);
        }
        if let Some(na) = self.negated(a) {
            return na;
        }
        self.intern(Node::Neg(a))
    }

    fn unary(&mut self, a: u32, node: fn(u32) -> Node, f: fn(f64) -> f64) -> u32 {
        match self.constant_of(a) {
            Some(x) => self.constant(f(x)),
            None => self.intern(node(a)),
        }
    }
}

thread_local! {
    /// The graph of the tracing run under way on this thread
    /// ([`trace`] sets it up and takes it down).
    static GRAPH: RefCell<Graph> = RefCell::new(Graph::default());
}

fn with<R>(f: impl FnOnce(&mut Graph) -> R) -> R {
    GRAPH.with(|g| f(&mut g.borrow_mut()))
}

/// Runs `f` with a fresh graph on this thread and returns its result with
/// the graph it recorded.
pub(crate) fn trace<R>(f: impl FnOnce() -> R) -> (R, Graph) {
    with(|g| *g = Graph::default());
    let r = f();
    let graph = with(std::mem::take);
    (r, graph)
}

/// A scalar of a tracing run: the handle of a node of this thread's graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Sym(pub u32);

impl Sym {
    /// The constant `x`.
    pub fn constant(x: f64) -> Sym {
        Sym(with(|g| g.constant(x)))
    }
    /// The time input.
    pub fn time() -> Sym {
        Sym(with(|g| g.intern(Node::Time)))
    }
    /// The input `q[i]`.
    pub fn q(i: usize) -> Sym {
        Sym(with(|g| g.intern(Node::Q(i as u32))))
    }
    /// The input `u[i]`.
    pub fn u(i: usize) -> Sym {
        Sym(with(|g| g.intern(Node::U(i as u32))))
    }
    /// The constant value, if the node is one.
    #[cfg(test)]
    pub fn as_constant(self) -> Option<f64> {
        with(|g| g.constant_of(self.0))
    }
    pub fn sin(self) -> Sym {
        Sym(with(|g| g.unary(self.0, Node::Sin, crate::math::trig::sin)))
    }
    pub fn cos(self) -> Sym {
        Sym(with(|g| g.unary(self.0, Node::Cos, crate::math::trig::cos)))
    }
}

macro_rules! binary {
    ($tr:ident, $f:ident) => {
        impl $tr for Sym {
            type Output = Sym;
            fn $f(self, b: Sym) -> Sym {
                Sym(with(|g| g.$f(self.0, b.0)))
            }
        }
    };
}
binary!(Add, add);
binary!(Sub, sub);
binary!(Mul, mul);
binary!(Div, div);

impl Neg for Sym {
    type Output = Sym;
    fn neg(self) -> Sym {
        Sym(with(|g| g.neg(self.0)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identities_fold_and_repeats_share_a_node() {
        let ((), g) = trace(|| {
            let (x, y) = (Sym::q(0), Sym::u(1));
            let (zero, one) = (Sym::constant(0.0), Sym::constant(1.0));
            assert_eq!(x + zero, x);
            assert_eq!(x * one, x);
            assert_eq!((x * zero).as_constant(), Some(0.0));
            assert_eq!(x * y, y * x);
            assert_eq!(x + y, y + x);
            assert_eq!(x - x, zero);
            assert_eq!(-(-x), x);
            assert_eq!(x + (-y), x - y);
            assert_eq!((-x) * y, -(x * y));
            assert_eq!(x * Sym::constant(-2.0), -(x * Sym::constant(2.0)));
            assert_eq!(Sym::constant(-3.0) * y, -(Sym::constant(3.0) * y));
            assert_eq!(
                (Sym::constant(2.0) * Sym::constant(3.0)).as_constant(),
                Some(6.0)
            );
            assert_eq!(Sym::constant(0.0).cos().as_constant(), Some(1.0));
            assert_eq!(x / one, x);
            assert_eq!(x - zero, x);
            assert_eq!(zero - x, -x);
            assert_eq!(x - (-y), x + y);
        });
        // Two inputs, seven constants (0, 1, −2, 2, −3, 3, 6) and ten
        // distinct operations (x y, x + y, −x, −y, x − y, −(x y), 2 x,
        // −(2 x), 3 y, −(3 y)): every repeat above shared a node.
        assert_eq!(g.nodes.len(), 19, "{:?}", g.nodes);
    }
}
