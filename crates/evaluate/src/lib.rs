//! Evaluation (skeleton).
