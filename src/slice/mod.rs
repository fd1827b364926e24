//! The slice method (METHOD.md section 2). Being written.
