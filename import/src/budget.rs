//! Counting strokes and points against the limits as they are read.

use crate::error::ImportError;
use crate::options::Options;
use std::fmt::Display;

/// Running totals checked against [`Options`].
pub struct Budget<'o> {
    opts: &'o Options,
    total_points: usize,
}

impl<'o> Budget<'o> {
    /// A fresh budget.
    #[must_use]
    pub fn new(opts: &'o Options) -> Self {
        Self { opts, total_points: 0 }
    }

    /// Checks the number of strokes.
    pub fn strokes(&self, n: usize) -> Result<(), ImportError> {
        if n > self.opts.max_strokes {
            return Err(ImportError::Limit {
                what: format!("{n} strokes"),
                limit: self.opts.max_strokes as u64,
            });
        }
        Ok(())
    }

    /// Checks one stroke's point count without adding it to the total.
    pub fn check_stroke_points(&self, n: usize, place: &dyn Display) -> Result<(), ImportError> {
        if n > self.opts.max_points_per_stroke {
            return Err(ImportError::Limit {
                what: format!("{place}: {n} points in one stroke"),
                limit: self.opts.max_points_per_stroke as u64,
            });
        }
        Ok(())
    }

    /// Checks one stroke's point count and adds it to the total.
    pub fn points(&mut self, n: usize, place: &dyn Display) -> Result<(), ImportError> {
        self.check_stroke_points(n, place)?;
        self.total_points = self.total_points.saturating_add(n);
        if self.total_points > self.opts.max_points_total {
            return Err(ImportError::Limit {
                what: format!("{place}: {} points in the sketch", self.total_points),
                limit: self.opts.max_points_total as u64,
            });
        }
        Ok(())
    }
}
