//! Baseline: McCarthy-style sampled alpha shape (METHOD.md section 4). Being written.
