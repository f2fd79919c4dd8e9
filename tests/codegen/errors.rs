//! Unsupported inputs are typed errors naming the item.
