//! oscillator-mass (work in progress).
