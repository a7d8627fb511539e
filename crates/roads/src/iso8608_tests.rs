//! The random roads against ISO 8608's spectrum: their RMS height over a long run, their PSD
//! estimated from sampled profiles, the factor between classes; their reproducibility; their rates
//! and second derivatives against finite differences; the coherence of the two tracks; and every
//! refused setting.

use std::f64::consts::PI;

use super::*;

/// For the statistical tests, which sample long profiles.
impl Iso8608Road {
    /// The road at t_0, t_0 + Δt, …, t_0 + (count − 1) Δt: the same as [`Self::at`] at each time
    /// (to ~1e-12 relative), several times faster, since between exact evaluations every 256 samples
    /// each harmonic's e^(ikx) is turned by e^(ikVΔt) with a complex product instead of a sine and a
    /// cosine.
    fn samples(&self, t0: f64, dt: f64, count: usize) -> Vec<RoadSample> {
        const EXACT_EVERY: usize = 256;
        let speed = self.settings.speed;
        // Each harmonic's e^(ikx) and e^(ikVΔt), (cos, sin, turn cos, turn sin). The loops below index
        // slices in `while` loops: in a debug build, where the statistical tests run them ~10⁸ times,
        // that is several times faster than iterators or Vec indexing.
        let harmonics: &[Harmonic] = &self.harmonics;
        let mut states: Vec<[f64; 4]> = harmonics
            .iter()
            .map(|harmonic| {
                let (sin, cos) = (harmonic.wavenumber * speed * dt).sin_cos();
                [1.0, 0.0, cos, sin]
            })
            .collect();
        let states: &mut [[f64; 4]] = &mut states;
        let mut samples = Vec::with_capacity(count);
        for index in 0..count {
            if index % EXACT_EVERY == 0 {
                let x = speed * (t0 + index as f64 * dt);
                for (state, harmonic) in states.iter_mut().zip(harmonics) {
                    let (sin, cos) = (harmonic.wavenumber * x).sin_cos();
                    (state[0], state[1]) = (cos, sin);
                }
            }
            let mut sums = Sums::default();
            let mut i = 0;
            while i < states.len() {
                let [c, s, turn_c, turn_s] = states[i];
                sums.add(&harmonics[i], (c, s));
                (states[i][0], states[i][1]) = (c * turn_c - s * turn_s, c * turn_s + s * turn_c);
                i += 1;
            }
            samples.push(sums.sample(speed));
        }
        samples
    }
}

fn road(class: RoadClass, seed: u64) -> Iso8608Road {
    Iso8608Road::new(&Iso8608Settings::new(class, 20.0, seed)).unwrap()
}

fn with(change: impl FnOnce(&mut Iso8608Settings)) -> Result<Iso8608Road, Iso8608Error> {
    let mut settings = Iso8608Settings::new(RoadClass::C, 20.0, 7);
    change(&mut settings);
    Iso8608Road::new(&settings)
}

/// The left and right heights at every dx = 1 m over `length` m (V = 20 m/s, Δt = 50 ms). Sampling
/// below the shortest wave's Nyquist rate does not bias a mean square or a correlation: an aliased
/// harmonic still averages a²/2 unless 2 n_i dx is within ~dx/length of an integer (n_i near 0.5,
/// 1, 1.5, … cycles/m), and the few harmonics there carry ~1e-4 of the variance each.
fn heights(road: &Iso8608Road, length: f64) -> (Vec<f64>, Vec<f64>) {
    let dt = 1.0 / road.settings().speed;
    let samples = road.samples(0.0, dt, length as usize);
    (samples.iter().map(|s| s.left.height).collect(), samples.iter().map(|s| s.right.height).collect())
}

fn mean_square(values: &[f64]) -> f64 {
    values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let dot: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
    dot / (a.iter().map(|x| x * x).sum::<f64>() * b.iter().map(|y| y * y).sum::<f64>()).sqrt()
}

#[test]
fn the_class_values_are_iso_8608s() {
    let expected = [16e-6, 64e-6, 256e-6, 1024e-6, 4096e-6, 16384e-6, 65536e-6, 262144e-6];
    for (class, value) in RoadClass::ALL.into_iter().zip(expected) {
        assert!((class.reference_psd() - value).abs() < 1e-15 * value, "{class}");
        assert_eq!(class.displacement_psd(REFERENCE_FREQUENCY), class.reference_psd());
        // w = 2: a tenth of n_0, a hundred times the PSD.
        assert!((class.displacement_psd(0.01) / class.reference_psd() - 100.0).abs() < 1e-9);
        assert_eq!(RoadClass::parse(&class.to_string()), Ok(class));
        assert_eq!(RoadClass::parse(&class.letter().to_ascii_lowercase().to_string()), Ok(class));
    }
}

