//! NMEA 0183 from ship sensors: heading, own-ship velocity, rate of turn and attitude.
//!
//! HDT, VTG and RMC go through the `nmea` crate; GGA, GLL, THS, HDG, ROT and the attitude sentences
//! (`$PFEC,GPatt` Furuno, `$PSXN,23` Kongsberg Seatex, `$--HRM` IEC 61162-1 heel/roll) through
//! the small parsers below. Every sentence's checksum is verified; a sentence failing it, or
//! malformed, is refused and counted, never half-read.
//!
//! Vendors disagree on attitude signs. This project's: roll positive = starboard down, pitch
//! positive = bow up. Per source, the factor each reading is multiplied by:
//!
//! | sentence | roll field, its sign | pitch field, its sign | factors (roll, pitch) |
//! |---|---|---|---|
//! | `$PFEC,GPatt,yaw,pitch,roll` | + = starboard down | + = bow up | (+1, +1) |
//! | `$PSXN,23,roll,pitch,heading,heave` | + = port up (= starboard down) | + = bow up | (+1, +1) |
//! | `$--HRM,heel,…` | heel, − = to port (so + = starboard down) | none | (+1, —) |
//!
//! `AttitudeSigns` overrides the table for a sensor installed or configured otherwise.

use crate::event::Event;
use crate::motion::Attitude;

/// One reading from a sentence.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reading {
    /// A heading.
    Heading {
        /// Degrees.
        degrees: f64,
        /// False for a magnetic heading.
        true_north: bool,
    },
    /// Own ship's velocity over ground.
    Velocity {
        /// Speed, knots.
        speed_kn: f64,
        /// Course, degrees true.
        course_deg: f64,
    },
    /// A rate of turn.
    RateOfTurn {
        /// Degrees per minute, positive = to starboard.
        deg_per_min: f64,
    },
    /// Own ship's velocity over ground and position together (RMC with a valid fix).
    Fix {
        /// Speed, knots.
        speed_kn: f64,
        /// Course, degrees true.
        course_deg: f64,
        /// Latitude, degrees north.
        lat_deg: f64,
        /// Longitude, degrees east.
        lon_deg: f64,
        /// Magnetic variation, degrees east, when the sentence gives it.
        variation_deg: Option<f64>,
    },
    /// Own ship's position fix.
    Position {
        /// Latitude, degrees north.
        lat_deg: f64,
        /// Longitude, degrees east.
        lon_deg: f64,
    },
    /// Attitude in this project's signs.
    Attitude {
        /// Roll, degrees, + starboard down.
        roll_deg: f64,
        /// Pitch, degrees, + bow up; None where the sentence has none.
        pitch_deg: Option<f64>,
    },
}

/// Why a sentence was refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Refused {
    /// The checksum does not match.
    Checksum,
    /// A field is missing or out of range (which one is said).
    Malformed(String),
    /// A sentence this reader does not use (counted, not an error).
    Unused,
}

/// Sign factors for one attitude source (see the module table).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeSigns {
    /// Factor on the sensor's roll (1 or -1).
    pub roll: f64,
    /// Factor on the sensor's pitch (1 or -1).
    pub pitch: f64,
}

impl Default for AttitudeSigns {
    fn default() -> Self {
        AttitudeSigns { roll: 1.0, pitch: 1.0 }
    }
}

/// Verifies `$...*HH` and returns the text between `$` and `*`.
fn checked(line: &str) -> Result<&str, Refused> {
    let line = line.trim();
    let body = line.strip_prefix('$').ok_or_else(|| Refused::Malformed("no leading $".into()))?;
    let (data, sum) = body.rsplit_once('*').ok_or(Refused::Checksum)?;
    let want = u8::from_str_radix(sum.get(..2).ok_or(Refused::Checksum)?, 16).map_err(|_| Refused::Checksum)?;
    if data.bytes().fold(0u8, |a, b| a ^ b) != want {
        return Err(Refused::Checksum);
    }
    Ok(data)
}

