//! Command-line options: `--key value` pairs and bare flags, checked against what a command
//! accepts, so a typo is a one-line error instead of a silently ignored option.

use std::collections::HashMap;
use std::str::FromStr;

pub struct Options {
    values: HashMap<String, String>,
    flags: Vec<String>,
}

impl Options {
    /// Parses `args` for a command that takes the options `valued` (with a value) and `bare`.
    pub fn parse(args: &[String], valued: &[&str], bare: &[&str]) -> Result<Self, String> {
        let mut values = HashMap::new();
        let mut flags = Vec::new();
        let mut it = args.iter();
        while let Some(arg) = it.next() {
            let Some(key) = arg.strip_prefix("--") else {
                return Err(format!("unexpected argument '{arg}'"));
            };
            if bare.contains(&key) {
                flags.push(key.to_string());
            } else if valued.contains(&key) {
                let v = it.next().ok_or_else(|| format!("--{key} needs a value"))?;
                values.insert(key.to_string(), v.clone());
            } else {
                return Err(format!("unknown option --{key}"));
            }
        }
        Ok(Options { values, flags })
    }

    pub fn flag(&self, key: &str) -> bool {
        self.flags.iter().any(|f| f == key)
    }

    pub fn text(&self, key: &str) -> Option<&str> {
        self.values.get(key).map(String::as_str)
    }

    pub fn required(&self, key: &str) -> Result<&str, String> {
        self.text(key).ok_or_else(|| format!("--{key} is required"))
    }

    /// The option parsed as T, or `default` when absent.
    pub fn get<T: FromStr>(&self, key: &str, default: T) -> Result<T, String>
    where
        T::Err: std::fmt::Display,
    {
        match self.text(key) {
            None => Ok(default),
            Some(v) => v.parse().map_err(|e| format!("--{key} {v}: {e}")),
        }
    }

    /// A comma-separated list of finite numbers (`X,Y,Z`), or None when the option is absent.
    pub fn numbers(&self, key: &str) -> Result<Option<Vec<f64>>, String> {
        self.text(key).map(|t| numbers(t).map_err(|e| format!("--{key} {t}: {e}"))).transpose()
    }

    /// `on` or `off`.
    pub fn switch(&self, key: &str, default: bool) -> Result<bool, String> {
        match self.text(key) {
            None => Ok(default),
            Some("on") => Ok(true),
            Some("off") => Ok(false),
            Some(v) => Err(format!("--{key} {v}: expected on|off")),
        }
    }
}

/// Finite numbers separated by commas: "3,0,-9.8".
pub fn numbers(text: &str) -> Result<Vec<f64>, String> {
    text.split(',')
        .map(|p| {
            let v: f64 = p.trim().parse().map_err(|e| format!("'{}': {e}", p.trim()))?;
            if v.is_finite() { Ok(v) } else { Err(format!("'{}' is not finite", p.trim())) }
        })
        .collect()
}
