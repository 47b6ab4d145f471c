//! Spectral estimation: Welch's averaged modified periodogram (Welch 1967,
//! IEEE Trans. Audio Electroacoust. 15(2)) for one-sided power and cross
//! spectral densities.
//!
//! ```text
//! P(f_k) = c_k / (fs * sum w[n]^2) * mean over segments |sum w[n] x[n] e^{-i 2 pi k n / L}|^2
//! c_k = 1 at DC and (even L) Nyquist, 2 elsewhere (one-sided density)
//! ```
//! Segments have length `L = segment_len`, a periodic Hann window `w`, and start
//! every `round(L * (1 - overlap))` samples. No detrending is applied (the
//! mean leaks only into the first two bins with a Hann window). The density is
//! in (unit)^2/Hz, so its integral over frequency is the variance of `x`.
//!
//! [`Welch`] accumulates block by block so arbitrarily long sources can be
//! analysed in constant memory; [`welch_psd`] and [`welch_csd`] are the
//! one-shot forms.

use crate::error::{Error, Result};
use realfft::{RealFftPlanner, RealToComplex};
use rustfft::num_complex::Complex64;
use std::sync::Arc;

/// Data window of the Welch segments (both DFT-even, "periodic" forms).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Window {
    /// Hann, `w[n] = 0.5 - 0.5 cos(2 pi n / L)`.
    #[default]
    Hann,
    /// Hamming, `w[n] = 0.54 - 0.46 cos(2 pi n / L)`.
    Hamming,
}

impl Window {
    /// Window value at sample `n` of a segment of length `len`.
    pub fn value(self, n: usize, len: usize) -> f64 {
        let c = (2.0 * std::f64::consts::PI * n as f64 / len as f64).cos();
        match self {
            Window::Hann => 0.5 - 0.5 * c,
            Window::Hamming => 0.54 - 0.46 * c,
        }
    }
}

/// Streaming Welch estimator of the one-sided auto spectral density of one
/// signal, or (with two inputs) of the cross spectral density `G_xy`.
pub struct Welch {
    fs: f64,
    seg: usize,
    step: usize,
    window: Vec<f64>,
    win_power: f64,
    fft: Arc<dyn RealToComplex<f64>>,
    /// Pending input samples (at most `seg` + one block).
    buf_x: Vec<f64>,
    buf_y: Vec<f64>,
    scratch_in: Vec<f64>,
    spec_x: Vec<Complex64>,
    spec_y: Vec<Complex64>,
    scratch: Vec<Complex64>,
    acc: Vec<Complex64>,
    segments: u64,
    cross: bool,
}

impl std::fmt::Debug for Welch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Welch")
            .field("fs", &self.fs)
            .field("segment_len", &self.seg)
            .field("step", &self.step)
            .field("segments", &self.segments)
            .finish()
    }
}

impl Welch {
    /// An auto-spectrum estimator (Welch 1967) with a Hann window.
    ///
    /// # Errors
    /// [`Error::SampleRate`] if `fs` is not positive and finite;
    /// [`Error::Argument`] if `segment_len < 4` or `overlap` is not in `[0, 1)`.
    pub fn new(fs: f64, segment_len: usize, overlap: f64) -> Result<Self> {
        Self::build(fs, segment_len, overlap, false, Window::Hann)
    }

    /// As [`Welch::new`] (`cross = false`) or [`Welch::new_cross`] with the
    /// given data window.
    ///
    /// # Errors
    /// As [`Welch::new`].
    pub fn with_window(
        fs: f64,
        segment_len: usize,
        overlap: f64,
        cross: bool,
        window: Window,
    ) -> Result<Self> {
        Self::build(fs, segment_len, overlap, cross, window)
    }

    /// A cross-spectrum estimator `G_xy = 2 conj(X) Y / (fs sum w^2)` (one-sided).
    ///
    /// # Errors
    /// As [`Welch::new`].
    pub fn new_cross(fs: f64, segment_len: usize, overlap: f64) -> Result<Self> {
        Self::build(fs, segment_len, overlap, true, Window::Hann)
    }