fn number(fields: &[&str], k: usize, what: &str) -> Result<f64, Refused> {
    fields
        .get(k)
        .filter(|f| !f.is_empty())
        .ok_or_else(|| Refused::Malformed(format!("{what} missing")))?
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| Refused::Malformed(format!("{what} not a number")))
}

/// The position in fields `at..at + 4` (ddmm.mm, N/S, dddmm.mm, E/W: any number of
/// whole-degree digits), refused when missing or out of range.
fn position(fields: &[&str], at: usize) -> Result<Reading, Refused> {
    let angle = |value: usize, hemisphere: usize, negative: &str| -> Option<f64> {
        let v: f64 = fields.get(value)?.parse().ok().filter(|v: &f64| v.is_finite() && *v >= 0.0)?;
        let degrees = (v / 100.0).floor() + (v % 100.0) / 60.0;
        match *fields.get(hemisphere)? {
            h if h == negative => Some(-degrees),
            "N" | "E" => Some(degrees),
            _ => None,
        }
    };
    match (angle(at, at + 1, "S"), angle(at + 2, at + 3, "W")) {
        (Some(lat_deg), Some(lon_deg)) if lat_deg.abs() <= 90.0 && lon_deg.abs() <= 180.0 => {
            Ok(Reading::Position { lat_deg, lon_deg })
        }
        _ => Err(Refused::Malformed("position empty or out of range".into())),
    }
}

/// Parses one sentence. `signs` gives the attitude factors for the sentence's source.
pub fn parse_line(line: &str, signs: &AttitudeSigns) -> Result<Reading, Refused> {
    let data = checked(line)?;
    let fields: Vec<&str> = data.split(',').collect();
    let kind = fields[0];
    let formatter = kind.get(2..).unwrap_or("");
    match (kind, formatter) {
        // Position ourselves: ships' receivers send GLL without a time and with the longitude's
        // degrees unpadded ("516.0606,E"), which the crate refuses.
        (_, "GLL") if fields.get(6) == Some(&"A") => position(&fields, 1),
        (_, "GGA") if fields.get(6).is_some_and(|q| !q.is_empty() && *q != "0") => position(&fields, 2),
        (_, "GLL" | "GGA") => Err(Refused::Malformed("position marked not valid".into())),
        (_, "HDT" | "VTG" | "RMC") => {
            let parsed = nmea::parse_str(line.trim()).map_err(|e| Refused::Malformed(format!("{e:?}")))?;
            match parsed {
                nmea::ParseResult::HDT(h) => Ok(Reading::Heading {
                    degrees: h.heading.ok_or(Refused::Malformed("HDT heading empty".into()))? as f64,
                    true_north: true,
                }),
                nmea::ParseResult::VTG(v) => Ok(Reading::Velocity {
                    speed_kn: v.speed_over_ground.ok_or(Refused::Malformed("VTG speed empty".into()))? as f64,
                    course_deg: v.true_course.ok_or(Refused::Malformed("VTG course empty".into()))? as f64,
                }),
                nmea::ParseResult::RMC(r) => {
                    let speed_kn = r.speed_over_ground.ok_or(Refused::Malformed("RMC speed empty".into()))? as f64;
                    let course_deg = r.true_course.ok_or(Refused::Malformed("RMC course empty".into()))? as f64;
                    let fixed = r.status_of_fix != nmea::sentences::rmc::RmcStatusOfFix::Invalid;
                    Ok(match (r.lat, r.lon) {
                        (Some(lat_deg), Some(lon_deg)) if fixed && lat_deg.abs() <= 90.0 && lon_deg.abs() <= 180.0 => {
                            let variation_deg = r.magnetic_variation.map(f64::from).filter(|v| v.abs() <= 180.0);
                            Reading::Fix { speed_kn, course_deg, lat_deg, lon_deg, variation_deg }
                        }
                        _ => Reading::Velocity { speed_kn, course_deg },
                    })
                }
                _ => Err(Refused::Unused),
            }
        }
        (_, "THS") => {
            // Mode V = not valid.
            if fields.get(2) == Some(&"V") {
                return Err(Refused::Malformed("THS marked not valid".into()));
            }
            Ok(Reading::Heading { degrees: number(&fields, 1, "THS heading")?, true_north: true })
        }
        (_, "HDG") => {
            // Magnetic sensor heading + deviation + variation (E positive) = true heading.
            let heading = number(&fields, 1, "HDG heading")?;
            let signed = |k: usize| -> f64 {
                let v = number(&fields, k, "").unwrap_or(0.0);
                if fields.get(k + 1) == Some(&"W") { -v } else { v }
            };
            let deviation = signed(2);
            let variation = fields.get(4).filter(|f| !f.is_empty()).map(|_| signed(4));
            match variation {
                Some(var) => {
                    Ok(Reading::Heading { degrees: (heading + deviation + var).rem_euclid(360.0), true_north: true })
                }
                None => Ok(Reading::Heading { degrees: (heading + deviation).rem_euclid(360.0), true_north: false }),
            }
        }
        (_, "ROT") => {
            if fields.get(2) != Some(&"A") {
                return Err(Refused::Malformed("ROT not marked valid".into()));
            }
            Ok(Reading::RateOfTurn { deg_per_min: number(&fields, 1, "ROT rate")? })
        }
        (_, "HRM") => Ok(Reading::Attitude { roll_deg: signs.roll * number(&fields, 1, "HRM heel")?, pitch_deg: None }),
        ("PFEC", _) if fields.get(1) == Some(&"GPatt") => Ok(Reading::Attitude {
            roll_deg: signs.roll * number(&fields, 4, "GPatt roll")?,
            pitch_deg: Some(signs.pitch * number(&fields, 3, "GPatt pitch")?),
        }),
        ("PSXN", _) if fields.get(1) == Some(&"23") => Ok(Reading::Attitude {
            roll_deg: signs.roll * number(&fields, 2, "PSXN roll")?,
            pitch_deg: Some(signs.pitch * number(&fields, 3, "PSXN pitch")?),
        }),
        _ => Err(Refused::Unused),
    }
}

