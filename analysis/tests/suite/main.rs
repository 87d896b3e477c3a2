//! The analysis crate's integration tests, in one test binary (one link and one
//! instantiation of the generics instead of one per file).

mod enclosures;
mod linear_loop;
mod lmi_certificates;
mod lmi_corrected;
mod lmi_design;
mod lmi_formulations;
mod lmi_infeasibility;
mod lmi_sweeps;
mod lmi_theorem2;
mod module_graph;
mod reference;
mod sdp_known;
mod theorem_local;
