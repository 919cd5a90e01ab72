//! [`PlannerConfig`]: the one settings schema. The page, the CLI options, scenario files,
//! `maps/index.json` and share links all read and write this shape (serde names, snake_case,
//! nested by stage), so a setting is spelled one way everywhere.
//!
//! Reading is strict: an unknown or misspelled key is an error that names its path and the
//! closest known key (`risk.inner_widht` → did you mean `risk.inner_width`?). Missing keys take
//! their defaults, so partial objects are fine.

use super::PlanError;
use crate::prune::PruneConfig;
use crate::risk::RiskConfig;
use crate::search::SearchConfig;
use crate::spline::SplineConfig;
use crate::teb::TebConfig;
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// Settings of every stage of the pipeline, each with the paper's defaults (teb_local_planner's
/// for the TEB). Partial JSON objects are accepted (`#[serde(default)]`); unknown keys are refused
/// by [`PlannerConfig::from_json`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PlannerConfig {
    /// Risk zones (section 2.2).
    pub risk: RiskConfig,
    /// Grid search (sections 2.1, 2.3).
    pub search: SearchConfig,
    /// Redundant-point removal and what refines it (section 2.3, Fig. 4).
    pub prune: PruneConfig,
    /// B-spline smoothing (section 2.4, Eq. 5).
    pub spline: SplineConfig,
    /// Timed Elastic Band (section 2.5, Eq. 7–10), by teb_local_planner's parameter names.
    pub teb: TebConfig,
    /// Which stages run after the search, and how the TEB covers a long path.
    pub stages: Stages,
}

/// Which optional stages run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Stages {
    /// Run the Timed Elastic Band on the smoothed path (default true).
    pub teb: bool,
    /// The TEB is local: a long path is optimised as consecutive bands of at most this length,
    /// each starting where the last one ended, so time grows linearly with the path.
    ///
    /// # Units
    /// Metres (default 4).
    pub teb_window_m: f64,
    /// How much of each leg the plan's TEB covers, from the leg's start: a receding horizon, as
    /// the robot's own local planner looks only so far ahead and re-plans as it drives. A leg
    /// longer than this is reported as covered in part (its length and travel time are those of
    /// the covered part, said beside them); 0 covers every leg whole, however long.
    ///
    /// # Units
    /// Metres (default 60: every preset's legs whole, a 1024² maze in tens of milliseconds).
    pub teb_horizon_m: f64,
}

impl Stages {
    /// The longest horizon accepted, metres (beyond it, give 0: the whole leg).
    pub const MAX_TEB_HORIZON_M: f64 = 1e6;
}

impl Default for Stages {
    fn default() -> Self {
        Self { teb: true, teb_window_m: 4.0, teb_horizon_m: 60.0 }
    }
}

/// What is wrong with a settings object.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SettingsError {
    /// The settings are not a JSON object (or not JSON at all).
    #[error("settings must be a JSON object like {{\"risk\": {{\"inner_width\": 1}}}}; found {found}")]
    NotAnObject {
        /// What was found instead.
        found: String,
    },
    /// A key no stage knows.
    #[error("unknown setting `{path}`{}; the keys there are: {}", suggestion.as_ref().map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default(), known.join(", "))]
    UnknownKey {
        /// Dotted path of the key, e.g. `risk.inner_widht`.
        path: String,
        /// The closest known key's dotted path, when one is close.
        suggestion: Option<String>,
        /// The keys known at that level.
        known: Vec<String>,
    },
    /// A value of the wrong type or out of the accepted set.
    #[error("setting `{path}`: {message}")]
    Value {
        /// Dotted path of the value (empty at the top).
        path: String,
        /// What serde found.
        message: String,
    },
}

impl PlannerConfig {
    /// Checks every stage's settings; the error names the stage and the field.
    pub fn validate(&self) -> Result<(), PlanError> {
        self.risk.validate()?;
        self.search.validate().map_err(PlanError::SearchSettings)?;
        self.prune.validate()?;
        self.spline.validate().map_err(PlanError::SplineSettings)?;
        self.teb.validate().map_err(PlanError::TebSettings)?;
        if !(self.stages.teb_window_m.is_finite() && self.stages.teb_window_m >= 0.5 && self.stages.teb_window_m <= 1e4)
        {
            return Err(SettingsError::Value {
                path: "stages.teb_window_m".into(),
                message: format!(
                    "{} is not usable; give a length in metres between 0.5 and 10000",
                    crate::geom::ShownNumber(self.stages.teb_window_m)
                ),
            }
            .into());
        }
        let h = self.stages.teb_horizon_m;
        if !(h.is_finite() && (h == 0.0 || (h >= self.stages.teb_window_m && h <= Stages::MAX_TEB_HORIZON_M))) {
            return Err(SettingsError::Value {
                path: "stages.teb_horizon_m".into(),
                message: format!(
                    "{} is not usable; give 0 (every leg whole) or a length in metres between \
                     stages.teb_window_m ({}) and {}",
                    crate::geom::ShownNumber(h),
                    crate::geom::ShownNumber(self.stages.teb_window_m),
                    crate::geom::ShownNumber(Stages::MAX_TEB_HORIZON_M)
                ),
            }
            .into());
        }
        Ok(())
    }