/// Over a long run a track's mean square is Σ a_i²/2 = ∫ G_d dn = G_d(n_0) n_0² (1/n_1 − 1/n_2)
/// (exact for the harmonics, by the choice of their frequencies); what is left comes from the
/// finite run: the longest waves (91 m) carry most of the height, and neighbouring harmonics there
/// are 1.2e-4 cycles/m apart, so a 20 km run sees each pair beat about 2.4 times.
#[test]
fn rms_height_over_a_long_run_is_that_of_the_class() {
    for (class, seed) in [(RoadClass::A, 1), (RoadClass::D, 2)] {
        let road = road(class, seed);
        let expected = class.band_variance(ISO_BAND.0, ISO_BAND.1).sqrt();
        let harmonics: f64 = road.harmonics.iter().map(|h| (h.left.0 * h.left.0 + h.left.1 * h.left.1) / 2.0).sum();
        assert!((harmonics.sqrt() / expected - 1.0).abs() < 1e-12, "{class}: Σ a²/2 is ∫ G_d dn");
        let (left, right) = heights(&road, 20_000.0);
        for (track, values) in [("left", &left), ("right", &right)] {
            let rms = mean_square(values).sqrt();
            eprintln!("class {class} {track}: RMS {rms:.6e} m, ISO {expected:.6e} m, ratio {:.4}", rms / expected);
            assert!((rms / expected - 1.0).abs() < 0.03, "class {class} {track}: RMS {rms} vs {expected}");
        }
    }
}

/// The PSD of sampled profiles at seven spatial frequencies from 0.02 to 2 cycles/m: a Hann-windowed
/// periodogram by direct DFT over 32 wavelengths sampled 16 times a wavelength, averaged over 4
/// stretches of road 5 km apart for each of 12 seeds. The window's main lobe, ±6 % of n, holds about 11
/// harmonics; aliasing adds about 1 % (the PSD falls as n⁻²); each averaged estimate has a spread
/// of about 15 % (48 estimates, of a quantity spread like an exponential, not all independent). So
/// each frequency must agree within 50 % (over 3 spreads), and the line fitted through the seven,
/// much tighter, within 0.15 in slope (−w = −2) and 15 % in level.
#[test]
fn psd_of_sampled_profiles_follows_the_class_line() {
    let class = RoadClass::C;
    let frequencies = [0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0];
    let roads: Vec<Iso8608Road> = (0..12).map(|seed| road(class, 100 + seed)).collect();
    let (cycles, per_cycle) = (32.0, 16usize);
    let count = cycles as usize * per_cycle;
    let window: Vec<f64> = (0..count).map(|k| 0.5 - 0.5 * (2.0 * PI * k as f64 / count as f64).cos()).collect();
    let window_power = window.iter().map(|w| w * w).sum::<f64>() / count as f64;
    let mut points = vec![];
    for n in frequencies {
        let length = cycles / n;
        let dx = length / count as f64;
        let mut estimates = vec![];
        for road in &roads {
            let speed = road.settings().speed;
            for stretch in 0..4 {
                let start = 5000.0 * stretch as f64 + 10.0 * length * stretch as f64;
                let samples = road.samples(start / speed, dx / speed, count);
                let (mut re, mut im) = (0.0, 0.0);
                for (k, (sample, w)) in samples.iter().zip(&window).enumerate() {
                    let (sin, cos) = (2.0 * PI * n * k as f64 * dx).sin_cos();
                    re += sample.left.height * w * cos * dx;
                    im -= sample.left.height * w * sin * dx;
                }
                estimates.push(2.0 * (re * re + im * im) / (length * window_power));
            }
        }
        let estimate = estimates.iter().sum::<f64>() / estimates.len() as f64;
        let ratio = estimate / class.displacement_psd(n);
        eprintln!(
            "n = {n} cycles/m: PSD {estimate:.4e} m³, ISO {:.4e} m³, ratio {ratio:.3}",
            class.displacement_psd(n)
        );
        assert!((0.5..1.5).contains(&ratio), "n = {n}: PSD {estimate} vs {}", class.displacement_psd(n));
        points.push((n.log10(), estimate.log10()));
    }
    let mean = |f: fn(&(f64, f64)) -> f64| points.iter().map(f).sum::<f64>() / points.len() as f64;
    let (mx, my) = (mean(|p| p.0), mean(|p| p.1));
    let slope = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / points.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum::<f64>();
    // The fitted line at n_0 against G_d(n_0).
    let level = 10f64.powf(my + slope * (REFERENCE_FREQUENCY.log10() - mx)) / class.reference_psd();
    eprintln!("fitted slope {slope:.3} (ISO −2), level at n_0 {level:.3} × G_d(n_0)");
    assert!((slope + WAVINESS).abs() < 0.15, "slope {slope}");
    assert!((level - 1.0).abs() < 0.15, "level {level}");
}

