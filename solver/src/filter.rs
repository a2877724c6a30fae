//! The filter of (constraint violation, barrier objective) pairs.

/// Forbidden region: the union of `{θ >= θ_j and φ >= φ_j}`.
#[derive(Clone, Debug, Default)]
pub(crate) struct Filter {
    entries: Vec<(f64, f64)>,
}

impl Filter {
    /// A filter that only forbids `θ >= theta_max`.
    pub(crate) fn new(theta_max: f64) -> Self {
        Self {
            entries: vec![(theta_max, f64::NEG_INFINITY)],
        }
    }

    /// Whether `(theta, phi)` lies outside the forbidden region.
    pub(crate) fn acceptable(&self, theta: f64, phi: f64) -> bool {
        self.entries.iter().all(|&(t, p)| theta < t || phi < p)
    }

    /// Add a corner, dropping the entries it dominates.
    pub(crate) fn add(&mut self, theta: f64, phi: f64) {
        self.entries.retain(|&(t, p)| !(t >= theta && p >= phi));
        self.entries.push((theta, phi));
    }
}

#[cfg(test)]
mod tests {
    use super::Filter;

    #[test]
    fn dominated_points_are_rejected() {
        let mut f = Filter::new(10.0);
        assert!(f.acceptable(5.0, 100.0));
        assert!(!f.acceptable(10.0, -1e9));
        f.add(1.0, 2.0);
        assert!(!f.acceptable(1.5, 2.5));
        assert!(f.acceptable(0.5, 2.5));
        assert!(f.acceptable(1.5, 1.5));
        f.add(0.5, 1.0);
        assert!(!f.acceptable(1.5, 2.5));
        assert_eq!(f.entries.len(), 2);
    }
}
