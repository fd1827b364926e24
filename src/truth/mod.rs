//! Certified ground truth: witness paths, path checker, truth tables, scoring (METHOD.md section 6). Being written.