/// Each class has four times the PSD of the class before, twice the RMS: with the same seed the
/// road is the same shape, twice as high; with other seeds, twice as high over a long run.
#[test]
fn each_class_is_twice_as_rough_as_the_one_before() {
    for pair in RoadClass::ALL.windows(2) {
        assert!((pair[1].reference_psd() / pair[0].reference_psd() - 4.0).abs() < 1e-12);
    }
    let (a, b) = (road(RoadClass::A, 5), road(RoadClass::B, 5));
    for t in [0.0, 0.37, 12.5, 400.0] {
        let (sa, sb) = (a.at(t), b.at(t));
        for (pa, pb) in [(sa.left, sb.left), (sa.right, sb.right)] {
            assert!((pb.height - 2.0 * pa.height).abs() < 1e-12 * pb.height.abs().max(1e-3), "t={t}");
            assert!((pb.rate - 2.0 * pa.rate).abs() < 1e-12 * pb.rate.abs().max(1e-3), "t={t}");
        }
    }
    let rms_a = mean_square(&heights(&road(RoadClass::A, 11), 20_000.0).0).sqrt();
    let rms_b = mean_square(&heights(&road(RoadClass::B, 12), 20_000.0).0).sqrt();
    eprintln!("RMS B / RMS A over 20 km, other seeds: {:.4}", rms_b / rms_a);
    assert!((rms_b / rms_a - 2.0).abs() < 0.08, "{rms_b} / {rms_a}");
}

#[test]
fn a_seed_makes_the_same_road_and_another_seed_another_road() {
    let times: Vec<f64> = (0..100).map(|i| 0.1 * i as f64).collect();
    let run = |road: &Iso8608Road| times.iter().map(|&t| road.at(t)).collect::<Vec<_>>();
    assert_eq!(run(&road(RoadClass::D, 42)), run(&road(RoadClass::D, 42)));
    let (first, other) = (run(&road(RoadClass::D, 42)), run(&road(RoadClass::D, 43)));
    assert!(first.iter().zip(&other).all(|(a, b)| a.left.height != b.left.height && a.right.height != b.right.height));
    // The left track does not depend on the coherence, which only mixes the right.
    let coherent = with(|s| s.coherence = 0.8).unwrap();
    let independent = with(|s| s.coherence = 0.0).unwrap();
    assert_eq!(coherent.at(3.3).left, independent.at(3.3).left);
}

/// The fast sampler is the direct evaluation, over more than one exact restart.
#[test]
fn samples_are_the_road_at_each_time() {
    let road = road(RoadClass::E, 9);
    let (t0, dt) = (-1.5, 0.013);
    let samples = road.samples(t0, dt, 700);
    let scale = road.expected_variance().sqrt();
    for (index, sample) in samples.iter().enumerate() {
        let exact = road.at(t0 + index as f64 * dt);
        for (got, expected, unit) in [
            (sample.left.height, exact.left.height, scale),
            (sample.right.height, exact.right.height, scale),
            (sample.left.rate, exact.left.rate, scale * 20.0 * 2.0 * PI * 2.83),
            (sample.right.acceleration, exact.right.acceleration, scale * (20.0 * 2.0 * PI * 2.83f64).powi(2)),
        ] {
            assert!((got - expected).abs() < 1e-11 * unit, "sample {index}: {got} vs {expected}");
        }
    }
}

