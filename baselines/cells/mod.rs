//! Baseline: certified cell decomposition (METHOD.md section 5). Being written.
