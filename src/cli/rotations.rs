//! Which rotations of a file `render` draws. A first pass pushes the file through an engine
//! with no display (the engine's rotation tracker is the only bow-pass detector; see
//! `engine::rotation`) and keeps, of its passes of the bow, only the runs of consecutive
//! complete rotations it needs — memory is N passes, whatever the file's length. The chosen
//! span is then drawn from its first sweep.
//!
//! By default the last N complete rotations in a row are drawn (a capture's first turn is
//! often partial or lost packets while later ones are whole); with a start time, the first N
//! from there. A file with fewer complete rotations draws its last N whole ones and says so.

use crate::engine::{BowPass, Engine, EngineConfig};
use crate::ingest::input::{Input, Poll};
use std::collections::VecDeque;
use std::time::Duration;

/// One whole rotation: from the sweep that began it to the pass that ended it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Rotation {
    /// Its number among the file's whole rotations, from 1.
    number: u64,
    start_s: f64,
    end_s: f64,
    complete: bool,
}

/// The rotations chosen.
#[derive(Clone, Debug, PartialEq)]
pub struct Choice {
    /// Time of the first sweep to draw; None when the file holds no whole rotation (after
    /// the start time, if one was given).
    pub start_s: Option<f64>,
    /// Time of the pass of the bow that ends the last rotation to draw.
    pub end_s: Option<f64>,
    /// Rotations asked for.
    pub asked: u32,
    /// The start time asked for, seconds into the file.
    pub start_after_s: Option<f64>,
    /// Numbers (from 1) of the first and last rotation drawn.
    pub first: u64,
    /// See `first`.
    pub last: u64,
    /// Whether `asked` complete rotations in a row were found.
    pub found: bool,
    /// How many of those drawn lost sweeps.
    pub incomplete: u64,
    /// Whether the whole file was read (not when a start time's rotations were found first).
    pub read_to_end: bool,
    /// Whole and complete rotations in the part of the file surveyed.
    pub whole_rotations: u64,
    /// See `whole_rotations`.
    pub complete_rotations: u64,
    /// The most complete rotations in a row found.
    pub longest_run: u64,
    /// Time of the file's first sweep, so times can be told from its start.
    pub t0_s: f64,
}

impl Choice {
    /// One line for stderr: which rotations were drawn, and whether fewer complete ones
    /// were found than asked.
    pub fn describe(&self) -> String {
        let Some(start) = self.start_s else {
            return format!("rotations: the input holds no whole rotation (asked {}): drew what it has", self.asked);
        };
        let which = if self.first == self.last {
            format!("rotation {}", self.first)
        } else {
            format!("rotations {}–{}", self.first, self.last)
        };
        let of = if self.read_to_end {
            format!(" of {} whole ({} complete)", self.whole_rotations, self.complete_rotations)
        } else {
            String::new()
        };
        let from = format!("{:.1}–{:.1} s", start - self.t0_s, self.end_s.unwrap_or(start) - self.t0_s);
        if self.found {
            return format!("rotations: drew {which}{of}, {from}");
        }
        let lost = match self.incomplete {
            0 => String::new(),
            k => format!(", {k} of them incomplete (lost sweeps)"),
        };
        format!(
            "rotations: only {} complete rotation(s) in a row where {} were asked: drew {which}{of}, {from}{lost}",
            self.longest_run, self.asked
        )
    }

    /// Rotations drawn.
    pub fn count(&self) -> u64 {
        if self.start_s.is_some() { self.last - self.first + 1 } else { 0 }
    }

    /// Why nothing can be drawn: a start time after every whole rotation.
    pub fn nothing_after_start(&self) -> Option<String> {
        let after = self.start_after_s.filter(|_| self.start_s.is_none())?;
        Some(format!("--start {after} s: the input has no whole rotation beginning that late"))
    }
}

/// Reads `input` to its end (or until the rotations from `start_after_s` are found) and
/// chooses `asked` rotations of the source `config` picks.
pub fn choose(
    input: &mut Input,
    config: EngineConfig,
    asked: u32,
    start_after_s: Option<f64>,
) -> Result<Choice, String> {
    let mut engine = Engine::new(config);
    let mut picker = Picker::new(asked as usize, start_after_s);
    loop {
        let event = match input.poll(Duration::from_millis(50)) {
            Poll::Event(e) => e,
            Poll::Idle => continue,
            Poll::End => break,
        };
        let time_s = event.time_s();
        let step = engine.push(event).map_err(|e| e.to_string())?;
        if step.admitted {
            picker.sweep(time_s);
        }
        if let Some(bow) = step.bow {
            picker.pass(&bow);
            if picker.done() {
                break;
            }
        }
    }
    Ok(picker.choice(asked, engine.rotation().rotations(), engine.rotation().complete_rotations()))
}

/// The bookkeeping of `choose`, apart from the input so it can be tested on passes alone.
struct Picker {
    want: usize,
    start_after_s: Option<f64>,
    t0_s: Option<f64>,
    /// Start of the turn now under way: the time of the last pass, or of the first sweep.
    turn_start_s: Option<f64>,
    /// The latest consecutive complete rotations (at most `want`).
    run: VecDeque<Rotation>,
    /// The latest whole rotations, complete or not (at most `want`).
    recent: VecDeque<Rotation>,
    /// The run of `want` chosen so far.
    chosen: Option<Vec<Rotation>>,
    longest_run: usize,
}

