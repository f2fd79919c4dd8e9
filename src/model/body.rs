//! Rigid bodies: mass, centre of mass and inertia tensor.

use nalgebra::{Isometry3, Matrix3, SymmetricEigen, Vector3};

use crate::model::{BuildError, InertiaDefect};

/// A rigid body's mass properties, in its own body frame.
///
/// - `mass` in kg, finite and positive;
/// - `center_of_mass`: position of the mass centre in body-frame components, m;
/// - `inertia`: inertia tensor about the mass centre, body-frame components,
///   kg m². It must be symmetric positive semi-definite and its principal
///   moments must satisfy the triangle inequality `I1 + I2 >= I3`. An
///   asymmetry up to [`INERTIA_SYMMETRY_RTOL`] of the largest entry (CAD
///   exports print six or seven significant digits) is accepted and the
///   tensor symmetrized, `(I + Iᵀ)/2`; a larger one is refused. A negative
///   principal moment or a triangle-inequality defect is accepted up to
///   1e-12 of the larger of the largest entry and `m · (1 m)²` (round-off:
///   descriptions print a zero tensor as entries of 1e-20 kg m²).
///
/// [`Body::massless`] makes a body without mass (a frame between joints, a
/// rotor), for which the model build and the evaluation check that the
/// dynamics stays well posed.
///
/// The constructors validate these and return [`BuildError::InvalidMass`],
/// [`BuildError::InvalidInertia`] or [`BuildError::InvalidParameter`] naming the body.
///
/// ```
/// use kane::Body;
/// use nalgebra::Vector3;
/// // The space robot's satellite: a 5 kg box 1 m x 0.2 m x 0.2 m.
/// let sat = Body::cuboid("satellite", 5.0, Vector3::new(1.0, 0.2, 0.2))?;
/// assert!((sat.inertia()[(0, 0)] - 5.0 / 150.0).abs() < 1e-15);
/// # Ok::<(), kane::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    name: String,
    mass: f64,
    center_of_mass: Vector3<f64>,
    inertia: Matrix3<f64>,
    shape: Option<Shape>,
}

/// The homogeneous solid a body's mass properties were computed from, as
/// recorded by the shape constructors ([`Body::cuboid`],
/// [`Body::slender_rod`], [`Body::solid_cylinder`], [`Body::sphere`]).
///
/// The solid is centred at the body's mass centre (moved with it by
/// [`Body::with_center_of_mass`]), its axes given in body-frame components.
/// It describes the body, it takes no part in the dynamics; the viewer
/// (`kane::visual`) draws it by default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A box with these edge lengths along the body axes, m.
    Cuboid {
        /// Edge lengths along body x, y, z, m.
        dims: Vector3<f64>,
    },
    /// A slender rod (no thickness).
    SlenderRod {
        /// Length, m.
        length: f64,
        /// Unit axis, body-frame components.
        axis: Vector3<f64>,
    },
    /// A solid cylinder.
    SolidCylinder {
        /// Radius, m.
        radius: f64,
        /// Length, m.
        length: f64,
        /// Unit axis, body-frame components.
        axis: Vector3<f64>,
    },
    /// A solid sphere.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
}

/// Relative tolerance for the symmetry, positivity and triangle checks of an
/// inertia tensor: a few ulps of its largest entry, so that tensors built by
/// rotations and parallel-axis shifts in floating point pass, while any real
/// defect (which is of the order of the entries) fails.
const INERTIA_RTOL: f64 = 1e-12;

/// Largest asymmetry `max |I[i][j] − I[j][i]|` accepted in an inertia tensor,
/// relative to its largest entry: tensors exported by CAD tools with seven
/// significant digits are asymmetric at about 1e-7. Within it the tensor is
/// replaced by its symmetric part `(I + Iᵀ)/2` (the change is below the
/// printed precision); beyond it the tensor is refused with
/// [`InertiaDefect::NotSymmetric`].
pub const INERTIA_SYMMETRY_RTOL: f64 = 1e-6;

