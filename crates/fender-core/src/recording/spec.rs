//! The `[recording]` table of a case file: where the recording is, its format, and how its
//! source channels map to interchange channels.

use super::cfc::Cfc;
use super::unit_conversion::interchange_unit;
use crate::error::{Error, InputError, Result};
use crate::limits;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Where the case's recording is and how to read it (see the README, section Recordings).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordingSpec {
    /// The recording file (or, for multi-file formats, the header file), relative to the case file.
    pub file: PathBuf,
    /// The file format; `csv` (the interchange recording CSV) when absent.
    #[serde(default)]
    pub format: RecordingFormat,
    /// SAE J211 channel frequency class (60, 180, 600 or 1000) applied to every channel on
    /// reading. Absent: the channels are used as the file holds them.
    pub filter_cfc: Option<u32>,
    /// Time of first contact on the file's clock, s; it becomes time zero. Default 0.
    #[serde(default)]
    pub contact_time_s: f64,
    /// EV5 and MME only: which source channels make each interchange channel, keyed by the
    /// interchange name (`contact_force_n`, `bullet_accel_mps2`, ...).
    #[serde(default)]
    pub channels: BTreeMap<String, ChannelMap>,
    /// The case file that holds this table (set on loading), named in mapping errors.
    #[serde(skip)]
    pub case_file: PathBuf,
}

/// The format of a recording file.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum RecordingFormat {
    /// The interchange recording CSV (docs/formats.md).
    #[default]
    Csv,
    /// NHTSA's ASCII EV5 test: a `.EV5` header and one `.NNN` file per channel.
    Ev5,
    /// ISO 13499 (ISO-MME): a `.mme` file, its `Channel/` folder, `.chn` list and data files.
    Mme,
    /// NHTSA's EV5 channel files without their `.EV5` header (`ev5_channels`): `file` is the
    /// test's stem (`v04429`), each mapped channel number is the file `<stem>.NNN`, and each
    /// channel map states the `unit` the header would have declared.
    #[serde(rename = "ev5_channels")]
    Ev5Channels,
}

/// How one interchange channel is made from the source file's channels.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChannelMap {
    /// Source channel numbers (EV5 curve numbers; MME channel numbers in the `.chn` list).
    #[serde(default)]
    pub numbers: Vec<u32>,
    /// Or: a pattern matched, case-insensitively and in full, against each channel's
    /// description (EV5) or name and code (MME); `*` matches any run of characters.
    pub description: Option<String>,
    /// How several selected channels combine: `"sum"` (load cells) or `"mean"`
    /// (redundant or paired accelerometers). Required when more than one is selected.
    pub combine: Option<Combine>,
    /// Factor applied after conversion to SI, e.g. −1 to make barrier force positive in
    /// compression. Default 1.
    #[serde(default = "unit_scale")]
    pub scale: f64,
    /// The unit the source channels are written in (`"g"`, `"N"`, ...): required by the
    /// `ev5_channels` format, whose header would have declared it, and refused by the others,
    /// whose files declare it.
    pub unit: Option<String>,
}

fn unit_scale() -> f64 {
    1.0
}

/// How several source channels make one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Combine {
    /// The sum, sample by sample (load cells of a barrier or of the buck).
    Sum,
    /// The mean, sample by sample (accelerometers on the same structure).
    Mean,
}

impl RecordingSpec {
    /// Checks the table's values; errors name the case file and the key.
    ///
    /// # Errors
    ///
    /// An input error naming the `recording` key that is missing, unknown or out of range.
    pub fn validate(&self) -> Result<()> {
        let spec = self;
        let bad = |key: String, problem: String, fix: &str| -> Error {
            InputError::at(&spec.case_file, key, problem, fix).into()
        };
        if let Some(cfc) = spec.filter_cfc {
            if Cfc::from_class(cfc).is_none() {
                return Err(bad(
                    "recording.filter_cfc".into(),
                    format!("unknown channel frequency class {cfc}"),
                    "use 60, 180, 600 or 1000 (SAE J211-1)",
                ));
            }
        }
        if let Err(problem) = limits::TIME_S.check(spec.contact_time_s) {
            return Err(bad(
                "recording.contact_time_s".into(),
                problem,
                "give the time of first contact on the file's clock",
            ));
        }
        match (spec.format, spec.channels.is_empty()) {
            (RecordingFormat::Csv, false) => {
                return Err(bad(
                    "recording.channels".into(),
                    "a CSV recording is already in interchange channels".into(),
                    "remove [recording.channels], or set format = \"ev5\" or \"mme\"",
                ))
            }
            (RecordingFormat::Ev5 | RecordingFormat::Mme | RecordingFormat::Ev5Channels, true) => return Err(bad(
                "recording.channels".into(),
                "no channel mapping".into(),
                "map at least one interchange channel, e.g. [recording.channels.contact_force_n]",
            )),
            _ => {}
        }
        for (name, map) in &spec.channels {
            let key = format!("recording.channels.{name}");
            if interchange_unit(name).is_none() {
                return Err(bad(
                    key,
                    "not an interchange recording channel".into(),
                    "use bullet_accel_mps2, target_accel_mps2, loadcell_force_n, deformation_m or contact_force_n",
                ));
            }
            if map.numbers.is_empty() == map.description.is_none() {
                return Err(bad(
                    key,
                    "give exactly one of `numbers` and `description`".into(),
                    "select the source channels by number or by description pattern",
                ));
            }
            let headerless = spec.format == RecordingFormat::Ev5Channels;
            if headerless && (map.unit.is_none() || map.description.is_some()) {
                return Err(bad(
                    key,
                    "the channel files of format ev5_channels have no header to declare their unit or description".into(),
                    "select the channels by `numbers` and give their `unit`, e.g. unit = \"g\"",
                ));
            }
            if !headerless && map.unit.is_some() {
                return Err(bad(
                    format!("{key}.unit"),
                    "the recording's own header declares the unit".into(),
                    "remove `unit` (it is for format = \"ev5_channels\" only)",
                ));
            }
            if limits::CHANNEL_SCALE.check(map.scale).is_err() || map.scale == 0.0 {
                return Err(bad(
                    format!("{key}.scale"),
                    format!(
                        "must be non-zero and {}, got {}",
                        limits::CHANNEL_SCALE.expected(),
                        map.scale
                    ),
                    "use 1 or -1 to keep or flip the sign",
                ));
            }
        }
        Ok(())
    }
}
