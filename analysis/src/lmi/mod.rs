//! The LMIs: Lemma 2's matrices, Ω of (27) and Ω′ of (T′7), their exact decomposition and units
//! as the solver sees them, certificates with their rigorous check, what one solve decides, the
//! theorem behind an LMI and Theorem 2′'s region of starts.

pub mod certificate;
pub mod decision;
pub mod decomposition;
pub mod lemma2;
pub mod lmi_data;
pub mod omega;
pub mod omega_corrected;
pub mod region;
pub mod theorem;
pub mod theorem2;
pub mod units;