#[test]
fn rates_and_accelerations_are_central_differences() {
    for spacing in [Spacing::Logarithmic, Spacing::Linear] {
        let road = with(|s| {
            s.spacing = spacing;
            s.coherence = 0.5;
        })
        .unwrap();
        let delta = 1e-5;
        let samples: Vec<RoadSample> = (0..2000).map(|i| road.at(0.005 * i as f64)).collect();
        let peak = |of: fn(&RoadSample) -> [f64; 2]| samples.iter().flat_map(of).fold(0.0, |m: f64, v| m.max(v.abs()));
        let rate_scale = peak(|s| [s.left.rate, s.right.rate]);
        let acceleration_scale = peak(|s| [s.left.acceleration, s.right.acceleration]);
        // The central differences' own error is (k V δ)²/6 ≈ 1.9e-5 of the shortest wave's part.
        for i in 0..200 {
            let t = 0.05 * i as f64;
            let (before, now, after) = (road.at(t - delta), road.at(t), road.at(t + delta));
            for (wheel, b, n, a) in
                [("left", before.left, now.left, after.left), ("right", before.right, now.right, after.right)]
            {
                let rate = (a.height - b.height) / (2.0 * delta);
                let acceleration = (a.rate - b.rate) / (2.0 * delta);
                assert!((rate - n.rate).abs() < 1e-5 * rate_scale, "{spacing:?} {wheel} t={t}: {rate} vs {}", n.rate);
                assert!(
                    (acceleration - n.acceleration).abs() < 1e-4 * acceleration_scale,
                    "{spacing:?} {wheel} t={t}: {acceleration} vs {}",
                    n.acceleration
                );
            }
        }
    }
}

/// ρ = 1: the same track twice. ρ = 0 and ρ = 0.5: the correlation over a 20 km run is ρ plus a
/// realisation's scatter of about 1/sqrt(2 · 180) ≈ 0.05 (the longest waves, which carry most of
/// the height, are about 180 harmonics' worth), so within 0.15.
#[test]
fn the_coherence_sets_how_much_the_tracks_agree() {
    let identical = with(|s| s.coherence = 1.0).unwrap();
    for t in [0.0, 1.0, 77.7] {
        assert_eq!(identical.at(t).left, identical.at(t).right);
    }
    for rho in [0.0, 0.5] {
        let road = with(|s| s.coherence = rho).unwrap();
        let (left, right) = heights(&road, 20_000.0);
        let measured = correlation(&left, &right);
        eprintln!("rho = {rho}: sample correlation {measured:.4}");
        assert!((measured - rho).abs() < 0.15, "rho = {rho}: {measured}");
    }
}

#[test]
fn bad_settings_are_refused_with_a_clear_message() {
    let class = RoadClass::parse("Z").unwrap_err();
    assert_eq!(class.to_string(), "\"Z\" is not an ISO 8608 road class; the classes are A, B, C, D, E, F, G, H");
    assert!(RoadClass::parse("AB").is_err() && RoadClass::parse("").is_err());
    let band = "it must be finite with 0 < lowest < highest frequency";
    type Change = fn(&mut Iso8608Settings);
    let cases: [(Change, String); 11] = [
        (|s| s.speed = 0.0, "V = 0 is refused: a speed must be a finite number > 0 and at most 1000 m/s".into()),
        (|s| s.speed = -8.0, "V = -8 is refused: a speed must be a finite number > 0 and at most 1000 m/s".into()),
        (|s| s.speed = f64::NAN, "V = NaN is refused: a speed must be a finite number > 0 and at most 1000 m/s".into()),
        (
            |s| s.speed = f64::INFINITY,
            "V = inf is refused: a speed must be a finite number > 0 and at most 1000 m/s".into(),
        ),
        (|s| s.speed = 1e300, "V = 1e300 is refused: a speed must be a finite number > 0 and at most 1000 m/s".into()),
        (|s| s.coherence = 1.5, "rho = 1.5 is refused: a coherence must be a number in [0, 1]".into()),
        (|s| s.coherence = -0.1, "rho = -0.1 is refused: a coherence must be a number in [0, 1]".into()),
        (|s| s.band = (0.0, 2.83), format!("the band [0, 2.83] cycles/m is refused: {band}")),
        (|s| s.band = (1.0, 0.5), format!("the band [1, 0.5] cycles/m is refused: {band}")),
        (|s| s.band = (0.011, f64::INFINITY), format!("the band [0.011, inf] cycles/m is refused: {band}")),
        (|s| s.components = 0, "N = 0 is refused: a road needs at least one harmonic".into()),
    ];
    for (change, message) in cases {
        assert_eq!(with(change).unwrap_err().to_string(), message);
    }
    assert!(with(|s| s.coherence = f64::NAN).is_err());
    assert!(with(|s| s.band = (0.5, 0.5)).is_err());
    assert!(with(|s| s.components = 1).is_ok());
}