    /// Reads settings from JSON text: partial objects take defaults, unknown keys are refused
    /// with their path and the closest known key. Values are not range-checked here
    /// ([`PlannerConfig::validate`] does that).
    ///
    /// ```
    /// use amrplan::plan::PlannerConfig;
    /// let cfg = PlannerConfig::from_json(r#"{"risk": {"inner_width": 2}}"#).unwrap();
    /// assert_eq!(cfg.risk.inner_width.value, 2.0);
    /// let err = PlannerConfig::from_json(r#"{"risk": {"inner_widht": 2}}"#).unwrap_err();
    /// assert!(err.to_string().contains("did you mean `risk.inner_width`"), "{err}");
    /// ```
    pub fn from_json(text: &str) -> Result<Self, SettingsError> {
        let value: Value = serde_json::from_str(text)
            .map_err(|e| SettingsError::NotAnObject { found: format!("text that is not JSON ({e})") })?;
        Self::from_value(&value)
    }

    /// [`PlannerConfig::from_json`] for an already parsed value (`null` gives the defaults).
    pub fn from_value(value: &Value) -> Result<Self, SettingsError> {
        match value {
            Value::Null => return Ok(Self::default()),
            Value::Object(_) => {}
            other => return Err(SettingsError::NotAnObject { found: describe(other) }),
        }
        let cfg: PlannerConfig = serde_json::from_value(value.clone()).map_err(|e| locate(value, e))?;
        // Every key the input has must come back out of the typed value: a key serde skipped is
        // one no stage knows. Comparing with the typed value's own serialisation needs no list of
        // names kept by hand, so a new setting is known here the moment a stage adds it.
        let written = serde_json::to_value(&cfg)
            .map_err(|e| SettingsError::Value { path: String::new(), message: e.to_string() })?;
        check_keys(value, &written, "")?;
        Ok(cfg)
    }

    /// The settings as a JSON value (complete: every field of every stage).
    pub fn to_value(&self) -> Value {
        // Serialising plain structs of numbers, strings and enums cannot fail.
        serde_json::to_value(self).unwrap_or(Value::Null)
    }
}

/// Reads `value` as a `T` as strictly as the settings: a key that `T` does not have is an error
/// naming it (and the closest known key), never silently dropped. For the parts of a scenario
/// outside the settings schema (its `"sim"` block, its obstacle lists); the known keys come from
/// `T`'s own serialisation, as in [`PlannerConfig::from_value`], plus `optional`: the top-level
/// fields `T` leaves out when they are unset.
pub fn read_strict<T: serde::de::DeserializeOwned + Serialize>(
    value: &Value,
    optional: &[&str],
) -> Result<T, SettingsError> {
    let typed: T = serde_json::from_value(value.clone())
        .map_err(|e| SettingsError::Value { path: String::new(), message: e.to_string() })?;
    let mut written = serde_json::to_value(&typed)
        .map_err(|e| SettingsError::Value { path: String::new(), message: e.to_string() })?;
    if let Value::Object(fields) = &mut written {
        for &k in optional {
            fields.entry(k).or_insert(Value::Null);
        }
    }
    check_keys(value, &written, "")?;
    Ok(typed)
}

/// Names where a value was refused: the first stage, then the first field in it, whose value alone
/// fails to read (two levels, which is where every setting lives), with serde's message.
fn locate(value: &Value, whole: serde_json::Error) -> SettingsError {
    let fails = |v: Value| serde_json::from_value::<PlannerConfig>(v).err();
    if let Value::Object(stages) = value {
        for (stage, v) in stages {
            let Some(e) = fails(serde_json::json!({ stage: v })) else { continue };
            if let Value::Object(fields) = v {
                for (field, fv) in fields {
                    if let Some(e) = fails(serde_json::json!({ stage: { field: fv } })) {
                        return SettingsError::Value { path: format!("{stage}.{field}"), message: e.to_string() };
                    }
                }
            }
            return SettingsError::Value { path: stage.clone(), message: e.to_string() };
        }
    }
    SettingsError::Value { path: String::new(), message: whole.to_string() }
}

fn describe(v: &Value) -> String {
    match v {
        Value::Null => "null".into(),
        Value::Bool(b) => format!("the boolean {b}"),
        Value::Number(n) => format!("the number {n}"),
        Value::String(s) => format!("the string {s:?}"),
        Value::Array(a) => format!("an array of {} items", a.len()),
        Value::Object(_) => "an object".into(),
    }
}