impl Body {
    /// A body from its mass, centre of mass (body frame, m) and inertia tensor
    /// about the centre of mass (body frame, kg m²).
    pub fn new(
        name: impl Into<String>,
        mass: f64,
        center_of_mass: Vector3<f64>,
        inertia: Matrix3<f64>,
    ) -> Result<Body, BuildError> {
        let name = name.into();
        if !(mass.is_finite() && mass > 0.0) {
            return Err(BuildError::InvalidMass { body: name, mass });
        }
        for value in center_of_mass.iter() {
            if !value.is_finite() {
                return Err(BuildError::InvalidParameter {
                    context: format!("body `{name}`"),
                    name: "center_of_mass",
                    value: *value,
                    reason: "must be finite",
                });
            }
        }
        let inertia = match check_inertia_of(&inertia, mass, true) {
            Ok(symmetric) => symmetric,
            Err(defect) => return Err(BuildError::InvalidInertia { body: name, defect }),
        };
        Ok(Body {
            name,
            mass,
            center_of_mass,
            inertia,
            shape: None,
        })
    }

    /// A body without mass: a frame between two joints (the intermediate
    /// links of a humanoid's hip or shoulder), or a rotor whose mass a
    /// description rounded away, carrying only the rotational inertia
    /// `inertia` (body frame, kg m²; zero for a bare frame). With no mass
    /// the inertia is the same about every point and the centre of mass is
    /// immaterial (it is set to the origin).
    ///
    /// Such a body is well posed only where its joint still moves inertia:
    /// [`ModelBuilder::build`](crate::ModelBuilder::build) refuses it on a
    /// joint whose rigid subtree has none to move
    /// ([`BuildError::SingularJointInertia`],
    /// [`BuildError::MasslessTranslation`]), and an evaluation refuses a
    /// state where the descendants do not supply it
    /// ([`EvalError::MassMatrixNotPositiveDefinite`](crate::EvalError::MassMatrixNotPositiveDefinite)
    /// naming the speed). A model must have some mass in total
    /// ([`BuildError::NoMass`]).
    ///
    /// ```
    /// use kane::{Body, Joint, ModelBuilder, Parent};
    /// use nalgebra::Vector3;
    /// // A massless link between two hinges, the second carrying a rod.
    /// let mut b = ModelBuilder::new();
    /// let frame = b.add_body(Body::massless("frame", nalgebra::Matrix3::zeros())?, Parent::Ground,
    ///     Joint::revolute("yaw", Vector3::z()))?;
    /// b.add_body(Body::slender_rod("rod", 1.0, 1.0, Vector3::x())?, Parent::Body(frame),
    ///     Joint::revolute("pitch", Vector3::y()))?;
    /// let model = b.build()?;
    /// assert_eq!(model.nu(), 2);
    /// # Ok::<(), kane::Error>(())
    /// ```
    pub fn massless(name: impl Into<String>, inertia: Matrix3<f64>) -> Result<Body, BuildError> {
        let name = name.into();
        let inertia = match check_inertia(&inertia) {
            Ok(symmetric) => symmetric,
            Err(defect) => return Err(BuildError::InvalidInertia { body: name, defect }),
        };
        Ok(Body {
            name,
            mass: 0.0,
            center_of_mass: Vector3::zeros(),
            inertia,
            shape: None,
        })
    }

    /// A point mass at the body-frame origin (zero inertia about its centre).
    pub fn point_mass(name: impl Into<String>, mass: f64) -> Result<Body, BuildError> {
        Body::new(name, mass, Vector3::zeros(), Matrix3::zeros())
    }

