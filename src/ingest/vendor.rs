//! What each vendor's decoder (`garmin`, `raymarine`, `furuno`) read and skipped, in one shape,
//! so the input summary and the engine's callers read every brand the same way (Navico keeps
//! its own fields in `IngestStats`: its magnetic headings and model enum came first); and the
//! little-endian reads and Doppler-code marking their formats share.

/// One vendor decoder's counts, and the model its radar named.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct VendorStats {
    /// Spokes decoded into sweeps.
    pub spokes: u64,
    /// Spokes or frames refused as damaged (a wrong length, a field out of its range, a run
    /// that overflows its spoke): each costs itself only.
    pub bad: u64,
    /// Reports, beacons and status messages read (range tables, transmit state, the model).
    pub reports: u64,
    /// Spokes waiting on something the radar had not yet said (a Raymarine spoke before its
    /// range table), skipped.
    pub unready: u64,
    /// The model, as its reports or its spokes' framing name it.
    pub model: Option<&'static str>,
    /// The data group and port a beacon named (a Raymarine's: where to listen live).
    pub announced: Option<std::net::SocketAddrV4>,
}

impl VendorStats {
    /// One line for the input summary, None when this vendor sent nothing.
    pub fn summary(&self, vendor: &str) -> Option<String> {
        if self.spokes + self.bad + self.reports + self.unready == 0 {
            return None;
        }
        let model = self.model.map_or_else(|| ", model not reported".to_string(), |m| format!(", from a {m}"));
        let unready = if self.unready > 0 {
            format!(", {} before the radar's range was known skipped", self.unready)
        } else {
            String::new()
        };
        let announced = self.announced.map_or_else(String::new, |a| format!(" (its beacon names {a})"));
        Some(format!(
            "{vendor}: {} spokes, {} bad skipped{unready}, {} reports{model}{announced}",
            self.spokes, self.bad, self.reports
        ))
    }
}

/// A little-endian u16 at `k` (the caller has checked the length).
pub(crate) fn le16(b: &[u8], k: usize) -> u16 {
    u16::from_le_bytes([b[k], b[k + 1]])
}

/// A little-endian u32 at `k` (the caller has checked the length).
pub(crate) fn le32(b: &[u8], k: usize) -> u32 {
    u32::from_le_bytes([b[k], b[k + 1], b[k + 2], b[k + 3]])
}

/// A spoke's Doppler-coded samples as marks, `code` saying which way a level means (None: an
/// echo). The samples stay in the video at their level, as a Navico HALO's do.
pub(crate) fn doppler_marks(
    amplitude: &[u8],
    code: impl Fn(u8) -> Option<crate::sweep::Motion>,
) -> Vec<crate::sweep::DopplerMark> {
    let mark = |(k, &a): (usize, &u8)| code(a).map(|motion| crate::sweep::DopplerMark { sample: k as u16, motion });
    amplitude.iter().enumerate().filter_map(mark).collect()
}
