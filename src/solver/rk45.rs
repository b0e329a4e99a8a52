//! Dormand-Prince 5(4) (placeholder: being written).
