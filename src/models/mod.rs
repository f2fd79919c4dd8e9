//! Built-in models, built through the public API like any user model.

pub mod bicycle;
pub mod chain;
pub mod floating_tree;
pub mod space_robot;
