//! Gait planning by differential flatness (issue 4).