/// Fails on the first key of `input` (depth first) that `written` does not have.
fn check_keys(input: &Value, written: &Value, prefix: &str) -> Result<(), SettingsError> {
    let (Value::Object(given), Value::Object(known)) = (input, written) else {
        // A value written in another form (a bare number for a width, a string for an enum) is
        // the stage's business: it was accepted by its deserialiser.
        return Ok(());
    };
    for (key, v) in given {
        let path = if prefix.is_empty() { key.clone() } else { format!("{prefix}.{key}") };
        match known.get(key) {
            Some(w) => check_keys(v, w, &path)?,
            // An explicit null for an optional field that serialises as absent.
            None if v.is_null() => {}
            None => {
                let names: Vec<String> = known.keys().cloned().collect();
                let suggestion = closest(key, &names)
                    .map(|k| if prefix.is_empty() { k.to_string() } else { format!("{prefix}.{k}") });
                return Err(SettingsError::UnknownKey { path, suggestion, known: names });
            }
        }
    }
    Ok(())
}

/// The known name closest to `key` by edit distance, if it is close enough to be a typo (at most
/// a third of the key's length, and at least 1 edit allowed), or one contains the other.
pub(crate) fn closest<'a>(key: &str, known: &'a [String]) -> Option<&'a str> {
    // ASCII case only: every known key is ASCII, and the full Unicode case tables would add
    // about 10 KB to the page's first-load wasm module for no better suggestion.
    let lower = key.to_ascii_lowercase();
    let budget = (key.chars().count() / 3).max(1);
    known
        .iter()
        .map(|k| (edit_distance(&lower, &k.to_ascii_lowercase()), k))
        .filter(|(d, k)| *d <= budget || (lower.len() >= 4 && (k.contains(&lower) || lower.contains(k.as_str()))))
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k.as_str())
}

/// Levenshtein distance with adjacent transpositions counted as one edit.
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev2: Vec<usize> = vec![0; b.len() + 1];
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for i in 1..=a.len() {
        cur[0] = i;
        for j in 1..=b.len() {
            let sub = prev[j - 1] + usize::from(a[i - 1] != b[j - 1]);
            let mut best = sub.min(prev[j] + 1).min(cur[j - 1] + 1);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(prev2[j - 2] + 1);
            }
            cur[j] = best;
        }
        std::mem::swap(&mut prev2, &mut prev);
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_round_trip_and_partial_objects_fill_in() {
        let d = PlannerConfig::default();
        assert_eq!(PlannerConfig::from_value(&d.to_value()).unwrap(), d);
        assert_eq!(PlannerConfig::from_json("{}").unwrap(), d);
        assert_eq!(PlannerConfig::from_json("null").unwrap(), d);
        let c = PlannerConfig::from_json(r#"{"stages": {"teb": false}, "teb": {"max_vel_x": 0.3}}"#).unwrap();
        assert!(!c.stages.teb);
        assert_eq!(c.teb.max_vel_x, 0.3);
        assert_eq!(c.teb.acc_lim_x, TebConfig::default().acc_lim_x);
    }

    #[test]
    fn unknown_keys_are_named_with_the_closest_match() {
        let e = PlannerConfig::from_json(r#"{"risk": {"inner_widht": 2}}"#).unwrap_err();
        assert!(
            matches!(&e, SettingsError::UnknownKey { path, suggestion: Some(s), .. } if path == "risk.inner_widht" && s == "risk.inner_width"),
            "{e}"
        );
        let e = PlannerConfig::from_json(r#"{"innerCells": 2}"#).unwrap_err();
        assert!(matches!(&e, SettingsError::UnknownKey { path, .. } if path == "innerCells"), "{e}");
        assert!(e.to_string().contains("risk"), "lists the known keys: {e}");
        let e = PlannerConfig::from_json(r#"{"teb": {"max_vel_x": 1, "wieght_obstacle": 3}}"#).unwrap_err();
        assert!(e.to_string().contains("did you mean `teb.weight_obstacle`"), "{e}");
        let e = PlannerConfig::from_json(r#"{"totally_new": 1}"#).unwrap_err();
        assert!(matches!(&e, SettingsError::UnknownKey { suggestion: None, .. }), "{e}");
    }

    #[test]
    fn wrong_shapes_say_where() {
        let e = PlannerConfig::from_json("[1, 2]").unwrap_err();
        assert!(matches!(e, SettingsError::NotAnObject { .. }), "{e}");
        let e = PlannerConfig::from_json(r#"{"teb": true}"#).unwrap_err();
        assert!(matches!(&e, SettingsError::Value { path, .. } if path == "teb"), "{e}");
        let e = PlannerConfig::from_json(r#"{"search": {"algorithm": "astra"}}"#).unwrap_err();
        assert!(matches!(&e, SettingsError::Value { path, .. } if path == "search.algorithm"), "{e}");
        assert!(PlannerConfig::from_json("{").is_err());
    }

    #[test]
    fn edit_distance_counts_typos() {
        assert_eq!(edit_distance("inner_widht", "inner_width"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        let known = vec!["inner_width".to_string(), "outer_width".to_string()];
        assert_eq!(closest("outer_witdh", &known), Some("outer_width"));
        assert_eq!(closest("zzz", &known), None);
    }
}
