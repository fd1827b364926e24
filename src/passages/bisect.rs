//! Bisection on `grow` (upper bounds by repeated builds, any method) and on the witness
//! clearance (lower bounds). Written next.