/// Counts over a stream of sentences.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NmeaStats {
    /// Sentences read.
    pub read: u64,
    /// Sentences refused for their checksum.
    pub bad_checksum: u64,
    /// Sentences refused as malformed.
    pub malformed: u64,
    /// Sentences of kinds not used.
    pub unused: u64,
    /// Log lines with no time of their own and no RMC before them.
    pub untimed: u64,
}

impl NmeaStats {
    /// Adds another stream's counts.
    pub fn add(&mut self, o: &NmeaStats) {
        self.read += o.read;
        self.bad_checksum += o.bad_checksum;
        self.malformed += o.malformed;
        self.unused += o.unused;
        self.untimed += o.untimed;
    }

    fn refuse(&mut self, why: &Refused) {
        match why {
            Refused::Checksum => self.bad_checksum += 1,
            Refused::Malformed(_) => self.malformed += 1,
            Refused::Unused => self.unused += 1,
        }
    }

    /// What was read and skipped, on one line.
    pub fn summary(&self) -> String {
        format!(
            "{} NMEA sentences read; skipped: {} bad checksum, {} malformed, {} untimed ({} of kinds not used)",
            self.read, self.bad_checksum, self.malformed, self.untimed, self.unused
        )
    }
}

/// Every reading in a block of NMEA text (lines starting with '$'), and what was refused.
pub fn readings(text: &str, signs: &AttitudeSigns) -> (Vec<Reading>, NmeaStats) {
    let mut out = Vec::new();
    let mut stats = NmeaStats::default();
    for line in text.lines().map(str::trim).filter(|l| l.starts_with('$')) {
        match parse_line(line, signs) {
            Ok(r) => {
                stats.read += 1;
                out.push(r);
            }
            Err(refused) => stats.refuse(&refused),
        }
    }
    (out, stats)
}

