//! Where a derived curve came from: the content hash of the recording it was derived from and
//! the channels used, written as a comment line of the curve CSV and read back from it, so that
//! a case comparing a curve with the recording it was made from can say so.

use crate::error::Result;
use crate::inputs::Inputs;
use crate::recording::{ev5, RecordingFormat, RecordingSpec};
use sha2::{Digest, Sha256};

/// The start of the provenance comment line of a derived curve.
pub const PROVENANCE_PREFIX: &str = "# derived-from:";

/// The provenance of a derived curve.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct CurveProvenance {
    /// SHA-256 of the recording's content ([`recording_sha256`]), lower-case hex.
    pub sha256: String,
    /// The interchange channels the curve's force was made from.
    pub force_channels: Vec<String>,
    /// Every interchange channel the curve was made from (force and χ).
    pub channels: Vec<String>,
    /// The recording's file name (the hash, not the name, identifies it).
    pub recording: String,
}

impl CurveProvenance {
    /// The comment line:
    /// `# derived-from: sha256=<hex> force=<a> channels=<a,b> recording=<file name>`.
    pub fn comment_line(&self) -> String {
        format!(
            "{PROVENANCE_PREFIX} sha256={} force={} channels={} recording={}",
            self.sha256,
            self.force_channels.join(","),
            self.channels.join(","),
            self.recording
        )
    }

    /// The provenance a curve's text records in its comment lines, when it has one.
    pub fn from_curve_text(text: &str) -> Option<Self> {
        let line = text
            .lines()
            .take_while(|l| l.trim_start().starts_with('#'))
            .find_map(|l| l.trim().strip_prefix(PROVENANCE_PREFIX))?;
        let rest = line.trim().strip_prefix("sha256=")?;
        let (sha256, rest) = rest.split_once(" force=")?;
        let (force, rest) = rest.split_once(" channels=")?;
        let (channels, recording) = rest.split_once(" recording=")?;
        let list = |text: &str| -> Vec<String> {
            text.split(',')
                .filter(|c| !c.is_empty())
                .map(str::to_string)
                .collect()
        };
        Some(CurveProvenance {
            sha256: sha256.to_string(),
            force_channels: list(force),
            channels: list(channels),
            recording: recording.to_string(),
        })
    }
}

/// The SHA-256 (lower-case hex) of the recording `spec` names, which identifies the test: the
/// bytes of its `file` (the interchange CSV itself, the EV5 header, the ISO-MME `.mme` file), or
/// for `ev5_channels`, which has no header, its mapped channel files in channel-number order.
///
/// # Errors
///
/// An input error when a file cannot be read.
pub fn recording_sha256(inputs: &Inputs, spec: &RecordingSpec) -> Result<String> {
    let mut hasher = Sha256::new();
    if spec.format == RecordingFormat::Ev5Channels {
        let mut numbers: Vec<u32> = ev5::headerless_channels(spec)
            .iter()
            .map(|c| c.number)
            .collect();
        numbers.sort_unstable();
        for n in numbers {
            hasher.update(
                inputs
                    .read_text(&ev5::channel_file(&spec.file, n))?
                    .as_bytes(),
            );
        }
    } else {
        hasher.update(inputs.read_text(&spec.file)?.as_bytes());
    }
    Ok(crate::inputs::hex(&hasher.finalize()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_comment_line_reads_back() {
        let p = CurveProvenance {
            sha256: "ab12".into(),
            force_channels: vec!["contact_force_n".into()],
            channels: vec!["contact_force_n".into(), "bullet_accel_mps2".into()],
            recording: "../data/a test.csv".into(),
        };
        let text = format!(
            "# a curve\n{}\ndeformation_m,force_n\n0,0\n",
            p.comment_line()
        );
        assert_eq!(CurveProvenance::from_curve_text(&text), Some(p));
        assert_eq!(
            CurveProvenance::from_curve_text("deformation_m,force_n\n0,0\n"),
            None
        );
    }
}
