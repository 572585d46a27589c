//! Which sweeps a display draws. Every sweep carries its source (`SourceId`: the group and
//! port it was sent to); an engine draws one source and counts the others, so range A and
//! range B of a dual-range radar, or two radars, never mix in one picture.
//!
//! Sources are lettered in the order their first sweep arrives: A is the first, B the
//! second. A Navico 4G or HALO sends range A and range B to their own groups, and a capture
//! or a live listener sees both; `--radar 236.6.7.13:6657` names one by its address instead.

use crate::sweep::{Range, SourceId};
use std::net::SocketAddrV4;
use std::str::FromStr;

/// The source a display draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SourceChoice {
    /// The n-th source to appear (0 = A, 1 = B, …).
    Nth(usize),
    /// The source sent to this address (its range B, where one address carries both).
    Address(SocketAddrV4, Range),
}

impl Default for SourceChoice {
    fn default() -> Self {
        SourceChoice::Nth(0)
    }
}

impl FromStr for SourceChoice {
    type Err = String;

    /// `A`, `B` (… up to `H`), `GROUP:PORT`, or `GROUP:PORT/B` (range B where one address
    /// carries both).
    fn from_str(s: &str) -> Result<Self, String> {
        let letter = s.len() == 1 && s.as_bytes()[0].to_ascii_uppercase().is_ascii_uppercase();
        let (address, range) = match s.strip_suffix("/B").or_else(|| s.strip_suffix("/b")) {
            Some(a) => (a, Range::B),
            None => (s, Range::A),
        };
        match s.to_ascii_uppercase().as_bytes() {
            [c @ b'A'..=b'H'] if letter => Ok(SourceChoice::Nth((c - b'A') as usize)),
            _ => address.parse().map(|a| SourceChoice::Address(a, range)).map_err(|_| {
                format!("'{s}': expected A, B (range A or B, in the order they appear), GROUP:PORT or GROUP:PORT/B")
            }),
        }
    }
}

impl std::fmt::Display for SourceChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SourceChoice::Nth(n) => write!(f, "{}", (b'A' + (*n as u8).min(25)) as char),
            SourceChoice::Address(a, r) => write!(f, "{}", SourceId(Some(*a), *r)),
        }
    }
}

/// A source seen, and its sweeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SeenSource {
    /// Where its sweeps were sent.
    pub id: SourceId,
    /// Sweeps seen from it.
    pub sweeps: u64,
    /// Whether it is the source drawn.
    pub drawn: bool,
}

/// The sources seen so far and the one chosen.
#[derive(Clone, Debug, Default)]
pub struct Sources {
    choice: SourceChoice,
    seen: Vec<SeenSource>,
}

/// Sources listed at most; the sweeps of any more are still counted, under the last entry.
const MAX_LISTED: usize = 32;

impl Sources {
    /// No source seen yet; `choice` is the one to draw.
    pub fn new(choice: SourceChoice) -> Self {
        Sources { choice, seen: Vec::new() }
    }

    /// Counts a sweep from `id`; true when it is the chosen source's.
    pub fn admit(&mut self, id: SourceId) -> bool {
        let k = match self.seen.iter().position(|s| s.id == id) {
            Some(k) => k,
            None if self.seen.len() < MAX_LISTED => {
                let n = self.seen.len();
                let drawn = match self.choice {
                    SourceChoice::Nth(k) => k == n,
                    SourceChoice::Address(a, r) => id == SourceId(Some(a), r),
                };
                self.seen.push(SeenSource { id, sweeps: 0, drawn });
                n
            }
            None => MAX_LISTED - 1,
        };
        let s = &mut self.seen[k];
        s.sweeps += 1;
        s.drawn && s.id == id
    }

    /// Every source seen, in the order they appeared.
    pub fn seen(&self) -> &[SeenSource] {
        &self.seen
    }

    /// Sweeps of sources not drawn.
    pub fn not_drawn(&self) -> u64 {
        self.seen.iter().filter(|s| !s.drawn).map(|s| s.sweeps).sum()
    }

    /// One line: each source with its letter and sweeps, and which is drawn. Empty when there
    /// was only the one stream.
    pub fn summary(&self) -> String {
        if self.seen.len() <= 1 && self.seen.iter().all(|s| s.drawn) {
            return String::new();
        }
        let list: Vec<String> = self
            .seen
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let letter = SourceChoice::Nth(k);
                let mark = if s.drawn { ", drawn" } else { "" };
                format!("{letter} {} ({} sweeps{mark})", s.id, s.sweeps)
            })
            .collect();
        let none = if self.seen.iter().any(|s| s.drawn) {
            String::new()
        } else {
            format!("; none is source {} (choose with --radar)", self.choice)
        };
        format!("sources: {}{none}", list.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn id(port: u16) -> SourceId {
        SourceId::at(SocketAddrV4::new([236, 6, 7, 8].into(), port))
    }

    #[test]
    fn the_chosen_source_is_drawn_and_the_others_counted() {
        let mut s = Sources::new("B".parse().unwrap());
        let admitted: Vec<bool> = [1, 2, 1, 2, 2].iter().map(|&p| s.admit(id(p))).collect();
        assert_eq!(admitted, [false, true, false, true, true]);
        assert_eq!(s.not_drawn(), 2);
        assert!(s.summary().contains("B 236.6.7.8:2 (3 sweeps, drawn)"), "{}", s.summary());
        let mut by_address = Sources::new("236.6.7.8:1".parse().unwrap());
        assert!(!by_address.admit(id(2)) && by_address.admit(id(1)));
        // One address carrying both ranges (a Garmin xHD, a Furuno): `/B` picks range B.
        let mut range_b = Sources::new("236.6.7.8:1/B".parse().unwrap());
        assert!(!range_b.admit(id(1)) && range_b.admit(id(1).range_b()));
        assert!(range_b.summary().contains("B 236.6.7.8:1/B (1 sweeps, drawn)"), "{}", range_b.summary());
        assert!("Q".parse::<SourceChoice>().is_err() && "1.2.3".parse::<SourceChoice>().is_err());
    }
}