    /// A homogeneous box with edge lengths `dims` (m) along the body axes,
    /// centred at the origin: `I = m/12 diag(y²+z², x²+z², x²+y²)`.
    pub fn cuboid(
        name: impl Into<String>,
        mass: f64,
        dims: Vector3<f64>,
    ) -> Result<Body, BuildError> {
        let name = name.into();
        for d in dims.iter() {
            check_length(&name, "dims", *d)?;
        }
        let (x2, y2, z2) = (dims.x * dims.x, dims.y * dims.y, dims.z * dims.z);
        let i = Matrix3::from_diagonal(&Vector3::new(y2 + z2, x2 + z2, x2 + y2)) * (mass / 12.0);
        Body::new(name, mass, Vector3::zeros(), i).map(|b| b.shaped(Shape::Cuboid { dims }))
    }

    /// A slender rod (no thickness) of length `length` (m) along `axis`,
    /// centred at the origin: `I = m L²/12 (1 − a aᵀ)` with `a` the unit axis.
    /// Shift it with [`with_center_of_mass`](Self::with_center_of_mass) to hang
    /// it from one end.
    pub fn slender_rod(
        name: impl Into<String>,
        mass: f64,
        length: f64,
        axis: Vector3<f64>,
    ) -> Result<Body, BuildError> {
        let name = name.into();
        check_length(&name, "length", length)?;
        let a = unit_axis(&name, axis)?;
        let i = (Matrix3::identity() - a * a.transpose()) * (mass * length * length / 12.0);
        Body::new(name, mass, Vector3::zeros(), i)
            .map(|b| b.shaped(Shape::SlenderRod { length, axis: a }))
    }

    /// A homogeneous solid cylinder of radius `radius` and length `length`
    /// (m) along `axis`, centred at the origin:
    /// `I = m r²/2` about the axis, `m (3 r² + L²)/12` across it.
    pub fn solid_cylinder(
        name: impl Into<String>,
        mass: f64,
        radius: f64,
        length: f64,
        axis: Vector3<f64>,
    ) -> Result<Body, BuildError> {
        let name = name.into();
        check_length(&name, "radius", radius)?;
        check_length(&name, "length", length)?;
        let a = unit_axis(&name, axis)?;
        let axial = mass * radius * radius / 2.0;
        let transverse = mass * (3.0 * radius * radius + length * length) / 12.0;
        let aat = a * a.transpose();
        let i = aat * axial + (Matrix3::identity() - aat) * transverse;
        Body::new(name, mass, Vector3::zeros(), i).map(|b| {
            b.shaped(Shape::SolidCylinder {
                radius,
                length,
                axis: a,
            })
        })
    }

    /// A homogeneous solid sphere of radius `radius` (m) centred at the origin:
    /// `I = 2/5 m r² 1`.
    pub fn sphere(name: impl Into<String>, mass: f64, radius: f64) -> Result<Body, BuildError> {
        let name = name.into();
        check_length(&name, "radius", radius)?;
        let i = Matrix3::identity() * (0.4 * mass * radius * radius);
        Body::new(name, mass, Vector3::zeros(), i).map(|b| b.shaped(Shape::Sphere { radius }))
    }

    /// The same body with its mass centre moved to `center_of_mass` (body
    /// frame, m); the inertia about the mass centre is unchanged, and so is
    /// the recorded [`shape`](Self::shape), which moves with the mass centre.
    pub fn with_center_of_mass(self, center_of_mass: Vector3<f64>) -> Result<Body, BuildError> {
        let shape = self.shape;
        Body::new(self.name, self.mass, center_of_mass, self.inertia).map(|b| Body { shape, ..b })
    }

    fn shaped(self, shape: Shape) -> Body {
        Body {
            shape: Some(shape),
            ..self
        }
    }

