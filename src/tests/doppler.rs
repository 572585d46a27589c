//! The pulse-pair estimator against theory and against real receiver noise, GPU against CPU,
//! and the antenna-motion model against closed forms.

use super::common;

use glam::DVec3;
use radar_ppi::cpu::pulse_pair::pulse_pair;
use radar_ppi::doppler::{PulsePairConfig, estimate, unambiguous_velocity};
use radar_ppi::gpu::pulse_pair::PulsePairGpu;
use radar_ppi::ingest::mat::read_matrix;
use radar_ppi::layout::{Autocorrelation, Dwell, PulsePairParams};
use radar_ppi::motion::{
    Attitude, AttitudeInterpolation, AttitudeReject, AttitudeSeries, along_azimuth, antenna_position, antenna_velocity,
};
use radar_ppi::sim::rng::Rng;
use std::f64::consts::{PI, TAU};

const F0: f64 = 9.41e9;
const PRT: f64 = 1e-3;

/// `trials` dwells of M samples of a tone e^{jωm} plus complex white noise of power 1/SNR,
/// laid out as an I/Q ring of M slots × `trials` cells.
fn tones(trials: u32, m: u32, omega: f64, snr: f64, seed: u64) -> (PulsePairParams, Vec<Dwell>, Vec<[f32; 2]>) {
    let mut rng = Rng::new(seed);
    let sigma = (0.5 / snr).sqrt();
    let mut iq = vec![[0.0f32; 2]; (trials * m) as usize];
    for cell in 0..trials {
        let phase0 = TAU * rng.uniform();
        for k in 0..m {
            let n = rng.complex_normal(sigma);
            let p = phase0 + omega * k as f64;
            iq[(k * trials + cell) as usize] = [(p.cos() + n[0]) as f32, (p.sin() + n[1]) as f32];
        }
    }
    let dwells = (0..trials).map(|cell| Dwell { slot: 0, cell, count: m, lag: 1 }).collect();
    (PulsePairParams { samples: trials, slots: m, dwells: trials, _pad: 0 }, dwells, iq)
}

fn run_cpu(pp: &PulsePairParams, dwells: &[Dwell], iq: &[[f32; 2]]) -> Vec<Autocorrelation> {
    let mut out = vec![Autocorrelation { r0: 0.0, r_re: 0.0, r_im: 0.0, products: 0 }; dwells.len()];
    pulse_pair(pp, dwells, iq, &mut out);
    out
}

#[test]
fn estimator_variance_matches_theory() {
    // Lag 1, L = M − 1 products: var(ω̂) = 1/(SNR·(M−1)²) + 1/(2·SNR²·(M−1)) rad² per PRT²
    // (the linear noise terms telescope to two, the noise×noise term adds L). 6000 trials put
    // the sample variance within about ±4 % (1σ ≈ √(2/6000) = 1.8 %); the test allows ±10 %.
    let omega = 0.7;
    for (snr_db, m) in [(10.0, 16), (20.0, 16), (10.0, 64), (15.0, 32), (30.0, 24)] {
        let snr = 10f64.powf(snr_db / 10.0);
        let (pp, dwells, iq) = tones(6000, m, omega, snr, 42 + m as u64);
        let errors: Vec<f64> = run_cpu(&pp, &dwells, &iq)
            .iter()
            .map(|ac| ((ac.r_im as f64).atan2(ac.r_re as f64) - omega + PI).rem_euclid(TAU) - PI)
            .collect();
        let n = errors.len() as f64;
        let mean = errors.iter().sum::<f64>() / n;
        let var = errors.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (n - 1.0);
        let l = (m - 1) as f64;
        let theory = 1.0 / (snr * l * l) + 1.0 / (2.0 * snr * snr * l);
        assert!((var / theory - 1.0).abs() <= 0.10, "SNR {snr_db} dB, M {m}: var {var:.3e}, theory {theory:.3e}");
        assert!(mean.abs() <= 4.0 * (theory / n).sqrt(), "SNR {snr_db} dB, M {m}: biased by {mean:.2e} rad");
    }
}

/// A noiseless dwell of a scatterer moving at `v` m/s (receding positive).
fn mover(v: f64, m: u32) -> Autocorrelation {
    let lambda = radar_ppi::doppler::C / F0;
    let iq: Vec<[f32; 2]> = (0..m)
        .map(|k| {
            let p = -4.0 * PI * (1000.0 + v * PRT * k as f64) / lambda;
            [p.cos() as f32, p.sin() as f32]
        })
        .collect();
    let pp = PulsePairParams { samples: 1, slots: m, dwells: 1, _pad: 0 };
    run_cpu(&pp, &[Dwell { slot: 0, cell: 0, count: m, lag: 1 }], &iq)[0]
}

