//! A small, strict command-line parser: `--name value` options, `--flag` switches, positionals.
//! Unknown options are errors, so a typo never silently falls back to a default.
//!
//! Every number an option takes goes through [`Args::count`] or [`Args::real`] (or the free
//! functions [`parse_count`] and [`parse_real`]) with its range from `amrplan::limits`: a value
//! that is not a number, not finite, not whole or out of range is refused with a message naming
//! the option and the range. Every named value (`--algo astar`) goes through [`parse_choice`],
//! which accepts exactly the names the JSON settings use, read from the type's serde derive, so
//! the command line, the page and the files spell a setting one way.

use amrplan::geom::Cell;
use amrplan::limits::{CountRange, RealRange};
use serde::Serialize;
use serde::de::{DeserializeOwned, IntoDeserializer};
use std::collections::BTreeMap;

/// Parsed arguments of one subcommand.
pub struct Args {
    values: BTreeMap<String, String>,
    switches: Vec<String>,
    /// Arguments that are not options, in order.
    pub positional: Vec<String>,
}

impl Args {
    /// Parses `argv` given the option names that take a value and the switch names.
    pub fn parse(argv: &[String], with_value: &[&str], switches: &[&str]) -> Result<Self, String> {
        let mut out = Args { values: BTreeMap::new(), switches: Vec::new(), positional: Vec::new() };
        let mut it = argv.iter();
        while let Some(a) = it.next() {
            if let Some(name) = a.strip_prefix("--") {
                let (name, inline) = match name.split_once('=') {
                    Some((n, v)) => (n, Some(v.to_string())),
                    None => (name, None),
                };
                if with_value.contains(&name) {
                    let v = match inline {
                        Some(v) => v,
                        None => it.next().ok_or_else(|| format!("--{name} needs a value"))?.clone(),
                    };
                    if out.values.insert(name.to_string(), v).is_some() {
                        return Err(format!("--{name} is given twice; give it once"));
                    }
                } else if switches.contains(&name) {
                    if inline.is_some() {
                        return Err(format!("--{name} is a switch and takes no value"));
                    }
                    out.switches.push(name.to_string());
                } else {
                    let mut known: Vec<&str> = with_value.iter().chain(switches).copied().collect();
                    known.sort_unstable();
                    return Err(format!("unknown option --{name}; known: --{}", known.join(", --")));
                }
            } else {
                out.positional.push(a.clone());
            }
        }
        Ok(out)
    }

    /// The value of `--name`, if given.
    pub fn get(&self, name: &str) -> Option<&str> {
        self.values.get(name).map(String::as_str)
    }

    /// The value of `--name`, or an error saying it is required.
    pub fn require(&self, name: &str) -> Result<&str, String> {
        self.get(name).ok_or_else(|| format!("--{name} is required"))
    }

    /// True when the switch `--name` was given.
    pub fn has(&self, name: &str) -> bool {
        self.switches.iter().any(|s| s == name)
    }

    /// Parses `--name` with [`FromStr`](std::str::FromStr), with a default when absent. Unchecked:
    /// use it only for values with no range (a seed); counts and measures take [`Args::count`]
    /// and [`Args::real`].
    #[allow(dead_code)]
    pub fn number<T: std::str::FromStr>(&self, name: &str, default: T) -> Result<T, String> {
        match self.get(name) {
            None => Ok(default),
            Some(v) => v.parse().map_err(|_| format!("--{name} '{v}' is not a valid number")),
        }
    }

    /// `--name` as a whole number in `range`, or `default` when absent (not checked: the default
    /// is the program's own).
    pub fn count(&self, name: &str, default: u64, range: CountRange) -> Result<u64, String> {
        self.get(name).map_or(Ok(default), |v| parse_count(name, v, range))
    }

    /// `--name` as a finite number in `range`, or `default` when absent.
    pub fn real(&self, name: &str, default: f64, range: RealRange) -> Result<f64, String> {
        self.get(name).map_or(Ok(default), |v| parse_real(name, v, range))
    }

