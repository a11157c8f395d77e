//! environment (work in progress).
