//! oscillator-spring (work in progress).
