//! `kane._kane`, the compiled part of the Python package `kane`: models from
//! URDF files or a builder, du/dt and the mass matrix from numpy arrays,
//! parallel batches and integration with the GIL released, pickling by
//! description. The Python package (python/kane/) re-exports it.

mod arrays;
mod batch;
mod builder;
mod callbacks;
mod cases;
mod contact;
mod derivatives;
mod errors;
mod frames;
mod impacts;
mod model;
mod motions;
mod pickle;
mod reports;
mod rnea;
mod simulate;
mod space_robot;
mod urdf;

use pyo3::prelude::*;

#[pymodule]
fn _kane(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<model::PyModel>()?;
    m.add_class::<builder::PyModelBuilder>()?;
    m.add_class::<motions::PySinusoid>()?;
    m.add_class::<motions::PyOneMinusCos>()?;
    m.add_class::<motions::PyConstant>()?;
    m.add_class::<motions::PyPolynomial>()?;
    m.add_class::<simulate::PySolution>()?;
    m.add_class::<space_robot::PySpaceRobot>()?;
    m.add_class::<space_robot::PyTrajectory>()?;
    m.add_class::<contact::PyCompliantContact>()?;
    m.add_class::<contact::PyPointContact>()?;
    m.add_class::<contact::PySpringDamperLimit>()?;
    m.add_class::<contact::PyImpactLimit>()?;
    m.add_class::<impacts::PyImpactSolution>()?;
    m.add_function(wrap_pyfunction!(impacts::simulate_with_impacts_py, m)?)?;
    m.add_function(wrap_pyfunction!(urdf::load_urdf, m)?)?;
    m.add_function(wrap_pyfunction!(urdf::load_urdf_string, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate_batch, m)?)?;
    m.add_function(wrap_pyfunction!(space_robot::space_robot, m)?)?;
    m.add_function(wrap_pyfunction!(cases::run_space_robot_cases, m)?)?;
    m.add_function(wrap_pyfunction!(pickle::_rebuild, m)?)?;
    frames::register(m)?;
    rnea::register(m)?;
    derivatives::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
