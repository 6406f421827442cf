//! Scenarios: TOML files (serde) that describe one load case and point at the turbine,
//! platform and mooring data files, read, overridden (`--set path=value`), checked and turned
//! into model parameters.
//!
//! Reading goes in four steps, each of which names the file, the dotted field path and the
//! reason when it fails:
//! 1. the scenario file and the data files its `turbine`, `platform` and `mooring` sections
//!    name (`file = "…"`, relative to the scenario) are merged into one TOML tree, each data
//!    file under its section;
//! 2. `--set` overrides are applied to that tree (the same dotted paths as the files);
//! 3. every number is checked to be finite, then the tree is deserialised with unknown and
//!    missing fields rejected ([`schema`]);
//! 4. ranges and consistency are checked ([`checks`]) while the model parameters are built:
//!    the load case ([`build`]), the data files ([`data`]), the masses ([`mass`]) and the
//!    study ([`study_build`]).
//!
//! Each realisation's sea and wind are built from the checked scenario in [`environment`].

mod build;
mod checks;
mod data;
mod environment;
pub mod error;
mod mass;
pub mod memory;
pub mod schema;
pub mod steepness;
mod stored;
mod structure;
pub mod study;
mod study_build;
pub mod tables;
pub mod wind;

pub use build::{InitialSpec, Scenario, SimulationSpec, WaveSpec, WindSpec};
pub use data::{MAX_LINE_STRAIN, MIN_STRIPS};
pub use environment::WIND_DT;
pub use error::ScenarioError;
pub use memory::MemoryEstimate;
pub use stored::{StoredScenario, from_document};
pub use study_build::PROBABILITY_TOLERANCE;
pub use wind::WindSource;

use std::path::{Path, PathBuf};
use toml::{Table, Value};

/// The sections whose contents come from a data file.
const DATA_SECTIONS: [&str; 3] = ["turbine", "platform", "mooring"];

/// Where each part of the merged tree came from, so errors can name the right file.
#[derive(Debug, Clone)]
pub struct Sources {
    /// The scenario file.
    pub scenario: PathBuf,
    /// (section, data file) pairs.
    pub data: Vec<(String, PathBuf)>,
    /// Dotted paths set on the command line.
    pub overrides: Vec<String>,
}

impl Sources {
    /// The file a dotted field path lives in (`--set` when it was overridden).
    pub fn file_of(&self, field: &str) -> PathBuf {
        let inside = |o: &String| {
            field
                .strip_prefix(o.as_str())
                .is_some_and(|r| r.is_empty() || r.starts_with(['.', '[']))
        };
        if self.overrides.iter().any(inside) {
            return PathBuf::from("--set");
        }
        let section = field.split(['.', '[']).next().unwrap_or("");
        self.data
            .iter()
            .find(|(s, _)| s == section)
            .map(|(_, f)| f.clone())
            .unwrap_or_else(|| self.scenario.clone())
    }

    /// The data file of a section (the scenario itself when there is none).
    pub fn data_file(&self, section: &str) -> PathBuf {
        self.file_of(section)
    }
}

/// Reads, overrides, checks and builds a scenario.
pub fn load(path: &Path, overrides: &[String]) -> Result<Scenario, ScenarioError> {
    let (tree, sources) = merged_tree(path, overrides)?;
    let file: schema::ScenarioFile = deserialize(tree.clone(), &sources)?;
    build::build(file, tree, sources)
}

/// Steps 1–3 of [`load`] up to the finite-number check: the merged, overridden tree.
pub fn merged_tree(path: &Path, overrides: &[String]) -> Result<(Table, Sources), ScenarioError> {
    let mut tree = read_toml(path)?;
    let mut sources = Sources {
        scenario: path.into(),
        data: Vec::new(),
        overrides: Vec::new(),
    };
    let dir = path.parent().unwrap_or(Path::new("."));
    for section in DATA_SECTIONS {
        let data_path = dir.join(data_file_name(&tree, section, path)?);
        tree.insert(section.into(), Value::Table(read_toml(&data_path)?));
        sources.data.push((section.into(), data_path));
    }
    for spec in overrides {
        let field = apply_override(&mut tree, spec)?;
        sources.overrides.push(field);
    }
    imply_wave_kind(&mut tree, &sources.overrides);
    check_finite(&Value::Table(tree.clone()), "", &sources)?;
    Ok((tree, sources))
}

fn read_toml(path: &Path) -> Result<Table, ScenarioError> {
    let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
        file: path.into(),
        source,
    })?;
    text.parse::<Table>().map_err(|e| ScenarioError::Syntax {
        file: path.into(),
        message: e.to_string().trim().replace('\n', " | "),
    })
}

/// The `file = "…"` of a data section, which must be the section's only key.
fn data_file_name(tree: &Table, section: &str, path: &Path) -> Result<String, ScenarioError> {
    let err = |reason: &str| ScenarioError::field(path, format!("{section}.file"), reason);
    let table = match tree.get(section) {
        Some(Value::Table(t)) => t,
        Some(_) => return Err(ScenarioError::field(path, section, "must be a table")),
        None => return Err(err("missing (the data file of this section)")),
    };
    if let Some(k) = table.keys().find(|k| *k != "file") {
        return Err(ScenarioError::field(
            path,
            format!("{section}.{k}"),
            "unknown field (a data section holds only `file`; override data with --set)",
        ));
    }
    match table.get("file") {
        Some(Value::String(s)) => Ok(s.clone()),
        Some(_) => Err(err("must be a string (a path relative to the scenario)")),
        None => Err(err("missing (the data file of this section)")),
    }
}