    fn build(fs: f64, seg: usize, overlap: f64, cross: bool, win: Window) -> Result<Self> {
        if !(fs.is_finite() && fs > 0.0) {
            return Err(Error::SampleRate {
                fs,
                message: "must be positive and finite".into(),
            });
        }
        if seg < 4 {
            return Err(Error::Argument {
                what: "Welch segment length".into(),
                value: seg.to_string(),
                message: "must be at least 4 samples".into(),
            });
        }
        if !(overlap.is_finite() && (0.0..1.0).contains(&overlap)) {
            return Err(Error::Argument {
                what: "Welch overlap".into(),
                value: overlap.to_string(),
                message: "must be in [0, 1)".into(),
            });
        }
        let step = ((seg as f64 * (1.0 - overlap)).round() as usize).clamp(1, seg);
        // Periodic (DFT-even) window, the form used for spectral analysis.
        let window: Vec<f64> = (0..seg).map(|n| win.value(n, seg)).collect();
        let win_power = window.iter().map(|w| w * w).sum();
        let fft = RealFftPlanner::<f64>::new().plan_fft_forward(seg);
        let spec_x = fft.make_output_vec();
        let spec_y = fft.make_output_vec();
        let scratch = fft.make_scratch_vec();
        let acc = vec![Complex64::new(0.0, 0.0); seg / 2 + 1];
        Ok(Welch {
            fs,
            seg,
            step,
            window,
            win_power,
            fft,
            buf_x: Vec::with_capacity(2 * seg),
            buf_y: Vec::with_capacity(if cross { 2 * seg } else { 0 }),
            scratch_in: vec![0.0; seg],
            spec_x,
            spec_y,
            scratch,
            acc,
            segments: 0,
            cross,
        })
    }

    /// Number of segments averaged so far.
    pub fn segments(&self) -> u64 {
        self.segments
    }

    /// Add samples of the (single) signal.
    ///
    /// # Panics
    /// If this is a cross-spectrum estimator (use [`Welch::push_pair`]).
    pub fn push(&mut self, x: &[f64]) {
        assert!(!self.cross, "Welch::push on a cross-spectrum estimator");
        for chunk in x.chunks(self.seg) {
            self.buf_x.extend_from_slice(chunk);
            self.drain();
        }
    }

    /// Add samples of both signals (cross spectrum).
    ///
    /// # Panics
    /// If `x` and `y` differ in length or this is an auto-spectrum estimator.
    pub fn push_pair(&mut self, x: &[f64], y: &[f64]) {
        assert!(self.cross, "Welch::push_pair on an auto-spectrum estimator");
        assert_eq!(x.len(), y.len(), "Welch::push_pair: lengths differ");
        for (cx, cy) in x.chunks(self.seg).zip(y.chunks(self.seg)) {
            self.buf_x.extend_from_slice(cx);
            self.buf_y.extend_from_slice(cy);
            self.drain();
        }
    }

    fn transform(&mut self, which: usize) {
        let buf = if which == 0 { &self.buf_x } else { &self.buf_y };
        for ((o, &v), &w) in self.scratch_in.iter_mut().zip(buf).zip(&self.window) {
            *o = v * w;
        }
        let out = if which == 0 {
            &mut self.spec_x
        } else {
            &mut self.spec_y
        };
        // Lengths are fixed at construction, so this cannot fail.
        self.fft
            .process_with_scratch(&mut self.scratch_in, out, &mut self.scratch)
            .expect("FFT buffer lengths fixed at construction");
    }

    fn drain(&mut self) {
        while self.buf_x.len() >= self.seg {
            self.transform(0);
            if self.cross {
                self.transform(1);
                for ((a, x), y) in self.acc.iter_mut().zip(&self.spec_x).zip(&self.spec_y) {
                    *a += x.conj() * y;
                }
                self.buf_y.drain(..self.step);
            } else {
                for (a, x) in self.acc.iter_mut().zip(&self.spec_x) {
                    a.re += x.norm_sqr();
                }
            }
            self.buf_x.drain(..self.step);
            self.segments += 1;
        }
    }