/// What a reading received at `t_s` says to the pipeline: a true or magnetic heading, own
/// ship's velocity (m/s), or attitude (a sentence without pitch, HRM, gives pitch 0). Rates of
/// turn are not used for drawing or compensation.
pub fn event(reading: Reading, t_s: f64) -> Option<Event> {
    match reading {
        Reading::Heading { degrees, true_north: true } => Some(Event::Heading { t_s, degrees }),
        Reading::Velocity { speed_kn, course_deg } => {
            Some(Event::Velocity { t_s, speed_mps: speed_kn * 1852.0 / 3600.0, course_deg })
        }
        Reading::Attitude { roll_deg, pitch_deg } => {
            Some(Event::Attitude(Attitude { t_s, roll_deg, pitch_deg: pitch_deg.unwrap_or(0.0) }))
        }
        Reading::Position { lat_deg, lon_deg } => Some(Event::Position { t_s, lat_deg, lon_deg }),
        Reading::Fix { speed_kn, course_deg, .. } => event(Reading::Velocity { speed_kn, course_deg }, t_s),
        Reading::Heading { degrees, true_north: false } => Some(Event::MagneticHeading { t_s, degrees }),
        Reading::RateOfTurn { .. } => None,
    }
}

/// The events of NMEA text received at `t_s` (one UDP datagram may hold several sentences).
pub fn datagram_events(text: &str, t_s: f64, signs: &AttitudeSigns, stats: &mut NmeaStats, out: &mut Vec<Event>) {
    let (read, s) = readings(text, signs);
    stats.add(&s);
    out.extend(read.into_iter().flat_map(|r| events(r, t_s)));
}

/// What a reading says as events: `event`'s one, and an RMC's position and magnetic
/// variation after its velocity.
pub fn events(reading: Reading, t_s: f64) -> impl Iterator<Item = Event> {
    let (position, variation) = match reading {
        Reading::Fix { lat_deg, lon_deg, variation_deg, .. } => (
            Some(Event::Position { t_s, lat_deg, lon_deg }),
            variation_deg.map(|degrees| Event::Variation { t_s, degrees }),
        ),
        _ => (None, None),
    };
    event(reading, t_s).into_iter().chain(position).chain(variation)
}

/// The events of an NMEA log file (see `LogParser`).
pub fn log_events(text: &str, signs: &AttitudeSigns) -> (Vec<Event>, NmeaStats) {
    let mut parser = LogParser::new(*signs);
    let mut out = Vec::new();
    for line in text.lines() {
        parser.line(line, &mut out);
    }
    (out, parser.stats)
}

/// An NMEA log read a line at a time. A line may begin with its receive time in Unix
/// seconds (`1707312345.250 $HEHDT,…`); a line without one takes the UTC date and time of
/// the last RMC before it. Sentences before any time is known are counted in `untimed` and
/// skipped.
pub struct LogParser {
    /// What the lines so far held and what was skipped.
    pub stats: NmeaStats,
    signs: AttitudeSigns,
    clock: Option<f64>,
}

impl LogParser {
    /// A parser reading attitude with these sign factors.
    pub fn new(signs: AttitudeSigns) -> Self {
        LogParser { stats: NmeaStats::default(), signs, clock: None }
    }

