//! The former public paths of the ODE layer's items, kept as deprecated
//! aliases: each item now has one public path (a stepper and its options at
//! the crate root, a method's coefficients in [`tableaux`](crate::tableaux)).
//! Aliases of constants are copies of the same values.

/// A deprecated constant alias, `alias!(const NAME: TYPE = PATH, "new
/// path")`, or type alias, `alias!(type NAME = PATH, "new path")`; the
/// deprecation note is the new path from the crate root.
macro_rules! alias {
    (const $name:ident : $ty:ty = $path:path, $new:literal) => {
        #[doc = concat!("Deprecated alias of [`", $new, "`](crate::", $new, ").")]
        #[deprecated(note = $new)]
        pub const $name: $ty = $path;
    };
    (type $name:ident = $path:path, $new:literal) => {
        #[doc = concat!("Deprecated alias of [`", $new, "`](crate::", $new, ").")]
        #[deprecated(note = $new)]
        pub type $name = $path;
    };
}

/// The former home of the Dormand–Prince 5(4) stepper and its tableau; the
/// stepper is now [`Dopri5`](crate::Dopri5) and the coefficients are in
/// [`tableaux::dopri5`](crate::tableaux::dopri5).
pub mod dopri5 {
    alias!(const C: [f64; 7] = crate::tableaux::dopri5::C, "tableaux::dopri5::C");
    alias!(const A: [[f64; 6]; 7] = crate::tableaux::dopri5::A, "tableaux::dopri5::A");
    alias!(const B: [f64; 7] = crate::tableaux::dopri5::B, "tableaux::dopri5::B");
    alias!(const B_HAT: [f64; 7] = crate::tableaux::dopri5::B_HAT, "tableaux::dopri5::B_HAT");
    alias!(const E: [f64; 7] = crate::tableaux::dopri5::E, "tableaux::dopri5::E");
    alias!(const D: [f64; 7] = crate::tableaux::dopri5::D, "tableaux::dopri5::D");
    alias!(
        const TABLEAU: crate::Tableau<7, [f64; 7]> = crate::tableaux::dopri5::TABLEAU,
        "tableaux::dopri5::TABLEAU"
    );
    alias!(type Dopri5 = crate::Dopri5, "Dopri5");
    alias!(type Dopri5Options = crate::Dopri5Options, "Dopri5Options");
    alias!(type Rk45 = crate::Rk45, "Rk45");
    alias!(type Rk45Options = crate::Rk45Options, "Rk45Options");
}

/// The historical module of the Dormand–Prince stepper, a second home of
/// its tableau; the stepper is now [`Rk45`](crate::Rk45) (alias of
/// [`Dopri5`](crate::Dopri5)) and the coefficients are in
/// [`tableaux::dopri5`](crate::tableaux::dopri5).
pub mod rk45 {
    alias!(const C: [f64; 7] = crate::tableaux::dopri5::C, "tableaux::dopri5::C");
    alias!(const A: [[f64; 6]; 7] = crate::tableaux::dopri5::A, "tableaux::dopri5::A");
    alias!(const B: [f64; 7] = crate::tableaux::dopri5::B, "tableaux::dopri5::B");
    alias!(const B_HAT: [f64; 7] = crate::tableaux::dopri5::B_HAT, "tableaux::dopri5::B_HAT");
    alias!(const E: [f64; 7] = crate::tableaux::dopri5::E, "tableaux::dopri5::E");
    alias!(const D: [f64; 7] = crate::tableaux::dopri5::D, "tableaux::dopri5::D");
    alias!(
        const TABLEAU: crate::Tableau<7, [f64; 7]> = crate::tableaux::dopri5::TABLEAU,
        "tableaux::dopri5::TABLEAU"
    );
    alias!(type Dopri5 = crate::Dopri5, "Dopri5");
    alias!(type Dopri5Options = crate::Dopri5Options, "Dopri5Options");
    alias!(type Rk45 = crate::Rk45, "Rk45");
    alias!(type Rk45Options = crate::Rk45Options, "Rk45Options");
    alias!(type AbsTol = crate::AbsTol, "AbsTol");
    alias!(type PiController = crate::PiController, "PiController");
    alias!(type Tolerances = crate::Tolerances, "Tolerances");
}

/// The former home of the DOP853 stepper and its tableau; the stepper is now
/// [`Dop853`](crate::Dop853) and the coefficients are in
/// [`tableaux::dop853`](crate::tableaux::dop853).
pub mod dop853 {
    use crate::tableaux::dop853 as t;
    alias!(const C: [f64; 13] = t::C, "tableaux::dop853::C");
    alias!(const A: [[f64; 12]; 13] = t::A, "tableaux::dop853::A");
    alias!(const B: [f64; 13] = t::B, "tableaux::dop853::B");
    alias!(const E5: [f64; 13] = t::E5, "tableaux::dop853::E5");
    alias!(const E3: [f64; 13] = t::E3, "tableaux::dop853::E3");
    alias!(const C_EXTRA: [f64; 3] = t::C_EXTRA, "tableaux::dop853::C_EXTRA");
    alias!(const A_EXTRA: [[f64; 16]; 3] = t::A_EXTRA, "tableaux::dop853::A_EXTRA");
    alias!(const D_DENSE: [[f64; 16]; 4] = t::D_DENSE, "tableaux::dop853::D_DENSE");
    alias!(
        const TABLEAU: crate::Tableau<13, t::Dop853Dense> = t::TABLEAU,
        "tableaux::dop853::TABLEAU"
    );
    alias!(type Dop853Dense = t::Dop853Dense, "tableaux::dop853::Dop853Dense");
    alias!(type Dop853 = crate::Dop853, "Dop853");
    alias!(type Dop853Options = crate::Dop853Options, "Dop853Options");
}