/// Applies one `path=value` override; returns the path. The value is read as a TOML value
/// (`12`, `true`, `[1, 2]`, `"text"`), or as a bare string when it is not one (`kaimal`).
fn apply_override(tree: &mut Table, spec: &str) -> Result<String, ScenarioError> {
    let (path, raw) = spec.split_once('=').ok_or_else(|| {
        ScenarioError::field("--set", spec, "expected path=value, e.g. wind.speed=11.4")
    })?;
    let path = path.trim();
    let value = format!("v = {}", raw.trim())
        .parse::<Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| Value::String(raw.trim().to_string()));
    let keys: Vec<&str> = path.split('.').collect();
    if keys.iter().any(|k| k.is_empty()) {
        return Err(ScenarioError::field("--set", path, "empty path segment"));
    }
    let (leaf, parents) = keys.split_last().expect("split yields at least one key");
    let mut table = tree;
    for (i, key) in parents.iter().enumerate() {
        // A missing table is created: an optional section (`ensemble`) can be set this way, and
        // a misspelt one is refused by the schema with the keys valid at that level.
        let entry = table
            .entry(*key)
            .or_insert_with(|| Value::Table(Table::new()));
        table = match entry {
            Value::Table(t) => t,
            _ => {
                return Err(ScenarioError::field(
                    "--set",
                    keys[..=i].join("."),
                    "is not a table",
                ));
            }
        };
    }
    table.insert((*leaf).into(), value);
    Ok(path.into())
}

/// `--set waves.hs=H` alone means an irregular sea (JONSWAP unless the file already names an
/// irregular spectrum), `waves.height=H` alone a regular wave; either set to 0 means still water.
fn imply_wave_kind(tree: &mut Table, overrides: &[String]) {
    if overrides.iter().any(|o| o == "waves.kind") {
        return;
    }
    let Some(Value::Table(waves)) = tree.get_mut("waves") else {
        return;
    };
    let number = |v: Option<&Value>| match v {
        Some(Value::Float(f)) => Some(*f),
        Some(Value::Integer(i)) => Some(*i as f64),
        _ => None,
    };
    let kind = waves
        .get("kind")
        .and_then(|k| k.as_str())
        .unwrap_or("still")
        .to_string();
    let irregular = matches!(kind.as_str(), "jonswap" | "pierson_moskowitz");
    let implied = if overrides.iter().any(|o| o == "waves.hs") {
        number(waves.get("hs")).map(|hs| match hs {
            0.0 => "still",
            _ if irregular => kind.as_str(),
            _ => "jonswap",
        })
    } else if overrides.iter().any(|o| o == "waves.height") {
        number(waves.get("height")).map(|h| if h == 0.0 { "still" } else { "regular" })
    } else {
        None
    };
    if let Some(k) = implied {
        waves.insert("kind".into(), Value::String(k.into()));
    }
}

/// Rejects NaN and infinities anywhere in the tree (TOML allows `nan` and `inf`).
fn check_finite(value: &Value, path: &str, sources: &Sources) -> Result<(), ScenarioError> {
    let join = |k: &str| {
        if path.is_empty() {
            k.to_string()
        } else {
            format!("{path}.{k}")
        }
    };
    match value {
        Value::Float(f) if !f.is_finite() => Err(ScenarioError::field(
            sources.file_of(path),
            path,
            format!("{f} is not a finite number"),
        )),
        Value::Table(t) => t
            .iter()
            .try_for_each(|(k, v)| check_finite(v, &join(k), sources)),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .try_for_each(|(i, v)| check_finite(v, &format!("{path}[{i}]"), sources)),
        _ => Ok(()),
    }
}

/// Deserialises the merged tree, turning serde's message into file + dotted field + reason.
fn deserialize<T: serde::de::DeserializeOwned>(
    tree: Table,
    sources: &Sources,
) -> Result<T, ScenarioError> {
    serde_path_to_error::deserialize(Value::Table(tree)).map_err(|e| {
        let mut field = e.path().to_string();
        if field == "." {
            field.clear();
        }
        // The TOML deserialiser appends the table as a line `in `wind``; the path says it.
        let message = e
            .inner()
            .to_string()
            .lines()
            .filter(|l| !l.starts_with("in `") && !l.trim().is_empty())
            .collect::<Vec<_>>()
            .join(" ");
        let mut reason = message.clone();
        for prefix in ["missing field `", "unknown field `"] {
            if let Some(rest) = message.strip_prefix(prefix) {
                let name = rest.split('`').next().unwrap_or("");
                if !field.ends_with(name) {
                    field = if field.is_empty() {
                        name.into()
                    } else {
                        format!("{field}.{name}")
                    };
                }
                reason = if prefix.starts_with("missing") {
                    "missing".into()
                } else {
                    format!(
                        "unknown field{}",
                        rest.split_once('`').map_or("", |(_, r)| r)
                    )
                };
            }
        }
        // A misspelt parent of an override (`--set no.such.path=1` fails at `no`) is the
        // override's fault, not the file's.
        let set_below = sources
            .overrides
            .iter()
            .any(|o| o.starts_with(&format!("{field}.")));
        let file = if set_below {
            PathBuf::from("--set")
        } else {
            sources.file_of(&field)
        };
        ScenarioError::field(file, field, reason)
    })
}