    /// `--name` as one of the serde names of `T`, if given.
    pub fn choice<T: DeserializeOwned + Serialize>(&self, name: &str) -> Result<Option<T>, String> {
        self.get(name).map(|v| parse_choice(name, v)).transpose()
    }

    /// `--name` as a seed: any whole number from 0 to 2^64 − 1.
    pub fn seed(&self, name: &str, default: u64) -> Result<u64, String> {
        const ANY: CountRange = CountRange { min: 0, max: u64::MAX, unit: "" };
        self.count(name, default, ANY)
    }

    /// Parses `--name X,Y` as a cell.
    pub fn cell(&self, name: &str) -> Result<Cell, String> {
        parse_cell(self.require(name)?).map_err(|e| format!("--{name}: {e}"))
    }
}

/// Parses `text`, the value of `--name`, as a whole number in `range`. Written as digits or as a
/// whole number in exponent form (`1e3`); a fraction, NaN, an infinity or a value out of range is
/// refused with the range in the message.
///
/// ```ignore
/// assert!(parse_count("steps", "1e12", BENCH_STEPS).unwrap_err().contains("from 1 to 100000"));
/// ```
pub fn parse_count(name: &str, text: &str, range: CountRange) -> Result<u64, String> {
    let opt = format!("--{name}");
    let value = match text.parse::<u64>() {
        Ok(v) => v,
        Err(_) => match text.parse::<f64>() {
            Ok(v) if !v.is_finite() => return Err(range.error(&opt, text, "not a finite number").to_string()),
            Ok(v) if v.fract() != 0.0 => return Err(range.error(&opt, text, "not a whole number").to_string()),
            Ok(v) if v < 0.0 || v >= u64::MAX as f64 => {
                return Err(range.error(&opt, text, "out of range").to_string());
            }
            Ok(v) => v as u64,
            Err(_) => return Err(range.error(&opt, text, "not a number").to_string()),
        },
    };
    if (range.min..=range.max).contains(&value) {
        Ok(value)
    } else {
        Err(range.error(&opt, text, "out of range").to_string())
    }
}

/// Parses `text`, the value of `--name`, as a finite number in `range`.
pub fn parse_real(name: &str, text: &str, range: RealRange) -> Result<f64, String> {
    let opt = format!("--{name}");
    match text.trim().parse::<f64>() {
        Ok(v) => range.check(&opt, v).map_err(|_| {
            let problem = if v.is_finite() { "out of range" } else { "not a finite number" };
            range.error(&opt, text, problem).to_string()
        }),
        Err(_) => Err(range.error(&opt, text, "not a number").to_string()),
    }
}

/// Parses `text`, the value of `--name`, as one of the names `T` has in the JSON settings (its
/// serde variant names and aliases); the error lists the accepted names.
pub fn parse_choice<T: DeserializeOwned + Serialize>(name: &str, text: &str) -> Result<T, String> {
    let de: serde::de::value::StrDeserializer<'_, serde::de::value::Error> = text.into_deserializer();
    T::deserialize(de).map_err(|_| format!("--{name} '{text}': use {}", choices::<T>().join(", ")))
}

/// The names `T` is written with in the JSON settings, in declaration order: the variant names
/// its `Deserialize` implementation asks for, less the aliases (a name that is read but written
/// differently); empty for a type that is not a plain enum.
pub fn choices<T: DeserializeOwned + Serialize>() -> Vec<&'static str> {
    let mut names: &'static [&'static str] = &[];
    let _ = T::deserialize(VariantNames(&mut names));
    let written = |name: &str| {
        let de: serde::de::value::StrDeserializer<'_, serde::de::value::Error> = name.into_deserializer();
        T::deserialize(de).ok().and_then(|v| serde_json::to_value(v).ok()).is_some_and(|v| v == name)
    };
    names.iter().copied().filter(|n| written(n)).collect()
}

/// A deserializer that only records the variant names an enum asks for, then stops.
struct VariantNames<'a>(&'a mut &'static [&'static str]);