    /// Frequencies of the estimate, `k fs / L` for `k = 0..=L/2`.
    pub fn frequencies(&self) -> Vec<f64> {
        (0..self.acc.len())
            .map(|k| k as f64 * self.fs / self.seg as f64)
            .collect()
    }

    fn scaled(&self) -> Result<Vec<Complex64>> {
        if self.segments == 0 {
            return Err(Error::input(format!(
                "Welch estimate needs at least one full segment of {} samples",
                self.seg
            )));
        }
        let norm = 1.0 / (self.fs * self.win_power * self.segments as f64);
        let last = self.acc.len() - 1;
        Ok(self
            .acc
            .iter()
            .enumerate()
            .map(|(k, a)| {
                let one_sided = if k == 0 || (k == last && self.seg.is_multiple_of(2)) {
                    1.0
                } else {
                    2.0
                };
                a * (norm * one_sided)
            })
            .collect())
    }

    /// One-sided auto spectral density (unit^2/Hz) at [`Welch::frequencies`].
    ///
    /// # Errors
    /// [`Error::Input`] if not even one full segment was pushed.
    pub fn psd(&self) -> Result<(Vec<f64>, Vec<f64>)> {
        let s = self.scaled()?;
        Ok((self.frequencies(), s.iter().map(|c| c.re).collect()))
    }

    /// One-sided cross spectral density `G_xy` (complex) at [`Welch::frequencies`].
    ///
    /// # Errors
    /// [`Error::Input`] if not even one full segment was pushed.
    pub fn csd(&self) -> Result<(Vec<f64>, Vec<Complex64>)> {
        Ok((self.frequencies(), self.scaled()?))
    }
}

/// One-sided power spectral density by Welch's method (Welch 1967) with a
/// periodic Hann window; returns `(frequencies_hz, psd)`.
///
/// # Errors
/// [`Error::SampleRate`] for a bad `fs`; [`Error::Argument`] for a bad segment
/// length or overlap; [`Error::Input`] if `x` is shorter than one segment or
/// holds a non-finite value.
pub fn welch_psd(
    x: &[f64],
    fs: f64,
    segment_len: usize,
    overlap: f64,
) -> Result<(Vec<f64>, Vec<f64>)> {
    check_finite(x)?;
    let mut w = Welch::new(fs, segment_len, overlap)?;
    w.push(x);
    w.psd()
}

/// One-sided cross spectral density `G_xy(f)` by Welch's method (Bendat &
/// Piersol, Random Data, eq. (11.106)); `H1 = G_xy / G_xx` estimates the
/// frequency response from `x` to `y`.
///
/// # Errors
/// As [`welch_psd`], and [`Error::Input`] if the lengths differ.
pub fn welch_csd(
    x: &[f64],
    y: &[f64],
    fs: f64,
    segment_len: usize,
    overlap: f64,
) -> Result<(Vec<f64>, Vec<Complex64>)> {
    if x.len() != y.len() {
        return Err(Error::input(format!(
            "cross spectrum: signal lengths differ ({} vs {})",
            x.len(),
            y.len()
        )));
    }
    check_finite(x)?;
    check_finite(y)?;
    let mut w = Welch::new_cross(fs, segment_len, overlap)?;
    w.push_pair(x, y);
    w.csd()
}

