//! The broad phase: sweep and prune of axis-aligned bounding boxes.
//!
//! The bounded geometries' boxes are sorted by their lower bound along the
//! axis on which the box centres spread most, and swept in that order: a
//! box is paired only with the boxes that start before it ends along the
//! axis, and a pair is a candidate only if the boxes overlap on the other
//! two axes too. The order is kept from one evaluation to the next, and the
//! pattern-defeating quicksort of `sort_unstable_by` is linear on an input
//! already sorted, so for a scene that moves little between evaluations the
//! cost is O(n + k) for n boxes and k overlaps along the sweep axis
//! (Baraff 1992, Cohen et al. 1995's I-COLLIDE). Half-spaces have no bounds
//! and are paired with every bounded geometry apart from this (O(n) per
//! half-space).

use nalgebra::Vector3;

/// An axis-aligned box: (min, max), relative to O', m.
pub(crate) type Aabb = (Vector3<f64>, Vector3<f64>);

/// The persistent state of the sweep: the bounded geometries in their last
/// sorted order.
#[derive(Debug, Clone)]
pub(crate) struct SweepAndPrune {
    order: Vec<u32>,
}

impl SweepAndPrune {
    /// A sweep over the geometries `bounded` (indices into the boxes).
    pub(crate) fn new(bounded: &[u32]) -> SweepAndPrune {
        SweepAndPrune {
            order: bounded.to_vec(),
        }
    }

    /// Calls `emit(a, b)` for each pair of bounded geometries whose boxes
    /// overlap (closed intervals on all three axes), `a` before `b` in the
    /// sweep order. `boxes` is indexed by geometry.
    pub(crate) fn candidates(&mut self, boxes: &[Aabb], mut emit: impl FnMut(usize, usize)) {
        let n = self.order.len();
        if n < 2 {
            return;
        }
        // The sweep axis: largest spread (variance) of the box centres.
        let (mut sum, mut sum2) = (Vector3::zeros(), Vector3::zeros());
        for &i in &self.order {
            let (lo, hi) = boxes[i as usize];
            let c: Vector3<f64> = 0.5 * (lo + hi);
            sum += c;
            sum2 += c.component_mul(&c);
        }
        let inv = 1.0 / n as f64;
        let spread = sum2 * inv - (sum * inv).component_mul(&(sum * inv));
        let axis = spread.imax();
        let (o1, o2) = ((axis + 1) % 3, (axis + 2) % 3);
        self.order.sort_unstable_by(|&a, &b| {
            boxes[a as usize].0[axis].total_cmp(&boxes[b as usize].0[axis])
        });
        for (s, &a) in self.order.iter().enumerate() {
            let (alo, ahi) = boxes[a as usize];
            for &b in &self.order[s + 1..] {
                let (blo, bhi) = boxes[b as usize];
                if blo[axis] > ahi[axis] {
                    break;
                }
                if blo[o1] <= ahi[o1]
                    && alo[o1] <= bhi[o1]
                    && blo[o2] <= ahi[o2]
                    && alo[o2] <= bhi[o2]
                {
                    emit(a as usize, b as usize);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sweep finds exactly the overlapping pairs a brute-force test
    /// finds, on a seeded random scene.
    #[test]
    fn sweep_equals_all_pairs() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut rand = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let boxes: Vec<Aabb> = (0..200)
            .map(|_| {
                let c = Vector3::new(rand() * 10.0, rand() * 3.0, rand());
                let h = Vector3::new(rand(), rand(), rand()) * 0.4;
                (c - h, c + h)
            })
            .collect();
        let ids: Vec<u32> = (0..200).collect();
        let mut sap = SweepAndPrune::new(&ids);
        for _ in 0..2 {
            let mut found = Vec::new();
            sap.candidates(&boxes, |a, b| found.push((a.min(b), a.max(b))));
            found.sort_unstable();
            let mut brute = Vec::new();
            for a in 0..200 {
                for b in a + 1..200 {
                    let (alo, ahi) = boxes[a];
                    let (blo, bhi) = boxes[b];
                    if (0..3).all(|k| blo[k] <= ahi[k] && alo[k] <= bhi[k]) {
                        brute.push((a, b));
                    }
                }
            }
            assert_eq!(found, brute);
            assert!(!found.is_empty());
        }
    }
}
