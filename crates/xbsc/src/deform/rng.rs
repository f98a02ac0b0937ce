//! A small seeded pseudo-random generator and an exponential built from `+ - * /` only, so that
//! simulated annealing gives bit-identical results for a seed on every platform, wasm included
//! (IEEE 754 makes the basic operations exact; `f64::exp` comes from the platform's libm).

/// SplitMix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators",
/// OOPSLA 2014, doi:10.1145/2660193.2660195), in Vigna's public-domain formulation: a 64-bit
/// Weyl sequence passed through a mixing function. Every seed, zero included, is fine.
#[derive(Clone, Debug)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64 { state: seed }
    }

    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`: the top 53 bits as a fraction, so every value is exact.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A fair coin.
    pub fn next_bool(&mut self) -> bool {
        self.next_u64() >> 63 == 1
    }
}

/// `e^(-x)` for `x >= 0` (and 1 for `x <= 0` or NaN), to a relative error below 1e-14, with
/// basic arithmetic only: `x = k ln 2 + r` with `0 <= r < ln 2`, `e^(-r)` by its Taylor series
/// to the 18th power (the remainder is below `ln2^19 / 19! < 1e-19`), and `2^(-k)` built from
/// its bits. Used for the acceptance probability, where platform-dependent last bits would
/// change which moves are accepted.
pub fn exp_neg(x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 {
        return 1.0;
    }
    // Below 2^-1022 the result is subnormal; for acceptance, zero is as good.
    if x >= 708.0 {
        return 0.0;
    }
    // Cody–Waite reduction with fdlibm's two-part ln 2: `k · LN_2_HIGH` is exact (the high
    // part has 32 significant bits), so `r` carries no error from the size of `k`.
    const LN_2_HIGH: f64 = 0.693_147_180_369_123_8;
    const LN_2_LOW: f64 = 1.908_214_929_270_587_7e-10;
    let mut k = (x / std::f64::consts::LN_2) as u64;
    let mut r = (x - k as f64 * LN_2_HIGH) - k as f64 * LN_2_LOW;
    // `x / ln 2` may round up across an integer; keep `r` in `[0, ln 2)`.
    if r < 0.0 {
        k -= 1;
        r = (x - k as f64 * LN_2_HIGH) - k as f64 * LN_2_LOW;
    }
    let mut term = 1.0;
    let mut sum = 1.0;
    for n in 1..=18 {
        term *= -r / n as f64;
        sum += term;
    }
    // 2^(-k) for 0 <= k <= 1021: exponent field 1023 - k.
    let power = f64::from_bits((1023 - k) << 52);
    sum * power
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_matches_the_reference_sequence() {
        // The first outputs of Vigna's splitmix64.c for seed 1234567.
        let mut rng = SplitMix64::new(1234567);
        let expected: [u64; 5] = [
            6457827717110365317,
            3203168211198807973,
            9817491932198370423,
            4593380528125082431,
            16408922859458223821,
        ];
        for value in expected {
            assert_eq!(rng.next_u64(), value);
        }
    }

    #[test]
    fn uniform_values_stay_in_the_unit_interval_and_fill_it() {
        let mut rng = SplitMix64::new(7);
        let mut sum = 0.0;
        let count = 100_000;
        for _ in 0..count {
            let u = rng.next_f64();
            assert!((0.0..1.0).contains(&u));
            sum += u;
        }
        // Mean of U[0,1) is 1/2 with standard error 1/sqrt(12 n) ≈ 0.0009.
        assert!((sum / count as f64 - 0.5).abs() < 0.005);
    }

    #[test]
    fn exp_neg_matches_the_exponential() {
        let mut x: f64 = 0.0;
        while x < 700.0 {
            let expected = (-x).exp();
            let got = exp_neg(x);
            assert!(
                (got - expected).abs() <= 1e-14 * expected,
                "exp_neg({x}) = {got}, expected {expected}"
            );
            x = x * 1.37 + 0.01;
        }
        assert_eq!(exp_neg(0.0), 1.0);
        assert_eq!(exp_neg(-3.0), 1.0);
        assert_eq!(exp_neg(f64::NAN), 1.0);
        assert_eq!(exp_neg(1e9), 0.0);
        assert_eq!(exp_neg(f64::INFINITY), 0.0);
    }
}
