//! The attitude-validity rule, transition by transition.

use radar_ppi::doppler::validity::{Compensation, CompensationState, ValidityConfig, assess, rocking_period};
use radar_ppi::motion::{Attitude, AttitudeSeries};

fn series(rate_hz: f64, seconds: f64, roll: impl Fn(f64) -> f64) -> AttitudeSeries {
    let mut s = AttitudeSeries::new();
    let mut t = 0.0;
    while t <= seconds {
        s.push(Attitude { t_s: t, roll_deg: roll(t), pitch_deg: 1.0 }).unwrap();
        t += 1.0 / rate_hz;
    }
    s
}

#[test]
fn rocking_period_is_measured_from_zero_crossings() {
    let s = series(2.0, 60.0, |t| 8.0 * (std::f64::consts::TAU * t / 7.3).sin());
    let times: Vec<f64> = s.samples().iter().map(|a| a.t_s).collect();
    let roll: Vec<f64> = s.samples().iter().map(|a| a.roll_deg).collect();
    let p = rocking_period(&times, &roll).unwrap();
    assert!((p - 7.3).abs() < 0.1, "{p}");
}

#[test]
fn each_reason_for_invalid_attitude() {
    let c = ValidityConfig::default();
    let good = series(2.0, 60.0, |t| 8.0 * (std::f64::consts::TAU * t / 6.0).sin());
    assert_eq!(assess(&good, 60.0, &c), Ok(()));
    assert!(assess(&good, 63.0, &c).unwrap_err().contains("stale"));
    assert!(assess(&AttitudeSeries::new(), 1.0, &c).unwrap_err().contains("no attitude"));
    let steep = series(2.0, 60.0, |t| 40.0 * (std::f64::consts::TAU * t / 6.0).sin());
    assert!(assess(&steep, 60.0, &c).unwrap_err().contains("roll"));
    let slow = series(2.0, 60.0, |t| 8.0 * (std::f64::consts::TAU * t / 45.0).sin());
    assert!(assess(&slow, 60.0, &c).unwrap_err().contains("period"));
    let calm = series(2.0, 60.0, |_| 0.1);
    assert_eq!(assess(&calm, 60.0, &c), Ok(()), "no rocking: nothing to doubt");
}

#[test]
fn suspended_cancelled_resumed_and_improper() {
    let c = ValidityConfig::default();
    let mut s = CompensationState::default();
    assert_eq!(s.update(true, 1.0, 0.5, 5, &c), Compensation::Applied);
    assert_eq!(s.update(false, 1.0, 0.5, 5, &c), Compensation::Suspended);
    assert_eq!(s.update(false, 1.0, 0.5, 5, &c), Compensation::Suspended);
    assert_eq!(s.update(false, 1.0, 0.5, 5, &c), Compensation::Cancelled, "third invalid scan running");
    assert_eq!(s.update(true, 1.0, 0.5, 5, &c), Compensation::Cancelled, "one valid scan is not enough");
    assert_eq!(s.update(true, 1.0, 0.5, 5, &c), Compensation::Applied, "resumed after two");
    assert_eq!(s.update(true, 1.0, 2.0, 5, &c), Compensation::Improper, "compensation made targets less steady");
    assert_eq!(s.update(true, 1.0, 2.0, 1, &c), Compensation::Improper, "too few targets to change the verdict");
    assert_eq!(s.update(true, 1.0, 0.5, 5, &c), Compensation::Applied);
}