    /// One line of the log; its events go to `out`.
    pub fn line(&mut self, line: &str, out: &mut Vec<Event>) {
        let line = line.trim();
        if line.is_empty() {
            return;
        }
        let (stamp, sentence) = match line.split_once(char::is_whitespace) {
            Some((t, rest)) if !t.starts_with('$') => (t.parse::<f64>().ok().filter(|t| t.is_finite()), rest.trim()),
            _ => (None, line),
        };
        if !sentence.starts_with('$') {
            self.stats.malformed += 1;
            return;
        }
        if stamp.is_none()
            && checked(sentence).is_ok()
            && let Some(t) = rmc_time(sentence)
        {
            self.clock = Some(t);
        }
        let Some(t_s) = stamp.or(self.clock) else {
            self.stats.untimed += 1;
            return;
        };
        datagram_events(sentence, t_s, &self.signs, &mut self.stats, out);
    }
}

/// Unix seconds of an RMC sentence's UTC time (field 1, hhmmss.ss) and date (field 9, ddmmyy).
fn rmc_time(sentence: &str) -> Option<f64> {
    let fields: Vec<&str> = sentence.split(['*', ',']).collect();
    if fields.first()?.get(3..)? != "RMC" {
        return None;
    }
    let (time, date) = (fields.get(1)?, fields.get(9)?);
    let num = |s: &str, a: usize, b: usize| s.get(a..b)?.parse::<i64>().ok();
    let (h, m) = (num(time, 0, 2)?, num(time, 2, 4)?);
    let s: f64 = time.get(4..)?.parse().ok()?;
    let (day, month, year) = (num(date, 0, 2)?, num(date, 2, 4)?, 2000 + num(date, 4, 6)?);
    if !(1..=12).contains(&month) || !(1..=31).contains(&day) || h > 23 || m > 59 || !(0.0..61.0).contains(&s) {
        return None;
    }
    // Days from 1970-01-01 to the civil date (proleptic Gregorian).
    let (y, mo) = if month <= 2 { (year - 1, month + 9) } else { (year, month - 3) };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let doy = (153 * mo + 2) / 5 + day - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    let days = era * 146_097 + doe - 719_468;
    Some(days as f64 * 86_400.0 + (h * 3600 + m * 60) as f64 + s)
}

/// A sentence with its checksum and line end: `body` is the text between `$` and `*`.
pub fn sentence(body: &str) -> String {
    crate::nmea_text::sentence(body)
}

/// A GLL sentence's body for a fix at `t_s` (its time of day as hhmmss.ss).
fn gll(t_s: f64, lat: f64, lon: f64) -> String {
    use crate::nmea_text::{degrees_minutes, time_of_day};
    let ((la, ns), (lo, ew)) = (degrees_minutes(lat, 2, 'N', 'S'), degrees_minutes(lon, 3, 'E', 'W'));
    format!("GPGLL,{la},{ns},{lo},{ew},{},A,A", time_of_day(t_s))
}

/// The sentences that carry an event (HDT, HDG, VTG, GLL, Furuno attitude), for writing
/// captures. A variation alone has no sentence of its own (RMC needs a fix): it is not carried.
pub fn event_sentence(e: &Event) -> Option<String> {
    match e {
        Event::Heading { degrees, .. } => Some(sentence(&format!("HEHDT,{degrees:.2},T"))),
        // HDG without deviation or variation: read back as a magnetic heading.
        Event::MagneticHeading { degrees, .. } => Some(sentence(&format!("HCHDG,{degrees:.2},,,,"))),
        Event::Velocity { speed_mps, course_deg, .. } => {
            let kn = speed_mps * 3600.0 / 1852.0;
            Some(sentence(&format!("GPVTG,{course_deg:.2},T,,M,{kn:.3},N,{:.3},K,A", kn * 1.852)))
        }
        Event::Attitude(a) => Some(sentence(&format!("PFEC,GPatt,,{:.3},{:.3}", a.pitch_deg, a.roll_deg))),
        Event::Position { t_s, lat_deg, lon_deg } => Some(sentence(&gll(*t_s, *lat_deg, *lon_deg))),
        Event::Sweep(_) | Event::Radar(_) | Event::Variation { .. } => None,
    }
}