#[test]
fn sign_is_receding_positive_and_velocities_fold_at_the_unambiguous_limit() {
    let v_max = unambiguous_velocity(F0, PRT, 1);
    assert!((v_max - radar_ppi::doppler::C / F0 / (4.0 * PRT)).abs() < 1e-12);
    let config = PulsePairConfig::default();
    for v in [3.0, -3.0, 7.5, -0.2] {
        let e = estimate(&mover(v, 16), F0, PRT, &config);
        assert!(e.valid(), "{v}: {:?}", e.invalid);
        assert!((e.v_mps - v).abs() < 1e-3, "{v} m/s estimated as {}", e.v_mps);
    }
    for v in [v_max + 1.0, -v_max - 1.5] {
        let e = estimate(&mover(v, 16), F0, PRT, &config);
        let folded = v - 2.0 * v_max * v.signum();
        assert!((e.v_mps - folded).abs() < 1e-3, "{v} m/s should fold to {folded}, got {}", e.v_mps);
    }
}

#[test]
fn a_dwell_shorter_than_the_lag_is_a_reason_not_a_velocity() {
    let iq = vec![[1.0f32, 0.0]; 4];
    let pp = PulsePairParams { samples: 1, slots: 4, dwells: 2, _pad: 0 };
    let ac = run_cpu(
        &pp,
        &[Dwell { slot: 0, cell: 0, count: 2, lag: 2 }, Dwell { slot: 0, cell: 0, count: 0, lag: 1 }],
        &iq,
    );
    for a in ac {
        let e = estimate(&a, F0, PRT, &PulsePairConfig { lag: 2, ..Default::default() });
        assert_eq!(e.invalid, Some("dwell shorter than lag + 1 sweeps"));
    }
}

#[test]
fn gpu_autocorrelation_equals_cpu() {
    let Some(ctx) = common::gpu() else { return };
    let (samples, slots) = (37u32, 50u32);
    let mut rng = Rng::new(9);
    let iq: Vec<[f32; 2]> =
        (0..samples * slots).map(|_| rng.complex_normal(1.0)).map(|z| [z[0] as f32, z[1] as f32]).collect();
    let mut dwells = Vec::new();
    for k in 0..500u32 {
        // Dwells that wrap round the ring, lags 1-3, and some too short for their lag.
        dwells.push(Dwell { slot: (k * 7) % slots, cell: k % samples, count: 1 + k % 40, lag: 1 + k % 3 });
    }
    let pp = PulsePairParams { samples, slots, dwells: dwells.len() as u32, _pad: 0 };
    let cpu = run_cpu(&pp, &dwells, &iq);
    let mut gpu = PulsePairGpu::new(&ctx, samples, slots, 1024).unwrap();
    gpu.write_sweeps(0, &iq);
    let got = gpu.run(&dwells).unwrap();
    // f32 sums in the same order; only the GPU's fused multiply-adds may round differently.
    for (k, (g, c)) in got.iter().zip(&cpu).enumerate() {
        assert_eq!(g.products, c.products, "dwell {k}");
        let scale = c.r0.max(1e-6);
        for (a, b) in [(g.r0, c.r0), (g.r_re, c.r_re), (g.r_im, c.r_im)] {
            assert!((a - b).abs() <= 1e-5 * scale, "dwell {k}: gpu {g:?} cpu {c:?}");
        }
    }
}

/// The IPIX record: 60 000 sweeps × 28 range bins of receiver noise, as an I/Q ring.
fn ipix() -> (PulsePairParams, Vec<[f32; 2]>) {
    let path = common::repo("../shared/data/ipix/ipix_19980205_185421.mat");
    let sig =
        read_matrix(&path, "sig").unwrap_or_else(|e| panic!("the IPIX record is needed at {}: {e}", path.display()));
    assert_eq!((sig.rows, sig.cols), (60000, 28));
    let mut iq = Vec::with_capacity(sig.rows * sig.cols);
    for sweep in 0..sig.rows {
        for bin in 0..sig.cols {
            let (re, im) = sig.at(sweep, bin);
            iq.push([re as f32, im as f32]);
        }
    }
    (PulsePairParams { samples: 28, slots: 60000, dwells: 0, _pad: 0 }, iq)
}

fn ipix_dwells(m: u32) -> Vec<Dwell> {
    (0..28).flat_map(|cell| (0..60000 / m).map(move |k| Dwell { slot: k * m, cell, count: m, lag: 1 })).collect()
}

