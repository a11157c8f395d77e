//! bouncing-ball (work in progress).
