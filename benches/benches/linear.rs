//! The linearised loop (docs/limits.md, docs/theorem-l.md): the proven upper ends of the
//! brackets — one δ upper end and one β upper end per case, the cover over all gains — and one
//! Theorem L certificate (found and checked), and Theorem N's (with its region), at N = 4 and N = 12;
//! and one whole bracket of `limits` in δ and in β.
//!
//! `cargo bench -p pfc-benches --bench linear`.

use criterion::{BenchmarkId, Criterion};
use pfc_analysis::bracket::{delay_bracket, rate_bracket, LmiSearch};
use pfc_analysis::limits::obstruction::SearchBudget;
use pfc_analysis::limits::upper::{cover_all_gains, delay_upper_end, rate_upper_end, DeltaSearch};
use pfc_analysis::linear::local::{local_region, LocalOptions};
use pfc_analysis::linear::theorem_l::{certify, check, CertifyOptions};
use pfc_analysis::theorems::{Corrected, DecayTheorem, Linearised, Local};
use pfc_analysis::DelayFrame;
use pfc_models::{DelayBounds, Formation};

fn cases() -> Vec<(&'static str, Formation, f64)> {
    vec![("N=4 circle", Formation::circle(4, 6.0).unwrap(), 5e-3), ("N=12 twelve", Formation::twelve(), 1.7e-3)]
}

fn upper_ends(c: &mut Criterion) {
    let mut group = c.benchmark_group("upper end");
    group.sample_size(10);
    for (name, f, k) in cases() {
        group.bench_function(BenchmarkId::new("delta at tau_mean = 75 s", name), |b| {
            b.iter(|| delay_upper_end(&f, k, 0.01, DelayFrame::TauMean(75.0), DeltaSearch::DEFAULT).unwrap())
        });
        let bounds = DelayBounds::new(120.0, 180.0).unwrap();
        group.bench_function(BenchmarkId::new("beta on 120-180 s", name), |b| {
            b.iter(|| rate_upper_end(&f, k, bounds, SearchBudget::DEFAULT).unwrap())
        });
    }
    group.bench_function("cover of every gain on 120-180 s", |b| {
        b.iter(|| cover_all_gains(DelayBounds::new(120.0, 180.0).unwrap(), 0.0064).unwrap())
    });
    group.finish();
}

fn theorem_l(c: &mut Criterion) {
    let mut group = c.benchmark_group("Theorem L certificate");
    group.sample_size(10);
    for (name, f, k) in cases() {
        let bounds = DelayBounds::new(0.0, 30.0).unwrap();
        group.bench_function(BenchmarkId::new("find and check on [0, 30] s", name), |b| {
            b.iter(|| certify(&f, k, 0.01, bounds, CertifyOptions::DEFAULT).unwrap())
        });
        let cert = certify(&f, k, 0.01, bounds, CertifyOptions::DEFAULT).unwrap();
        group.bench_function(BenchmarkId::new("check only", name), |b| b.iter(|| check(&cert)));
    }
    group.finish();
}

/// Theorem N: one local certificate with its radius (find, Theorem L's check, the bootstrap),
/// and the region of a given certificate alone.
fn theorem_n(c: &mut Criterion) {
    let mut group = c.benchmark_group("Theorem N certificate");
    group.sample_size(10);
    for (name, f, k) in cases() {
        let bounds = DelayBounds::new(0.0, 30.0).unwrap();
        group.bench_function(BenchmarkId::new("find, check and region on [0, 30] s", name), |b| {
            b.iter(|| {
                let cert = certify(&f, k, 0.01, bounds, CertifyOptions::DEFAULT).unwrap();
                local_region(&cert, LocalOptions::DEFAULT).unwrap()
            })
        });
        let cert = certify(&f, k, 0.01, bounds, CertifyOptions::DEFAULT).unwrap();
        group.bench_function(BenchmarkId::new("check and region only", name), |b| {
            b.iter(|| local_region(&cert, LocalOptions::DEFAULT).unwrap())
        });
    }
    group.finish();
}

/// One bracket of `limits` (`analysis/src/bracket.rs`): the δ bracket at N = 4, K = 5e-3,
/// β = 0.01 from τ_lo = 0 with every sound theorem's end (Theorem 2′, N, L), and the β bracket on
/// 120–180 s at K = 2.5e-4.
fn brackets(c: &mut Criterion) {
    let mut group = c.benchmark_group("bracket");
    group.sample_size(10);
    let f = Formation::circle(4, 6.0).unwrap();
    let sound: [&'static dyn DecayTheorem; 3] = [&Corrected, &Local, &Linearised];
    group.bench_function("delta, N=4, every sound theorem", |b| {
        b.iter(|| delay_bracket(&f, (5e-3, 0.01, DelayFrame::TauLo(0.0)), &sound, LmiSearch::defaults(), &mut |_| {}))
    });
    let bounds = DelayBounds::new(120.0, 180.0).unwrap();
    group.bench_function("beta on 120-180 s, N=4, every sound theorem", |b| {
        b.iter(|| rate_bracket(&f, 2.5e-4, bounds, &sound, LmiSearch::defaults(), &mut |_| {}))
    });
    group.finish();
}

criterion::criterion_group!(benches, upper_ends, theorem_l, theorem_n, brackets);
criterion::criterion_main!(benches);
