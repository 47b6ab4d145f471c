//! Frequency-domain weighting: multiply the spectrum of the record by the
//! analog response of ISO 8041-1:2017 formula (5), with the record held at
//! its start and end values outside it (the same start state as the
//! streaming IIR filters).

use super::{analog_sections, cascade_response, Weighting};
use crate::error::{Error, Result};
use realfft::RealFftPlanner;

/// Duration over which the held start and end values are averaged by
/// [`weight_fft`], s (the same first second the IIR filters are primed
/// with, `analysis::PRIME_SECONDS`).
pub const HOLD_SECONDS: f64 = 1.0;

/// [`weight_fft_held`] with the mean of the first and of the last
/// [`HOLD_SECONDS`] of the record as held values.
///
/// # Errors
/// As [`weight_fft_held`].
pub fn weight_fft(w: Weighting, fs: f64, x: &[f64]) -> Result<Vec<f64>> {
    let hold = if fs.is_finite() && fs > 0.0 {
        ((HOLD_SECONDS * fs).round() as usize).max(1)
    } else {
        1
    };
    weight_fft_held(w, fs, x, hold)
}

/// Weight `x` (sampled at `fs` Hz) in the frequency domain with the analog
/// response of `w` (ISO 8041-1:2017 formula (5)), the record held before
/// its first sample at the mean of its first `hold` samples and after its
/// last sample at the mean of its last `hold` samples.
///
/// * **Start state.** This is the convention of the streaming path, whose
///   filters start in the steady state of the first-second mean
///   ([`crate::weighting::SosFilter::prime`]): a record that begins while
///   a vehicle brakes or tilts (a start offset different from the
///   whole-record mean) gets no start transient, and a gravity offset none
///   either. Removing the whole-record mean and starting from rest instead
///   (the convention before) turns the difference between the first-second
///   mean and the record mean into a step at t = 0, whose weighted
///   response inflates MTVV (always at t ~ 1 s), VDV and a_w.
/// * **Padding.** Each side is padded with its held value for 30 time
///   constants of the slowest analog pole of `w` (e^-30 ~ 1e-13 of the
///   step response left; the slowest pole is the band-limiting high pass:
///   `1 / (2 pi f1 / (2 Q1)) = 0.56 s` for f1 = 0.4 Hz, so 16.9 s per
///   side, 84 s for Wf with f1 = 0.08 Hz), then to a length with factors
///   2, 3, 5 only, filled with the end value. The FFT convolution is
///   circular; the periodic extension puts the end padding and then the
///   record's end before the start padding, all more than 30 time
///   constants before the first sample, so nothing wraps onto the
///   evaluated samples. The end padding also gives the small non-causal
///   part of the band-limited impulse response (see below) a held record
///   to see after the last sample. Only the original `x.len()` samples
///   are returned. Memory: about 16 bytes per padded sample.
/// * The response is applied at the bin frequencies `k fs / N` up to
///   Nyquist; at the Nyquist bin only its real part is kept (the output is
///   real). The effective impulse response is therefore the band-limited
///   (time-aliased) version of the analog one, which differs from the
///   analog impulse response only by the weighting's response above
///   `fs / 2`. The DC bin is multiplied by the weighting's exact zero, so
///   any constant (gravity) vanishes.
///
/// The two methods differ only by the IIR design's deviation from the
/// analog response (`weighting_max_deviation_db`): on non-stationary
/// tram/bus-like records at 500 Hz (start offsets of -1.1 and +1.4 m/s^2
/// on x, a cant on y, gravity on z) a_w, VDV and MTVV of every axis agree
/// within 0.03 % (requirement 1 %; tests/weighting.rs), where the former
/// convention inflated MTVV by 72-82 % on x.
/// No minimum sample rate (this mode serves low-rate records too).
///
/// # Errors
/// [`Error::SampleRate`] for non-positive or non-finite `fs`,
/// [`Error::Input`] for an empty record or non-finite samples.
pub fn weight_fft_held(w: Weighting, fs: f64, x: &[f64], hold: usize) -> Result<Vec<f64>> {
    if !(fs.is_finite() && fs > 0.0) {
        return Err(Error::SampleRate {
            fs,
            message: "must be a positive finite number".into(),
        });
    }
    if x.is_empty() {
        return Err(Error::input("cannot weight an empty record"));
    }
    if let Some(i) = x.iter().position(|v| !v.is_finite()) {
        return Err(Error::input(format!("sample {i} is not finite ({})", x[i])));
    }
    let n = x.len();
    let hold = hold.clamp(1, n);
    let mean = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
    // Everything relative to the start value: a constant has no weighted
    // content (exact zero at DC), and a small zero keeps rounding small.
    let start = mean(&x[..hold]);
    let end = mean(&x[n - hold..]) - start;
    let pad = decay_samples(w, fs).max(1);
    let m = next_fast_len(n.saturating_add(pad.saturating_mul(2)));
    let mut buf = vec![0.0; m];
    for (b, v) in buf[pad..pad + n].iter_mut().zip(x) {
        *b = v - start;
    }
    buf[pad + n..].fill(end);
    filter_circular(w, fs, &mut buf)?;
    buf.copy_within(pad..pad + n, 0);
    buf.truncate(n);
    Ok(buf)
}

