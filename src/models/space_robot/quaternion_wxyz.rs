//! Serde form of a unit quaternion: `[w, x, y, z]`, scalar first (see the
//! module docs, "Serialization").

use nalgebra::{Quaternion, UnitQuaternion};
use serde::{Deserialize, Deserializer, Serialize, Serializer, de::Error as _};

/// Largest `| |q| − 1 |` accepted on reading.
const UNIT_TOLERANCE: f64 = 1e-9;

pub fn serialize<S: Serializer>(q: &UnitQuaternion<f64>, s: S) -> Result<S::Ok, S::Error> {
    [q.w, q.i, q.j, q.k].serialize(s)
}

pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<UnitQuaternion<f64>, D::Error> {
    let [w, x, y, z] = <[f64; 4]>::deserialize(d)?;
    let q = Quaternion::new(w, x, y, z);
    let norm = q.norm();
    let unit = norm.is_finite() && (norm - 1.0).abs() <= UNIT_TOLERANCE;
    if !unit {
        return Err(D::Error::custom(format!(
            "quaternion [w, x, y, z] = [{w}, {x}, {y}, {z}] has norm {norm}, not 1 (to {UNIT_TOLERANCE:e})"
        )));
    }
    // Unit to round-off (as written by `serialize`): kept bit for bit.
    if (norm - 1.0).abs() <= 4.0 * f64::EPSILON {
        Ok(UnitQuaternion::new_unchecked(q))
    } else {
        Ok(UnitQuaternion::new_normalize(q))
    }
}