/// The former home of the `ode45` stepper and MATLAB's `ntrp45` matrix; the
/// stepper is now [`Ode45`](crate::Ode45) and the matrix is
/// [`tableaux::ntrp45::BI`](crate::tableaux::ntrp45::BI).
pub mod ode45 {
    alias!(const BI: [[f64; 4]; 7] = crate::tableaux::ntrp45::BI, "tableaux::ntrp45::BI");
    alias!(type Ode45 = crate::Ode45, "Ode45");
    alias!(type Ode45Options = crate::Ode45Options, "Ode45Options");
}

/// The former home of the Radau IIA stepper and its coefficients; the
/// stepper is now [`Radau5`](crate::Radau5) and the coefficients are in
/// [`tableaux::radau5`](crate::tableaux::radau5).
pub mod radau5 {
    alias!(const C: [f64; 3] = crate::tableaux::radau5::C, "tableaux::radau5::C");
    alias!(const E: [f64; 3] = crate::tableaux::radau5::E, "tableaux::radau5::E");
    alias!(type Radau5 = crate::Radau5, "Radau5");
    alias!(type Radau5Options = crate::Radau5Options, "Radau5Options");
}

/// The former public module of the step-size control; its items are now at
/// the crate root.
pub mod control {
    alias!(type AbsTol = crate::AbsTol, "AbsTol");
    alias!(type Landing = crate::Landing, "Landing");
    alias!(type PiController = crate::PiController, "PiController");
    alias!(type Tolerances = crate::Tolerances, "Tolerances");
}

#[cfg(test)]
#[allow(deprecated)]
mod tests {
    use crate::tableaux::{dop853 as t8, dopri5 as t5, ntrp45, radau5 as tr};

    /// `same!(Old, New)` compiles only if both paths name one type.
    macro_rules! same {
        ($old:ty, $new:ty) => {
            let _: fn($new) -> $old = |x| x;
        };
    }

    #[test]
    fn every_constant_alias_is_its_item() {
        for m in [
            (super::dopri5::C, super::dopri5::B, super::dopri5::B_HAT),
            (super::rk45::C, super::rk45::B, super::rk45::B_HAT),
        ] {
            assert_eq!(m, (t5::C, t5::B, t5::B_HAT));
        }
        for (a, e, d, tab) in [
            (
                super::dopri5::A,
                super::dopri5::E,
                super::dopri5::D,
                super::dopri5::TABLEAU,
            ),
            (
                super::rk45::A,
                super::rk45::E,
                super::rk45::D,
                super::rk45::TABLEAU,
            ),
        ] {
            assert_eq!((a, e, d), (t5::A, t5::E, t5::D));
            assert_eq!(tab, t5::TABLEAU);
        }
        use super::dop853 as o;
        assert_eq!((o::C, o::B, o::E5, o::E3), (t8::C, t8::B, t8::E5, t8::E3));
        assert_eq!((o::A, o::C_EXTRA), (t8::A, t8::C_EXTRA));
        assert_eq!((o::A_EXTRA, o::D_DENSE), (t8::A_EXTRA, t8::D_DENSE));
        assert_eq!(o::TABLEAU, t8::TABLEAU);
        assert_eq!(super::ode45::BI, ntrp45::BI);
        assert_eq!((super::radau5::C, super::radau5::E), (tr::C, tr::E));
    }

    #[test]
    fn every_type_alias_is_its_item() {
        same!(super::dopri5::Dopri5, crate::Dopri5);
        same!(super::dopri5::Dopri5Options, crate::Dopri5Options);
        same!(super::dopri5::Rk45, crate::Rk45);
        same!(super::dopri5::Rk45Options, crate::Rk45Options);
        same!(super::rk45::Dopri5, crate::Dopri5);
        same!(super::rk45::Dopri5Options, crate::Dopri5Options);
        same!(super::rk45::Rk45, crate::Rk45);
        same!(super::rk45::Rk45Options, crate::Rk45Options);
        same!(super::rk45::AbsTol, crate::AbsTol);
        same!(super::rk45::PiController, crate::PiController);
        same!(super::rk45::Tolerances, crate::Tolerances);
        same!(super::dop853::Dop853Dense, t8::Dop853Dense);
        same!(super::dop853::Dop853, crate::Dop853);
        same!(super::dop853::Dop853Options, crate::Dop853Options);
        same!(super::ode45::Ode45, crate::Ode45);
        same!(super::ode45::Ode45Options, crate::Ode45Options);
        same!(super::radau5::Radau5, crate::Radau5);
        same!(super::radau5::Radau5Options, crate::Radau5Options);
        same!(super::control::AbsTol, crate::AbsTol);
        same!(super::control::Landing, crate::Landing);
        same!(super::control::PiController, crate::PiController);
        same!(super::control::Tolerances, crate::Tolerances);
    }
}
