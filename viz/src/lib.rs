//! Figures and animations (see issue 4, outputs).
