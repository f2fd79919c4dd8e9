//! The frame queries and the centroidal quantities allocate nothing once
//! the model, workspace and output matrices exist, and a frame Jacobian
//! costs O(depth): its time does not grow with the bodies off its path.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use kane::kinematics::{Components, FrameRef};
use kane::urdf::{self, UrdfOptions};
use kane::{Body, Joint, ModelBuilder, Parent, Workspace};
use nalgebra::{DMatrix, Isometry3, Vector3};

/// Counts allocations per thread (tests run in parallel).
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_in(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(|c| c.get());
    f();
    ALLOCATIONS.with(|c| c.get()) - before
}

#[test]
fn frame_queries_and_centroidal_quantities_allocate_nothing() {
    let model = urdf::load_file(
        "tests/data/urdf/anymal_c/anymal.urdf",
        &UrdfOptions::floating_base(),
    )
    .unwrap()
    .build()
    .unwrap();
    let (nu, q) = (model.nu(), model.neutral_q());
    let u: Vec<f64> = (0..nu).map(|i| 0.1 * i as f64 - 0.5).collect();
    let mut ws = Workspace::new(&model);
    let (mut j, mut j_g, mut a_g) = (
        DMatrix::zeros(6, nu),
        DMatrix::zeros(3, nu),
        DMatrix::zeros(6, nu),
    );
    let foot = model.frame_id("LF_FOOT").unwrap();
    let base = model.body_ids().next().unwrap();
    let n = allocations_in(|| {
        let kin = model.kinematics(&mut ws, 0.0, &q, &u).unwrap();
        for target in [
            FrameRef::from(foot),
            FrameRef::from(base),
            FrameRef::Point {
                body: base,
                point: Vector3::x(),
            },
        ] {
            for c in [Components::World, Components::Local] {
                kin.frame_jacobian(target, c, &mut j).unwrap();
                std::hint::black_box(kin.frame_pose(target).unwrap());
                std::hint::black_box(kin.frame_velocity(target, c).unwrap());
                std::hint::black_box(kin.frame_bias_acceleration(target, c).unwrap());
                std::hint::black_box(kin.frame_prescribed_velocity(target, c).unwrap());
                std::hint::black_box(kin.frame_prescribed_acceleration(target, c).unwrap());
            }
        }
        std::hint::black_box(
            model
                .centroidal_momentum_matrix(&mut ws, 0.0, &q, &u, &mut a_g)
                .unwrap(),
        );
        std::hint::black_box(
            model
                .center_of_mass_jacobian(&mut ws, 0.0, &q, &u, &mut j_g)
                .unwrap(),
        );
    });
    assert_eq!(n, 0);
}

#[test]
fn a_frame_jacobian_costs_its_depth_not_the_model_size() {
    // A star: one short chain (the measured frame, depth 2) beside a long
    // chain of `extra` bodies. The frame's Jacobian walks its own path only:
    // its time at 2000 extra bodies stays within a small factor of the one at
    // 20 (the zeroing of the 6 x nu output is the only O(nu) part; at
    // nu = 2000 it is 12000 stores, timed separately and subtracted).
    let time = |extra: usize| {
        let mut b = ModelBuilder::new();
        let body = |name: String| Body::sphere(name, 1.0, 0.1).unwrap();
        let s0 = b
            .add_body(
                body("s0".into()),
                Parent::Ground,
                Joint::revolute("j_s0", Vector3::z()),
            )
            .unwrap();
        let s1 = b
            .add_body(
                body("s1".into()),
                s0,
                Joint::revolute("j_s1", Vector3::x())
                    .with_parent_placement(Isometry3::translation(0.3, 0.0, 0.0)),
            )
            .unwrap();
        let tip = b
            .add_frame("tip", s1, Isometry3::translation(0.2, 0.0, 0.0))
            .unwrap();
        let mut parent = Parent::Ground;
        for k in 0..extra {
            let id = b
                .add_body(
                    body(format!("c{k}")),
                    parent,
                    Joint::revolute(format!("j_c{k}"), Vector3::y())
                        .with_parent_placement(Isometry3::translation(0.0, 0.1, 0.0)),
                )
                .unwrap();
            parent = Parent::Body(id);
        }
        let model = b.build().unwrap();
        let (q, u) = (vec![0.3; model.nq()], vec![0.2; model.nu()]);
        let mut ws = Workspace::new(&model);
        let kin = model.kinematics(&mut ws, 0.0, &q, &u).unwrap();
        let mut j = DMatrix::zeros(6, model.nu());
        let reps = 2000;
        let best = |f: &mut dyn FnMut()| {
            (0..5)
                .map(|_| {
                    let start = std::time::Instant::now();
                    for _ in 0..reps {
                        f();
                    }
                    start.elapsed().as_secs_f64() / reps as f64
                })
                .fold(f64::INFINITY, f64::min)
        };
        let full = best(&mut || {
            kin.frame_jacobian(tip, Components::World, &mut j).unwrap();
            std::hint::black_box(&j);
        });
        let zeroing = best(&mut || {
            j.fill(0.0);
            std::hint::black_box(&j);
        });
        (full - zeroing).max(0.0)
    };
    let (small, large) = (time(20), time(2000));
    // The path walk itself: a few tens of ns whatever the model's size. A
    // walk over every body would be 100x slower at 2000 bodies.
    assert!(
        large < 10.0 * small + 5e-7,
        "path walk {small:e} s at 22 bodies, {large:e} s at 2002"
    );
}