#[test]
fn ipix_receiver_noise_is_low_sqi_not_velocities() {
    let (pp, iq) = ipix();
    let config = PulsePairConfig::default();
    // IPIX PRF is 1 kHz at 9.39 GHz.
    for m in [16, 64, 256] {
        let dwells = ipix_dwells(m);
        let ac = run_cpu(&PulsePairParams { dwells: dwells.len() as u32, ..pp }, &dwells, &iq);
        let valid = ac.iter().filter(|a| estimate(a, 9.39e9, 1e-3, &config).valid()).count();
        assert_eq!(valid, 0, "M = {m}: {valid} of {} noise cells reported a velocity", ac.len());
        assert!(ac.len() >= 6000);
    }
    // Positive control: a 10 dB tone at 2 m/s added to the same noise is found.
    let dwells = ipix_dwells(16);
    let noise_power = iq.iter().map(|z| (z[0] * z[0] + z[1] * z[1]) as f64).sum::<f64>() / iq.len() as f64;
    let amplitude = (10.0 * noise_power).sqrt();
    let lambda = radar_ppi::doppler::C / 9.39e9;
    let with_tone: Vec<[f32; 2]> = iq
        .iter()
        .enumerate()
        .map(|(k, z)| {
            let p = -4.0 * PI * 2.0 * 1e-3 * (k / 28) as f64 / lambda;
            [z[0] + (amplitude * p.cos()) as f32, z[1] + (amplitude * p.sin()) as f32]
        })
        .collect();
    let ac = run_cpu(&PulsePairParams { dwells: dwells.len() as u32, ..pp }, &dwells, &with_tone);
    let estimates: Vec<_> = ac.iter().map(|a| estimate(a, 9.39e9, 1e-3, &config)).collect();
    let valid: Vec<_> = estimates.iter().filter(|e| e.valid()).collect();
    assert!(valid.len() as f64 >= 0.95 * estimates.len() as f64, "{} of {} found", valid.len(), estimates.len());
    let mean = valid.iter().map(|e| e.v_mps).sum::<f64>() / valid.len() as f64;
    assert!((mean - 2.0).abs() < 0.05, "mean {mean} m/s");
}

#[test]
fn ipix_on_the_gpu_equals_cpu() {
    let Some(ctx) = common::gpu() else { return };
    let (pp, iq) = ipix();
    let dwells: Vec<Dwell> = ipix_dwells(64);
    let cpu = run_cpu(&PulsePairParams { dwells: dwells.len() as u32, ..pp }, &dwells, &iq);
    let mut gpu = PulsePairGpu::new(&ctx, 28, 60000, dwells.len() as u32).unwrap();
    gpu.write_sweeps(0, &iq);
    let got = gpu.run(&dwells).unwrap();
    for (g, c) in got.iter().zip(&cpu) {
        assert!((g.r0 - c.r0).abs() <= 1e-5 * c.r0 && (g.r_re - c.r_re).abs() <= 1e-5 * c.r0, "{g:?} {c:?}");
        assert!(!estimate(g, 9.39e9, 1e-3, &PulsePairConfig::default()).valid());
    }
}

#[test]
fn pure_roll_moves_the_antenna_athwartships_at_h_phidot_cos_phi() {
    // Roll 10° at 5.5 s on a 6 m mast, sampled at 1 kHz so interpolation error is negligible.
    let (h, amp, period) = (6.0, 10f64.to_radians(), 5.5);
    let roll = |t: f64| amp * (TAU * t / period).sin();
    let roll_rate = |t: f64| amp * TAU / period * (TAU * t / period).cos();
    let mut series = AttitudeSeries::with_interpolation(AttitudeInterpolation::Linear);
    for k in 0..20000 {
        let t = k as f64 * 1e-3;
        series.push(Attitude { t_s: t, roll_deg: roll(t).to_degrees(), pitch_deg: 0.0 }).unwrap();
    }
    let lever = DVec3::new(0.0, 0.0, -h);
    for t in [0.3, 1.1, 2.9, 4.4, 7.0] {
        let v = antenna_velocity(&series, lever, t, 1e-3).unwrap();
        let want = h * roll_rate(t) * roll(t).cos();
        assert!((v.y - want).abs() < 1e-4, "t {t}: vy {} want {want}", v.y);
        assert!(v.x.abs() < 1e-12);
        // Athwartships is azimuth 90° (starboard beam); dead ahead sees none of it.
        assert!((along_azimuth(v, 90.0) - v.y).abs() < 1e-12);
        assert!(along_azimuth(v, 0.0).abs() < 1e-12);
    }
}

