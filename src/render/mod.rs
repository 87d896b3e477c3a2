//! What the program writes for people: SVG figures, the files of one simulated run, and the
//! verification report.

pub mod figures;
pub mod report;
pub mod run;
