//! The operator's settings kept between runs (eframe's storage, key `SAVED_KEY`): what is on
//! screen and how the picture is made, markers and the tracking limits. What came from a
//! session's own command line wins over what was saved; a value saved by another version that
//! does not fit (an unknown name, a number out of range) is left at its default.

use crate::app::{Settings, View};
use crate::scales::{self, Units};
use radar_ppi::{Interpolation, Motion, PaletteKind};
use serde::{Deserialize, Serialize};

/// The storage key.
pub const SAVED_KEY: &str = "radar-ppi settings";

/// Settings as saved: names for the choices, so a saved file reads (and survives a reorder).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Saved {
    units: String,
    scale: usize,
    view: String,
    palette: String,
    gain: u8,
    despeckle: bool,
    despeckle_threshold: u8,
    n1: u32,
    n2: u32,
    interpolation: String,
    trails_s: f32,
    motion: String,
    doppler_overlay: bool,
    ebl: [(bool, f64); 2],
    ebl_relative: [bool; 2],
    vrm: [(bool, f64); 2],
    show_controls: bool,
    show_info: bool,
    vector_min: f32,
    true_vectors: bool,
    past_positions: bool,
    cpa_limit_nm: f64,
    tcpa_limit_min: f64,
}

impl Saved {
    pub fn of(s: &Settings) -> Self {
        Saved {
            units: if s.units == Units::Metric { "metric" } else { "nautical" }.into(),
            scale: s.scale,
            view: s.view.name().into(),
            palette: s.palette.to_string(),
            gain: s.gain,
            despeckle: s.despeckle,
            despeckle_threshold: s.despeckle_threshold,
            n1: s.n1,
            n2: s.n2,
            interpolation: s.interpolation.to_string(),
            trails_s: s.trails_s,
            motion: s.motion.to_string(),
            doppler_overlay: s.doppler_overlay,
            ebl: s.ebl.map(|m| (m.on, m.value)),
            ebl_relative: s.ebl.map(|m| m.relative),
            vrm: s.vrm.map(|m| (m.on, m.value)),
            show_controls: s.show_controls,
            show_info: s.show_info,
            vector_min: s.tracking.vector_min,
            true_vectors: s.tracking.true_vectors,
            past_positions: s.tracking.past_positions,
            cpa_limit_nm: s.tracking.cpa_limit_nm,
            tcpa_limit_min: s.tracking.tcpa_limit_min,
        }
    }

    /// These values on `s`, each where it fits.
    pub fn apply(&self, s: &mut Settings) {
        s.units = match self.units.as_str() {
            "metric" => Units::Metric,
            "nautical" => Units::Nautical,
            _ => s.units,
        };
        if self.scale < scales::SCALES {
            s.scale = self.scale;
        }
        s.view =
            [View::NorthUp, View::HeadUp, View::CourseUp].into_iter().find(|v| v.name() == self.view).unwrap_or(s.view);
        s.palette = self.palette.parse::<PaletteKind>().unwrap_or(s.palette);
        s.gain = self.gain;
        s.despeckle = self.despeckle;
        s.despeckle_threshold = self.despeckle_threshold;
        s.n1 = self.n1.min(radar_ppi::DespeckleConfig::MAX_WINDOW);
        s.n2 = self.n2.min(radar_ppi::DespeckleConfig::MAX_WINDOW);
        s.interpolation = self.interpolation.parse::<Interpolation>().unwrap_or(s.interpolation);
        s.trails_s = if (0.0..=30.0).contains(&self.trails_s) { self.trails_s } else { s.trails_s };
        s.motion = self.motion.parse::<Motion>().unwrap_or(s.motion);
        s.doppler_overlay = self.doppler_overlay;
        for ((m, &(on, value)), &relative) in s.ebl.iter_mut().zip(&self.ebl).zip(&self.ebl_relative) {
            if (0.0..360.0).contains(&value) {
                (m.on, m.value, m.relative) = (on, value, relative);
            }
        }
        for (m, &(on, value)) in s.vrm.iter_mut().zip(&self.vrm) {
            if value.is_finite() && value > 0.0 {
                (m.on, m.value) = (on, value);
            }
        }
        s.show_controls = self.show_controls;
        s.show_info = self.show_info;
        let t = &mut s.tracking;
        t.vector_min = if (1.0..=30.0).contains(&self.vector_min) { self.vector_min } else { t.vector_min };
        t.true_vectors = self.true_vectors;
        t.past_positions = self.past_positions;
        t.cpa_limit_nm = if (0.0..=100.0).contains(&self.cpa_limit_nm) { self.cpa_limit_nm } else { t.cpa_limit_nm };
        t.tcpa_limit_min =
            if (0.0..=100.0).contains(&self.tcpa_limit_min) { self.tcpa_limit_min } else { t.tcpa_limit_min };
    }
}

/// Saves `s` into eframe's storage.
pub fn save(storage: &mut dyn eframe::Storage, s: &Settings) {
    eframe::set_value(storage, SAVED_KEY, &Saved::of(s));
}

/// The settings saved last, onto `s` (nothing when none were, or they do not read).
pub fn restore(storage: &dyn eframe::Storage, s: &mut Settings) {
    if let Some(saved) = eframe::get_value::<Saved>(storage, SAVED_KEY) {
        saved.apply(s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    #[derive(Default)]
    struct Memory(HashMap<String, String>);

    impl eframe::Storage for Memory {
        fn get_string(&self, key: &str) -> Option<String> {
            self.0.get(key).cloned()
        }
        fn set_string(&mut self, key: &str, value: String) {
            self.0.insert(key.into(), value);
        }
        fn remove_string(&mut self, key: &str) {
            self.0.remove(key);
        }
        fn flush(&mut self) {}
    }

    #[test]
    fn what_the_operator_set_comes_back_next_run() {
        let mut s = Settings::new(3000.0);
        s.units = Units::Metric;
        s.scale = 5;
        s.view = View::CourseUp;
        s.palette = PaletteKind::Night;
        s.motion = Motion::TrueTrails;
        s.ebl[1].on = true;
        s.ebl[1].value = 123.4;
        s.ebl[1].relative = true;
        s.vrm[0].value = 2345.0;
        s.show_controls = false;
        s.tracking.cpa_limit_nm = 1.5;
        let mut storage = Memory::default();
        save(&mut storage, &s);
        let mut next = Settings::new(3000.0);
        restore(&storage, &mut next);
        assert_eq!(next, s);
    }

    #[test]
    fn a_saved_value_that_does_not_fit_is_left_at_its_default() {
        let mut storage = Memory::default();
        let mut odd = Saved::of(&Settings::new(3000.0));
        odd.palette = "ultraviolet".into();
        odd.scale = 99;
        odd.ebl[0] = (true, f64::NAN);
        eframe::set_value(&mut storage, SAVED_KEY, &odd);
        let mut s = Settings::new(3000.0);
        restore(&storage, &mut s);
        assert_eq!(s, Settings::new(3000.0));
        eframe::Storage::set_string(&mut storage, SAVED_KEY, "not ron at all".into());
        restore(&storage, &mut s);
        assert_eq!(s, Settings::new(3000.0));
    }
}
