//! The code generator (`kane::codegen`): the recorded equations agree with
//! the generic core's du/dt and dq/dt, unsupported items are refused by
//! name, and the generated Rust (committed under `tests/codegen/generated/`
//! and `src/models/space_robot/`) is what the generator prints today and
//! agrees with the generic path.

#[path = "../common/mod.rs"]
mod common;
#[allow(dead_code)] // the random trees' helpers this test does not use
#[path = "../properties/spec.rs"]
mod spec;

mod agreement;
mod c_ffi;
mod errors;
mod paths;
mod properties;

mod compiled;
mod regenerate;
mod seed_run;
mod time_terms;