    /// The body as one rigid composite with `other`, whose frame sits at
    /// `pose_of_other` in this body's frame (the parallel-axis theorem in
    /// tensor form). The name is kept; the composite has no recorded
    /// [`shape`](Self::shape).
    pub fn merged_with(
        &self,
        other: &Body,
        pose_of_other: &Isometry3<f64>,
    ) -> Result<Body, BuildError> {
        let m = self.mass + other.mass;
        let c_other = pose_of_other * nalgebra::Point3::from(other.center_of_mass);
        let c = if m > 0.0 {
            (self.center_of_mass * self.mass + c_other.coords * other.mass) / m
        } else {
            Vector3::zeros()
        };
        let rot = pose_of_other.rotation.to_rotation_matrix();
        let i_other = rot.matrix() * other.inertia * rot.matrix().transpose();
        let inertia = parallel_axis(&self.inertia, self.mass, &(self.center_of_mass - c))
            + parallel_axis(&i_other, other.mass, &(c_other.coords - c));
        if m > 0.0 {
            Body::new(self.name.clone(), m, c, inertia)
        } else {
            Body::massless(self.name.clone(), inertia)
        }
    }

    /// Name of the body.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Mass, kg.
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Centre of mass in body-frame components, m.
    pub fn center_of_mass(&self) -> &Vector3<f64> {
        &self.center_of_mass
    }

    /// Inertia tensor about the centre of mass, body-frame components, kg m².
    pub fn inertia(&self) -> &Matrix3<f64> {
        &self.inertia
    }

    /// The solid the shape constructor computed the mass properties from,
    /// centred at the mass centre; `None` for [`Body::new`],
    /// [`Body::point_mass`] and [`Body::merged_with`].
    pub fn shape(&self) -> Option<&Shape> {
        self.shape.as_ref()
    }

    /// Inertia tensor about the body-frame point `point` (m), body-frame
    /// components: `I_P = I_c + m (|d|² 1 − d dᵀ)`, `d = c − P`.
    pub fn inertia_about(&self, point: &Vector3<f64>) -> Matrix3<f64> {
        parallel_axis(&self.inertia, self.mass, &(self.center_of_mass - point))
    }
}

/// Parallel-axis theorem: the inertia about a point `P` of a body of mass `m`
/// whose inertia about its mass centre is `i_c`, with `d` the vector from `P`
/// to the mass centre: `I_P = I_c + m (|d|² 1 − d dᵀ)`.
pub fn parallel_axis(i_c: &Matrix3<f64>, mass: f64, d: &Vector3<f64>) -> Matrix3<f64> {
    i_c + (Matrix3::from_diagonal_element(d.dot(d)) - d * d.transpose()) * mass
}

fn check_length(body: &str, name: &'static str, value: f64) -> Result<(), BuildError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(BuildError::InvalidParameter {
            context: format!("body `{body}`"),
            name,
            value,
            reason: "must be finite and non-negative",
        })
    }
}

fn unit_axis(body: &str, axis: Vector3<f64>) -> Result<Vector3<f64>, BuildError> {
    let n = axis.norm();
    if n.is_finite() && n > f64::MIN_POSITIVE.sqrt() {
        Ok(axis / n)
    } else {
        Err(BuildError::InvalidParameter {
            context: format!("body `{body}`"),
            name: "axis",
            value: n,
            reason: "axis must be finite and non-zero",
        })
    }
}

/// Checks that `i` is a physical inertia tensor; returns its symmetric part
/// (see [`INERTIA_SYMMETRY_RTOL`]).
fn check_inertia(i: &Matrix3<f64>) -> Result<Matrix3<f64>, InertiaDefect> {
    check_inertia_of(i, 0.0, true)
}

impl Body {
    /// A body whose inertia tensor is checked symmetric and positive
    /// semi-definite but not for the triangle inequality: the URDF importer's
    /// [`InertiaRule::PositiveSemiDefinite`](crate::urdf::InertiaRule::PositiveSemiDefinite), for
    /// descriptions that carry tensors no mass distribution can have (the
    /// mass matrix stays positive definite, as Pinocchio computes it).
    #[cfg_attr(not(feature = "urdf"), allow(dead_code))]
    pub(crate) fn new_without_triangle_check(
        name: String,
        mass: f64,
        center_of_mass: Vector3<f64>,
        inertia: Matrix3<f64>,
    ) -> Result<Body, BuildError> {
        let mut body = Body::new(name, mass, center_of_mass, Matrix3::zeros())?;
        body.inertia = check_inertia_of(&inertia, mass, false).map_err(|defect| {
            BuildError::InvalidInertia {
                body: body.name.clone(),
                defect,
            }
        })?;
        Ok(body)
    }
}