impl Picker {
    fn new(want: usize, start_after_s: Option<f64>) -> Self {
        Picker {
            want,
            start_after_s,
            t0_s: None,
            turn_start_s: None,
            run: VecDeque::new(),
            recent: VecDeque::new(),
            chosen: None,
            longest_run: 0,
        }
    }

    fn sweep(&mut self, time_s: f64) {
        self.t0_s.get_or_insert(time_s);
        self.turn_start_s.get_or_insert(time_s);
    }

    fn pass(&mut self, bow: &BowPass) {
        let start_s = self.turn_start_s.replace(bow.time_s).unwrap_or(bow.time_s);
        if !bow.closed_rotation {
            return;
        }
        let r = Rotation { number: bow.rotations, start_s, end_s: bow.time_s, complete: bow.complete };
        let early = match (self.start_after_s, self.t0_s) {
            (Some(after), Some(t0)) => r.start_s < t0 + after,
            _ => false,
        };
        if early {
            return;
        }
        push_bounded(&mut self.recent, r, self.want);
        if !r.complete {
            self.run.clear();
            return;
        }
        push_bounded(&mut self.run, r, self.want);
        self.longest_run = self.longest_run.max(self.run.len());
        if self.run.len() == self.want && !self.done() {
            self.chosen = Some(self.run.iter().copied().collect());
        }
    }

    /// With a start time, the first run found is the one; without, the search runs on.
    fn done(&self) -> bool {
        self.start_after_s.is_some() && self.chosen.is_some()
    }

    fn choice(self, asked: u32, whole_rotations: u64, complete_rotations: u64) -> Choice {
        let t0_s = self.t0_s.unwrap_or(0.0);
        let read_to_end = !self.done();
        let (span, found) = match self.chosen {
            Some(run) => (run, true),
            None => (self.recent.into_iter().collect(), false),
        };
        let (first, last) = (span.first().copied(), span.last().copied());
        Choice {
            start_s: first.map(|r| r.start_s),
            end_s: last.map(|r| r.end_s),
            asked,
            start_after_s: self.start_after_s,
            first: first.map_or(0, |r| r.number),
            last: last.map_or(0, |r| r.number),
            found,
            incomplete: span.iter().filter(|r| !r.complete).count() as u64,
            read_to_end,
            whole_rotations,
            complete_rotations,
            longest_run: self.longest_run as u64,
            t0_s,
        }
    }
}

fn push_bounded(q: &mut VecDeque<Rotation>, r: Rotation, most: usize) {
    if q.len() == most {
        q.pop_front();
    }
    q.push_back(r);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Passes every 2.5 s from t = 1 (the stream starts 1 s before the first), the first
    /// turn partial; `incomplete` lists the rotation numbers that lost sweeps.
    fn survey(want: usize, start_after_s: Option<f64>, turns: u64, incomplete: &[u64]) -> Choice {
        let mut p = Picker::new(want, start_after_s);
        p.sweep(0.0);
        let (mut whole, mut complete) = (0, 0);
        for k in 0..=turns {
            let closed = k > 0;
            whole += closed as u64;
            let c = closed && !incomplete.contains(&whole);
            complete += c as u64;
            let bow = BowPass {
                time_s: 1.0 + 2.5 * k as f64,
                closed_rotation: closed,
                rotations: whole,
                period_s: None,
                complete: c,
                widest_step_deg: 0.2,
            };
            p.pass(&bow);
            if p.done() {
                break;
            }
        }
        p.choice(want as u32, whole, complete)
    }

    #[test]
    fn the_last_complete_rotations_in_a_row_are_chosen() {
        let c = survey(2, None, 10, &[10, 7]);
        assert_eq!((c.first, c.last, c.found, c.count()), (8, 9, true, 2));
        // Rotation 8 began at the pass that ended rotation 7 (t = 1 + 2.5·7).
        assert_eq!((c.start_s, c.end_s), (Some(18.5), Some(23.5)));
        assert!(c.describe().contains("rotations 8–9 of 10 whole (8 complete), 18.5–23.5 s"), "{}", c.describe());
    }

    #[test]
    fn from_a_start_time_the_first_complete_rotations_after_it_are_chosen() {
        let c = survey(1, Some(5.0), 10, &[3]);
        // Rotation 3 begins at 6 s but lost sweeps; rotation 4 begins at 8.5 s.
        assert_eq!((c.first, c.last, c.start_s), (4, 4, Some(8.5)));
        assert!(!c.read_to_end);
        let late = survey(1, Some(100.0), 10, &[]);
        assert!(late.nothing_after_start().is_some());
    }

    #[test]
    fn too_few_complete_rotations_are_said_and_the_last_whole_ones_drawn() {
        let c = survey(3, None, 4, &[3]);
        assert_eq!((c.first, c.last, c.found, c.incomplete), (2, 4, false, 1));
        let said = c.describe();
        assert!(said.contains("only 2 complete rotation(s) in a row where 3 were asked"), "{said}");
        assert!(said.contains("1 of them incomplete"), "{said}");
        let none = survey(1, None, 0, &[]);
        assert_eq!(none.start_s, None);
        assert!(none.describe().contains("no whole rotation"));
    }
}
