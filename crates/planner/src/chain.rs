//! A chain of certified motions: what the certified planners' stages build
//! and hand on (the backbone follower, hgpp's tracking and repair, the
//! fallback), before it becomes a plan.

use validity::MotionCertificate;

use crate::plan::{Motion, Stage};

/// A chain of configurations, each motion certified, with the stage that
/// made it.
pub(crate) struct Chain {
    pub(crate) configurations: Vec<Vec<f64>>,
    pub(crate) motions: Vec<Motion>,
}

impl Chain {
    pub(crate) fn new(start: Vec<f64>) -> Self {
        Chain {
            configurations: vec![start],
            motions: Vec::new(),
        }
    }
    pub(crate) fn last(&self) -> &[f64] {
        self.configurations.last().expect("a chain has a start")
    }
    pub(crate) fn push(&mut self, q: Vec<f64>, certificate: MotionCertificate, stage: Stage) {
        self.configurations.push(q);
        self.motions.push(Motion { certificate, stage });
    }
    /// Gives each motion that `from` also made (the same two consecutive
    /// configurations) `from`'s stage: a c-space search grown from `from`'s
    /// configurations returns a path that runs along parts of it, and those
    /// motions are not the search's.
    pub(crate) fn keep_stages_of(&mut self, from: &Chain) {
        for (m, w) in self.motions.iter_mut().zip(self.configurations.windows(2)) {
            let kept = from
                .configurations
                .iter()
                .position(|q| *q == w[0])
                .filter(|&i| from.configurations.get(i + 1) == Some(&w[1]));
            if let Some(i) = kept {
                m.stage = from.motions[i].stage;
            }
        }
    }
}
