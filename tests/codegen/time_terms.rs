//! The time terms of generated du/dt (the parts that depend on `t` alone):
//! split off, cached by `GeneratedSystem` and reused at the same time, they
//! give the uncached derivative bit for bit.

use crate::agreement::random_state;
use crate::common::Rng;
use crate::regenerate;
use kane::codegen::{self, GeneratedEquations, GeneratedSystem};
use kane::models::space_robot::SpaceRobotEquations;
use kane::ode::OdeSystem;

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Evaluations at repeated, changing and signed-zero times, through the
/// cache, are the uncached `state_derivative`'s to the last bit.
#[test]
fn cached_time_terms_give_the_uncached_derivative_bit_for_bit() {
    let model = regenerate::space_robot();
    let e = SpaceRobotEquations;
    assert!(e.time_terms_len() > 0);
    let mut system = GeneratedSystem::new(SpaceRobotEquations);
    let mut rng = Rng(5);
    let (mut cached, mut fresh) = (vec![0.0; 13], vec![0.0; 13]);
    let (t1, t2) = (rng.range(0.0, 300.0), rng.range(0.0, 300.0));
    let times = [t1, t1, t2, t1, t1, 0.0, -0.0, 0.0, 1e-300, t2, t2];
    for t in times {
        let (_, q, u) = random_state(&model, &mut rng);
        let y: Vec<f64> = q.iter().chain(&u).copied().collect();
        system.rhs(t, &y, &mut cached).unwrap();
        e.state_derivative(t, &y, &mut fresh).unwrap();
        assert_eq!(bits(&cached), bits(&fresh), "t = {t:e}");
    }
    // -0 and +0 give different time terms (sin(-0) = -0): each is its own.
    let mut tt_plus = vec![0.0; e.time_terms_len()];
    let mut tt_minus = tt_plus.clone();
    e.time_terms_unchecked(0.0, &mut tt_plus);
    e.time_terms_unchecked(-0.0, &mut tt_minus);
    assert_ne!(bits(&tt_plus), bits(&tt_minus));
}

/// `udot_with_time_terms` is `udot` split in two, and a time-term slice of
/// the wrong length is not used; equations without time terms (a chain)
/// have none and keep the trait's defaults.
#[test]
fn the_split_is_udot_and_wrong_lengths_fall_back_to_it() {
    let model = regenerate::space_robot();
    let e = SpaceRobotEquations;
    let mut rng = Rng(9);
    let (mut a, mut b, mut c) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    let mut tt = [0.0; SpaceRobotEquations::TIME_TERMS];
    for _ in 0..100 {
        let (t, q, u) = random_state(&model, &mut rng);
        let (q, u): ([f64; 7], [f64; 6]) = (q.try_into().unwrap(), u.try_into().unwrap());
        SpaceRobotEquations::udot(t, &q, &u, &mut a).unwrap();
        SpaceRobotEquations::time_terms(t, &mut tt);
        SpaceRobotEquations::udot_with_time_terms(&tt, &q, &u, &mut b).unwrap();
        assert_eq!(bits(&a), bits(&b));
        // One entry short: formed from t instead.
        e.udot_with_time_terms_unchecked(t, &tt[1..], &q, &u, &mut c)
            .unwrap();
        assert_eq!(bits(&a), bits(&c));
    }
    let chain = codegen::generate(&regenerate::chain12(), "chain12").unwrap();
    assert!(!chain.rust("kane").contains("time_terms"));
}