#[test]
fn axes_and_signs_follow_the_body_frame() {
    let mast = DVec3::new(0.0, 0.0, -10.0);
    // Starboard down moves a masthead to starboard; bow up moves it aft.
    let r = antenna_position(&Attitude { t_s: 0.0, roll_deg: 5.0, pitch_deg: 0.0 }, mast);
    assert!(r.y > 0.0 && (r.y - 10.0 * 5f64.to_radians().sin()).abs() < 1e-12);
    let r = antenna_position(&Attitude { t_s: 0.0, roll_deg: 0.0, pitch_deg: 5.0 }, mast);
    assert!(r.x < 0.0 && (r.x + 10.0 * 5f64.to_radians().sin()).abs() < 1e-12);
}

#[test]
fn attitude_is_interpolated_and_bad_readings_are_counted_not_kept() {
    let mut s = AttitudeSeries::with_interpolation(AttitudeInterpolation::Linear);
    s.push(Attitude { t_s: 1.0, roll_deg: 2.0, pitch_deg: -1.0 }).unwrap();
    s.push(Attitude { t_s: 1.5, roll_deg: 4.0, pitch_deg: 0.0 }).unwrap();
    assert_eq!(s.push(Attitude { t_s: 1.4, roll_deg: 0.0, pitch_deg: 0.0 }), Err(AttitudeReject::OutOfOrder));
    assert_eq!(s.push(Attitude { t_s: 1.6, roll_deg: f64::NAN, pitch_deg: 0.0 }), Err(AttitudeReject::NotFinite));
    assert_eq!((s.out_of_order, s.not_finite, s.samples().len()), (1, 1, 2));
    let a = s.at(1.125).unwrap();
    assert!((a.roll_deg - 2.5).abs() < 1e-12 && (a.pitch_deg + 0.75).abs() < 1e-12);
    assert!(s.at(0.9).is_none() && s.at(1.6).is_none());
    assert_eq!(s.at(1.5).unwrap().roll_deg, 4.0);
}

#[test]
fn band_limited_interpolation_recovers_the_roll_rate_from_a_2_hz_sensor() {
    // 10° at 5.5 s on a 6 m mast: 1.2 m/s peak athwartships. Linear interpolation holds the
    // velocity constant between readings (up to ±0.34 m/s off); the band-limited kind follows
    // the roll to within 2 % of its peak.
    let (h, amp, period) = (6.0, 10f64.to_radians(), 5.5);
    let roll = |t: f64| amp * (TAU * t / period).sin();
    let truth = |t: f64| h * amp * TAU / period * (TAU * t / period).cos() * roll(t).cos();
    let lever = DVec3::new(0.0, 0.0, -h);
    let mut worst = Vec::new();
    for interpolation in [AttitudeInterpolation::Linear, AttitudeInterpolation::Cubic, AttitudeInterpolation::LowPass] {
        let mut s = AttitudeSeries::with_interpolation(interpolation);
        for k in 0..120 {
            let t = 0.17 + k as f64 * 0.5;
            s.push(Attitude { t_s: t, roll_deg: roll(t).to_degrees(), pitch_deg: 0.0 }).unwrap();
        }
        let err = (0..2000)
            .map(|k| 10.0 + k as f64 * 0.02)
            .map(|t| (antenna_velocity(&s, lever, t, 1e-3).unwrap().y - truth(t)).abs())
            .fold(0.0, f64::max);
        worst.push(err);
    }
    eprintln!("worst error linear {:.3}, cubic {:.3}, low-pass {:.3} m/s", worst[0], worst[1], worst[2]);
    assert!(worst[0] > 0.25, "linear should show its steps: {}", worst[0]);
    assert!(worst[2] < 0.024, "low-pass worst error {} m/s", worst[2]);
    assert!(worst[2] < worst[1] && worst[1] < worst[0]);
}

#[test]
fn damaged_mat_files_are_errors_not_panics() {
    // A property test on the MAT v5 reader: the IPIX record cut anywhere and with bytes flipped.
    let path = common::repo("../shared/data/ipix/ipix_19980205_185421.mat");
    let real = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut rng = radar_ppi::sim::rng::Rng::new(5);
    for k in 0..300 {
        let cut = (rng.uniform() * real.len() as f64) as usize;
        assert!(radar_ppi::ingest::mat::parse(&real[..cut.min(4096 + k * 13)], "sig").is_err());
        let mut m = real[..real.len().min(20_000)].to_vec();
        for _ in 0..1 + k % 8 {
            let i = (rng.uniform() * m.len() as f64) as usize;
            m[i] ^= 1 << (rng.next_u64() % 8);
        }
        let _ = radar_ppi::ingest::mat::parse(&m, "sig");
    }
}
