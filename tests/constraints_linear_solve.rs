//! The constraint layer's linear solve seen through Newton's method: on
//! linear position constraints Newton is exact in one step, so any error in
//! the elimination (pivot, swap, back substitution) shows as a second step.

use kane::constraints::{Constraint, ConstraintRows, ConstraintSet, ConstraintWorkspace};
use kane::{Body, Error, Joint, Kinematics, Model, ModelBuilder, Parent};
use nalgebra::{Isometry3, Vector3};

/// Two rods hinged about z in series.
fn arm() -> Model {
    let rod = |name: &str| Body::slender_rod(name, 1.0, 0.5, Vector3::x()).unwrap();
    let mut mb = ModelBuilder::new();
    let a = mb
        .add_body(
            rod("upper"),
            Parent::Ground,
            Joint::revolute("shoulder", Vector3::z()),
        )
        .unwrap();
    mb.add_body(
        rod("lower"),
        a,
        Joint::revolute("elbow", Vector3::z())
            .with_parent_placement(Isometry3::translation(0.5, 0.0, 0.0)),
    )
    .unwrap();
    mb.build().unwrap()
}

/// Two linear position constraints on the arm's angles,
/// `θ1 + 3 θ2 = 1` and `2 θ1 + θ2 = 0.5` (solution θ = (0.1, 0.3)), whose
/// Jacobian `[[1, 3], [2, 1]]` makes partial pivoting swap the rows.
#[derive(Debug)]
struct LinearAngles;

impl Constraint for LinearAngles {
    fn name(&self) -> &str {
        "linear angles"
    }
    fn rows(&self) -> usize {
        2
    }
    fn holonomic_rows(&self) -> usize {
        2
    }
    fn velocity_rows(
        &self,
        _kin: &Kinematics<'_>,
        rows: &mut ConstraintRows<'_>,
    ) -> Result<(), Error> {
        rows.a_row_mut(0).copy_from_slice(&[1.0, 3.0]);
        rows.a_row_mut(1).copy_from_slice(&[2.0, 1.0]);
        Ok(())
    }
    fn position_error(&self, kin: &Kinematics<'_>, out: &mut [f64]) -> Result<(), Error> {
        let q = kin.q();
        out[0] = q[0] + 3.0 * q[1] - 1.0;
        out[1] = 2.0 * q[0] + q[1] - 0.5;
        Ok(())
    }
}

#[test]
fn linear_position_constraints_are_completed_in_one_newton_step() {
    // Newton on linear constraints is exact in one step, if its linear solve
    // is: catches the pivot of the elimination read from the row before the
    // swap (`p * s * k` for `p * s + k`), which makes every step wrong.
    let model = arm();
    let set = ConstraintSet::new(&model, vec![Box::new(LinearAngles)]).unwrap();
    let mut ws = ConstraintWorkspace::new(&model, &set).unwrap();
    let mut q = [0.7, -0.2];
    let iterations = set
        .complete_positions(&model, &mut ws, 0.0, &mut q, &[0, 1], 1e-14)
        .unwrap();
    assert_eq!(iterations, 1);
    assert!(
        (q[0] - 0.1).abs() < 1e-15 && (q[1] - 0.3).abs() < 1e-15,
        "{q:?}"
    );
}
