//! Which coordinates the user changed since they were last keyed ([`Changes`]): what I must key
//! besides the selection (an IK drag of a hand also moves the spine and the shoulder).

/// Per coordinate of q: changed by a pose edit since its last key or the last change of time.
#[derive(Clone, Debug, Default)]
pub(super) struct Changes {
    changed: Vec<bool>,
}

impl Changes {
    /// Nothing changed, for a pose of `len` coordinates.
    pub(super) fn reset(&mut self, len: usize) {
        self.changed.clear();
        self.changed.resize(len, false);
    }

    /// Marks the coordinates that differ between `before` and `after` (a new layout resets).
    pub(super) fn mark(&mut self, before: &[f64], after: &[f64]) {
        if before.len() != after.len() || self.changed.len() != after.len() {
            self.reset(after.len());
            return;
        }
        for ((c, a), b) in self.changed.iter_mut().zip(before).zip(after) {
            *c |= a != b;
        }
    }

    /// Unmarks `dofs` (they were keyed).
    pub(super) fn keyed(&mut self, dofs: &[usize]) {
        for &d in dofs {
            if let Some(c) = self.changed.get_mut(d) {
                *c = false;
            }
        }
    }

    /// The marked coordinates, ascending.
    pub(super) fn dofs(&self) -> impl Iterator<Item = usize> + '_ {
        self.changed
            .iter()
            .enumerate()
            .filter(|(_, c)| **c)
            .map(|(d, _)| d)
    }
}