/// Mass-relative floor of the round-off tolerance: a defect (negative
/// principal moment, triangle-inequality violation) smaller than
/// `INERTIA_RTOL · m · (1 m)²` is round-off whatever the tensor's own size.
/// Published descriptions print a zero tensor as entries of 1e-20 to 1e-35
/// kg m² with zeros on the diagonal (the iCub files), which is indefinite
/// relative to itself but zero, to 1e-12 m² per kg, for dynamics.
const INERTIA_MASS_FLOOR: f64 = 1.0;

/// [`check_inertia`] with the mass-relative floor (see
/// [`INERTIA_MASS_FLOOR`]) and, if `triangle`, the triangle inequality.
fn check_inertia_of(
    i: &Matrix3<f64>,
    mass: f64,
    triangle: bool,
) -> Result<Matrix3<f64>, InertiaDefect> {
    if i.iter().any(|v| !v.is_finite()) {
        return Err(InertiaDefect::NonFinite);
    }
    let scale = i.amax();
    if scale == 0.0 {
        return Ok(*i); // a point mass
    }
    let tol = INERTIA_RTOL * scale.max(mass * INERTIA_MASS_FLOOR);
    if (i - i.transpose()).amax() > INERTIA_SYMMETRY_RTOL * scale {
        return Err(InertiaDefect::NotSymmetric);
    }
    let sym = (i + i.transpose()) * 0.5;
    let mut ev = SymmetricEigen::new(sym).eigenvalues;
    ev.as_mut_slice().sort_by(f64::total_cmp);
    if ev[0] < -tol {
        return Err(InertiaDefect::NegativePrincipalMoment);
    }
    if triangle && ev[0] + ev[1] < ev[2] - tol {
        return Err(InertiaDefect::TriangleInequality);
    }
    Ok(sym)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn cuboid_matches_the_textbook_formula() {
        // SPACE_ROBOT.md: box L x L/5 x L/5 has M L^2 diag(1/150, 13/150, 13/150).
        let b = Body::cuboid("sat", 5.0, Vector3::new(1.0, 0.2, 0.2)).unwrap();
        let expected = Matrix3::from_diagonal(&Vector3::new(1.0, 13.0, 13.0)) * (5.0 / 150.0);
        assert_relative_eq!(*b.inertia(), expected, max_relative = 1e-14);
    }

    #[test]
    fn rod_along_an_oblique_axis() {
        let a = Vector3::new(-0.6, 0.0, 0.8);
        let b = Body::slender_rod("arm", 1.25, 1.0, a).unwrap();
        // Zero about the axis, m L^2/12 about any perpendicular.
        assert_relative_eq!((b.inertia() * a).norm(), 0.0, epsilon = 1e-15);
        let perp = Vector3::new(0.8, 0.0, 0.6);
        assert_relative_eq!(
            perp.dot(&(b.inertia() * perp)),
            1.25 / 12.0,
            max_relative = 1e-14
        );
    }

    #[test]
    fn rod_hung_from_its_end_has_m_l2_over_3() {
        let b = Body::slender_rod("rod", 3.0, 2.0, Vector3::x())
            .unwrap()
            .with_center_of_mass(Vector3::new(1.0, 0.0, 0.0))
            .unwrap();
        let i_end = b.inertia_about(&Vector3::zeros());
        assert_relative_eq!(i_end[(1, 1)], 3.0 * 4.0 / 3.0, max_relative = 1e-14);
    }

    #[test]
    fn cylinder_and_sphere() {
        let c = Body::solid_cylinder("c", 2.0, 0.5, 3.0, Vector3::z()).unwrap();
        assert_relative_eq!(c.inertia()[(2, 2)], 2.0 * 0.25 / 2.0, max_relative = 1e-14);
        assert_relative_eq!(
            c.inertia()[(0, 0)],
            2.0 * (0.75 + 9.0) / 12.0,
            max_relative = 1e-14
        );
        let s = Body::sphere("s", 2.0, 0.5).unwrap();
        assert_relative_eq!(s.inertia()[(1, 1)], 0.4 * 2.0 * 0.25, max_relative = 1e-14);
    }

    #[test]
    fn shape_constructors_record_their_solid() {
        let rod = Body::slender_rod("rod", 1.0, 2.0, Vector3::new(0.0, 3.0, 0.0))
            .unwrap()
            .with_center_of_mass(Vector3::new(0.0, 1.0, 0.0))
            .unwrap();
        assert_eq!(
            rod.shape(),
            Some(&Shape::SlenderRod {
                length: 2.0,
                axis: Vector3::y()
            })
        );
        let c = Body::cuboid("c", 1.0, Vector3::new(1.0, 2.0, 3.0)).unwrap();
        assert_eq!(
            c.shape(),
            Some(&Shape::Cuboid {
                dims: Vector3::new(1.0, 2.0, 3.0)
            })
        );
        assert_eq!(Body::point_mass("p", 1.0).unwrap().shape(), None);
        let merged = c.merged_with(&rod, &Isometry3::identity()).unwrap();
        assert_eq!(merged.shape(), None);
    }

    #[test]
    fn merging_two_point_masses_gives_the_dumbbell() {
        let a = Body::point_mass("a", 1.0).unwrap();
        let b = Body::point_mass("b", 1.0).unwrap();
        let ab = a
            .merged_with(&b, &Isometry3::translation(2.0, 0.0, 0.0))
            .unwrap();
        assert_relative_eq!(ab.mass(), 2.0);
        assert_relative_eq!(*ab.center_of_mass(), Vector3::new(1.0, 0.0, 0.0));
        // Two unit masses 1 m from the centre: I_yy = I_zz = 2, I_xx = 0.
        assert_relative_eq!(
            *ab.inertia(),
            Matrix3::from_diagonal(&Vector3::new(0.0, 2.0, 2.0)),
            epsilon = 1e-15
        );
    }

    #[test]
    fn bad_mass_is_named() {
        for m in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let err = Body::point_mass("probe", m).unwrap_err();
            assert!(matches!(err, BuildError::InvalidMass { ref body, .. } if body == "probe"));
        }
    }

    #[test]
    fn bad_inertia_tensors_are_rejected_with_the_reason() {
        let cases = [
            (
                Matrix3::new(1.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
                InertiaDefect::NotSymmetric,
            ),
            (
                Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -0.1)),
                InertiaDefect::NegativePrincipalMoment,
            ),
            (
                Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 2.5)),
                InertiaDefect::TriangleInequality,
            ),
            (
                Matrix3::from_diagonal(&Vector3::new(1.0, f64::NAN, 1.0)),
                InertiaDefect::NonFinite,
            ),
        ];
        for (tensor, defect) in cases {
            let err = Body::new("b", 1.0, Vector3::zeros(), tensor).unwrap_err();
            assert_eq!(
                err,
                BuildError::InvalidInertia {
                    body: "b".into(),
                    defect
                }
            );
        }
    }

    #[test]
    fn bad_shape_parameters_are_rejected() {
        assert!(matches!(
            Body::cuboid("box", 1.0, Vector3::new(1.0, -1.0, 1.0)),
            Err(BuildError::InvalidParameter { name: "dims", .. })
        ));
        assert!(matches!(
            Body::slender_rod("rod", 1.0, 1.0, Vector3::zeros()),
            Err(BuildError::InvalidParameter { name: "axis", .. })
        ));
        assert!(matches!(
            Body::sphere("s", 1.0, 1.0)
                .unwrap()
                .with_center_of_mass(Vector3::new(f64::NAN, 0.0, 0.0)),
            Err(BuildError::InvalidParameter {
                name: "center_of_mass",
                ..
            })
        ));
    }
}