fn check_finite(x: &[f64]) -> Result<()> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(Error::input(format!(
            "spectral estimate: sample {i} is not finite ({})",
            x[i]
        ))),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn sine_power_lands_in_its_bin() {
        // A sine of amplitude A at a bin centre has variance A^2/2; the PSD
        // integrated over the Hann main lobe (3 bins) recovers it exactly
        // (Parseval for the periodic Hann window), tolerance 1e-9 relative.
        let fs = 128.0;
        let n = 4096;
        let a = 3.0;
        let f0 = 16.0;
        let x: Vec<f64> = (0..n)
            .map(|i| a * (2.0 * PI * f0 * i as f64 / fs).sin())
            .collect();
        let (f, p) = welch_psd(&x, fs, 256, 0.5).unwrap();
        let df = f[1] - f[0];
        let k = (f0 / df).round() as usize;
        let power: f64 = p[k - 1..=k + 1].iter().sum::<f64>() * df;
        assert!((power - a * a / 2.0).abs() < 1e-9 * a * a, "power {power}");
    }

    /// Deterministic LCG white noise, uniform on [-0.5, 0.5).
    fn lcg_noise(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
            .collect()
    }

    #[test]
    fn white_noise_level_and_integral() {
        // Deterministic LCG white noise, uniform on [-0.5, 0.5): variance 1/12,
        // one-sided density 2 var / fs. Averaged over 255 bins and ~250
        // segments the relative standard error is < 0.5 %; tolerance 2 %.
        let fs = 100.0;
        let x = lcg_noise(64_000, 12345);
        let (_f, p) = welch_psd(&x, fs, 512, 0.5).unwrap();
        let mean: f64 = p[1..256].iter().sum::<f64>() / 255.0;
        let expect = 2.0 / 12.0 / fs;
        assert!((mean / expect - 1.0).abs() < 0.02, "{mean} vs {expect}");
    }

    #[test]
    fn csd_of_delayed_copy_has_linear_phase() {
        // y[n] = 2 x[n - 3]: H1 = Gxy/Gxx = 2 e^{-i w 3/fs} exactly for a
        // noise-free delay apart from segment-edge effects (3 of 512 samples):
        // tolerance 2 % in magnitude and 0.05 rad in phase on mid bins.
        let fs = 50.0;
        let x = lcg_noise(40_000, 7);
        let y: Vec<f64> = (0..x.len())
            .map(|i| if i >= 3 { 2.0 * x[i - 3] } else { 0.0 })
            .collect();
        let (f, gxy) = welch_csd(&x, &y, fs, 512, 0.5).unwrap();
        let (_, gxx) = welch_psd(&x, fs, 512, 0.5).unwrap();
        for k in (10..200).step_by(17) {
            let h = gxy[k] / gxx[k];
            let expect = Complex64::from_polar(2.0, -2.0 * PI * f[k] * 3.0 / fs);
            assert!((h.norm() - 2.0).abs() < 0.04, "k={k} |H|={}", h.norm());
            assert!((h / expect).arg().abs() < 0.05, "k={k} phase");
        }
    }

    #[test]
    fn rejects_bad_arguments() {
        let x = vec![0.0; 100];
        assert!(matches!(
            welch_psd(&x, -1.0, 16, 0.5),
            Err(Error::SampleRate { .. })
        ));
        assert!(matches!(
            welch_psd(&x, 10.0, 2, 0.5),
            Err(Error::Argument { .. })
        ));
        assert!(matches!(
            welch_psd(&x, 10.0, 16, 1.0),
            Err(Error::Argument { .. })
        ));
        assert!(matches!(
            welch_psd(&x, 10.0, 256, 0.5),
            Err(Error::Input { .. })
        ));
        let mut y = x.clone();
        y[5] = f64::NAN;
        assert!(matches!(
            welch_psd(&y, 10.0, 16, 0.5),
            Err(Error::Input { .. })
        ));
    }

    #[test]
    fn streaming_equals_one_shot() {
        let x: Vec<f64> = (0..5000).map(|i| ((i * 7919) % 101) as f64).collect();
        let (_, a) = welch_psd(&x, 10.0, 256, 0.75).unwrap();
        let mut w = Welch::new(10.0, 256, 0.75).unwrap();
        for c in x.chunks(37) {
            w.push(c);
        }
        let (_, b) = w.psd().unwrap();
        assert_eq!(a, b);
    }
}