impl<'de> serde::Deserializer<'de> for VariantNames<'_> {
    type Error = serde::de::value::Error;

    fn deserialize_any<V: serde::de::Visitor<'de>>(self, _: V) -> Result<V::Value, Self::Error> {
        Err(serde::de::Error::custom("not an enum"))
    }

    fn deserialize_enum<V: serde::de::Visitor<'de>>(
        self,
        _name: &'static str,
        variants: &'static [&'static str],
        _: V,
    ) -> Result<V::Value, Self::Error> {
        *self.0 = variants;
        Err(serde::de::Error::custom("names recorded"))
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf option unit
        unit_struct newtype_struct seq tuple tuple_struct map struct identifier ignored_any
    }
}

/// Parses `X,Y` into a cell.
pub fn parse_cell(text: &str) -> Result<Cell, String> {
    let (x, y) = text.split_once(',').ok_or_else(|| format!("'{text}' should be X,Y (e.g. 3,4)"))?;
    let p = |v: &str| v.trim().parse::<i32>().map_err(|_| format!("'{v}' in '{text}' is not a whole number"));
    Ok(Cell::new(p(x)?, p(y)?))
}

/// Reads a text file within the default limits (see [`crate::limits_opt::read_text`]), with an
/// error that names it.
pub fn read_file(path: &str) -> Result<String, String> {
    crate::limits_opt::read_text(path, "file", &amrplan::limits::Limits::default())
}

#[cfg(test)]
mod tests {
    use super::*;
    use amrplan::limits::{BENCH_STEPS, DENSITY};
    use amrplan::search::Algorithm;

    #[test]
    fn counts_take_whole_numbers_in_range_only() {
        assert_eq!(parse_count("steps", "1000", BENCH_STEPS), Ok(1000));
        assert_eq!(parse_count("steps", "1e3", BENCH_STEPS), Ok(1000));
        for (bad, says) in [
            ("1e12", "out of range"),
            ("0", "out of range"),
            ("-5", "out of range"),
            ("2.5", "not a whole number"),
            ("NaN", "not a finite number"),
            ("inf", "not a finite number"),
            ("lots", "not a number"),
            ("", "not a number"),
        ] {
            let err = parse_count("steps", bad, BENCH_STEPS).unwrap_err();
            assert!(err.starts_with(&format!("--steps {bad} is {says}")), "{bad}: {err}");
            assert!(err.contains("from 1 to 100000"), "{err}");
        }
    }

    #[test]
    fn reals_must_be_finite_and_in_range() {
        assert_eq!(parse_real("density", "0.25", DENSITY), Ok(0.25));
        for bad in ["NaN", "-0.1", "1.5", "inf", "x"] {
            let err = parse_real("density", bad, DENSITY).unwrap_err();
            assert!(err.starts_with(&format!("--density {bad} is ")) && err.contains("from 0 to 1"), "{err}");
        }
    }

    #[test]
    fn choices_are_the_serde_names_and_errors_list_them() {
        // The list is read from the serde derive: every algorithm, by the name the JSON uses.
        let names: Vec<&str> = Algorithm::ALL.iter().map(|a| a.name()).collect();
        assert_eq!(choices::<Algorithm>(), names);
        assert_eq!(parse_choice::<Algorithm>("algo", "astar"), Ok(Algorithm::AStar));
        // Every name the list offers parses back to a variant that is written with that name.
        for name in choices::<Algorithm>() {
            let v: Algorithm = parse_choice("algo", name).unwrap();
            assert_eq!(serde_json::to_value(v).unwrap(), *name);
        }
        let err = parse_choice::<Algorithm>("algo", "teleport").unwrap_err();
        assert_eq!(err, format!("--algo 'teleport': use {}", names.join(", ")));
    }

    #[test]
    fn repeated_options_and_switch_values_are_refused() {
        let argv = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let err = Args::parse(&argv(&["--runs", "3", "--runs=4"]), &["runs"], &[]).err().unwrap();
        assert!(err.contains("--runs is given twice"), "{err}");
        let err = Args::parse(&argv(&["--json=no"]), &[], &["json"]).err().unwrap();
        assert!(err.contains("takes no value"), "{err}");
    }
}
