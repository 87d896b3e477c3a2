//! Seeded randomness. Every random choice of the toolkit goes through here so that the same
//! seed gives the same bits on every machine.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// A ChaCha8 stream for `seed`, with `purpose` selecting an independent stream so that
/// frames, initial positions and delays drawn from one seed do not share bits.
pub fn seeded(seed: u64, purpose: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(purpose);
    rng
}

/// A uniform number in [0, 1) that depends only on `(seed, pair, segment)`: random access
/// into a piecewise-constant delay pattern without storing it. SplitMix64's finaliser
/// (Steele, Lea, Flood 2014) mixes the three words; 53 bits give the mantissa.
pub fn unit_hash(seed: u64, pair: u64, segment: u64) -> f64 {
    let mut z = seed ^ pair.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ segment.wrapping_mul(0xD1B5_4A32_D192_ED03);
    for _ in 0..2 {
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
    }
    (z >> 11) as f64 / (1u64 << 53) as f64
}
