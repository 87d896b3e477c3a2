//! The mathematics of Sections 4–5 of the paper: Lemma-2 matrices, Ω of (27), the exact
//! decomposition that the solver sees, certificates with a rigorous check, Algorithms 1–2.

use lapack_faer as _;

pub mod sdp;