/// Circular convolution of `buf` with the weighting: forward FFT, multiply
/// bin `k` by the analog response at `k fs / N` (Nyquist bin: real part
/// only), inverse FFT, scaled by `1 / N`. The analog sections are built
/// once per call, not per bin.
fn filter_circular(w: Weighting, fs: f64, buf: &mut [f64]) -> Result<()> {
    let m = buf.len();
    let sections = analog_sections(w);
    let mut planner = RealFftPlanner::<f64>::new();
    let r2c = planner.plan_fft_forward(m);
    let c2r = planner.plan_fft_inverse(m);
    let mut spec = r2c.make_output_vec();
    r2c.process(buf, &mut spec)
        .map_err(|e| Error::input(format!("FFT failed: {e}")))?;
    let df = fs / m as f64;
    let last = spec.len() - 1;
    for (k, c) in spec.iter_mut().enumerate() {
        *c *= cascade_response(&sections, k as f64 * df);
        if k == 0 || (k == last && m.is_multiple_of(2)) {
            c.im = 0.0;
        }
    }
    c2r.process(&mut spec, buf)
        .map_err(|e| Error::input(format!("inverse FFT failed: {e}")))?;
    let scale = 1.0 / m as f64;
    for v in buf.iter_mut() {
        *v *= scale;
    }
    Ok(())
}

/// Samples for the slowest analog pole of `w` to decay by e^-30.
fn decay_samples(w: Weighting, fs: f64) -> usize {
    let mut sigma_min = f64::INFINITY;
    for s in analog_sections(w) {
        let [d0, d1, d2] = s.den;
        let disc = d1 * d1 - 4.0 * d0 * d2;
        let sigma = if disc < 0.0 {
            d1 / (2.0 * d2)
        } else {
            // smaller |root| of the real pair
            let q = 0.5 * (d1 + disc.sqrt());
            d0 / q
        };
        sigma_min = sigma_min.min(sigma.abs());
    }
    let t = 30.0 / sigma_min;
    let samples = (t * fs).ceil();
    if samples.is_finite() && samples < 1e9 {
        samples as usize
    } else {
        1_000_000_000
    }
}

/// Smallest `2^a 3^b 5^c >= n`.
fn next_fast_len(n: usize) -> usize {
    let n = n.max(1);
    let mut best = n.next_power_of_two();
    let mut p5 = 1usize;
    while p5 < best {
        let mut p35 = p5;
        while p35 < best {
            let mut p = p35;
            while p < n {
                p *= 2;
            }
            best = best.min(p);
            p35 *= 3;
        }
        p5 *= 5;
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_len() {
        assert_eq!(next_fast_len(1), 1);
        assert_eq!(next_fast_len(7), 8);
        assert_eq!(next_fast_len(11), 12);
        assert_eq!(next_fast_len(1001), 1024);
        assert_eq!(next_fast_len(2001), 2025);
        for n in 1..2000 {
            let m = next_fast_len(n);
            assert!(m >= n);
            let mut r = m;
            for p in [2, 3, 5] {
                while r.is_multiple_of(p) {
                    r /= p;
                }
            }
            assert_eq!(r, 1, "{n} -> {m}");
        }
    }

    #[test]
    fn rejects_bad_input() {
        assert!(weight_fft(Weighting::Wk, 100.0, &[]).is_err());
        assert!(weight_fft(Weighting::Wk, 0.0, &[1.0]).is_err());
        assert!(weight_fft(Weighting::Wk, 100.0, &[1.0, f64::NAN]).is_err());
    }

    #[test]
    fn hoisted_sections_equal_per_bin_analog_response() {
        // The circular convolution with sections built once equals the
        // same computation with `Weighting::analog_response` evaluated per
        // bin (the former implementation) to 1e-12 of the signal scale.
        for (w, fs, n) in [
            (Weighting::Wk, 500.0, 12_000),
            (Weighting::Wd, 1000.0, 6_075),
            (Weighting::Wf, 20.0, 4_096),
            (Weighting::Wb, 2000.0, 10_000),
        ] {
            let x: Vec<f64> = (0..n)
                .map(|i| ((i * 7919 + 13) % 1009) as f64 / 504.5 - 1.0)
                .collect();
            let mut a = x.clone();
            filter_circular(w, fs, &mut a).unwrap();
            let mut b = x.clone();
            let mut planner = RealFftPlanner::<f64>::new();
            let r2c = planner.plan_fft_forward(n);
            let c2r = planner.plan_fft_inverse(n);
            let mut spec = r2c.make_output_vec();
            r2c.process(&mut b, &mut spec).unwrap();
            let last = spec.len() - 1;
            for (k, c) in spec.iter_mut().enumerate() {
                *c *= w.analog_response(k as f64 * fs / n as f64);
                if k == 0 || (k == last && n % 2 == 0) {
                    c.im = 0.0;
                }
            }
            c2r.process(&mut spec, &mut b).unwrap();
            let worst = a
                .iter()
                .zip(&b)
                .map(|(p, q)| (p - q / n as f64).abs())
                .fold(0.0, f64::max);
            assert!(worst <= 1e-12, "{w}: {worst:e}");
        }
    }

    #[test]
    fn constant_gives_zero() {
        let y = weight_fft(Weighting::Wk, 100.0, &[9.81; 500]).unwrap();
        assert!(y.iter().all(|v| v.abs() < 1e-12));
    }
}
