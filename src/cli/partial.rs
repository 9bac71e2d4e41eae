//! Partial results: what `uncertainty --shard K/N` and `sweep --shard K/N` write, and what
//! `fender merge` reads back (docs/formats.md, "Partial results").
//!
//! A study's runs are numbered once (an uncertainty plan, a sweep grid); shard K of N runs a
//! contiguous block of them. Its partial carries the block's results in run order and what the
//! merge must check: the command line, the fender version, the digest of the study (command,
//! options that change a result, and the content of every file read), K and N. JSON decimal
//! text is not read back bit-exact by every parser, so each result also carries the IEEE-754
//! bits of its floating-point numbers; the merge restores them, and its output is byte for byte
//! the one-process output.

use fender_core::{sha256_hex, Error, InputError, Inputs, Result, MAX_INPUT_BYTES};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::ffi::OsString;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// The `kind` of a partial result.
pub const KIND: &str = "fender-partial";
/// The version of the partial format this fender writes and reads.
pub const PARTIAL_VERSION: u32 = 1;
/// The fender version that writes (and alone may merge) a partial.
pub const FENDER_VERSION: &str = env!("CARGO_PKG_VERSION");

/// Shard K of N of a study (1 ≤ K ≤ N).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// K, from 1.
    pub index: usize,
    /// N.
    pub count: usize,
}

impl Shard {
    /// Parses `K/N`, e.g. `2/7`.
    ///
    /// # Errors
    ///
    /// The problem in words when `text` is not two integers `K/N` with 1 ≤ K ≤ N.
    pub fn parse(text: &str) -> std::result::Result<Shard, String> {
        let usage = || format!("`{text}` is not a shard K/N of integers (e.g. 2/7)");
        let (k, n) = text.split_once('/').ok_or_else(usage)?;
        let number = |s: &str| s.trim().parse::<usize>().map_err(|_| usage());
        let shard = Shard {
            index: number(k)?,
            count: number(n)?,
        };
        shard.check()?;
        Ok(shard)
    }

    /// Says what is wrong when K is not in 1..=N.
    fn check(&self) -> std::result::Result<(), String> {
        let Shard { index, count } = *self;
        if count == 0 {
            return Err(format!(
                "shard {index}/0: the number of shards N must be ≥ 1"
            ));
        }
        if index == 0 || index > count {
            return Err(format!("shard {index}/{count}: K must be in 1..={count}"));
        }
        Ok(())
    }

    /// This shard's runs among `total`: ⌊(K−1)·T/N⌋ .. ⌊K·T/N⌋ (empty when T < N for some K).
    pub fn runs(&self, total: usize) -> Range<usize> {
        let cut = |k: usize| (k as u128 * total as u128 / self.count as u128) as usize;
        cut(self.index - 1)..cut(self.index)
    }
}

/// Which runs of the study a partial holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Runs {
    /// Number of the first run.
    pub first: usize,
    /// Runs held.
    pub count: usize,
    /// Runs of the whole study.
    pub total: usize,
}

/// Everything of a partial but its results.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Header {
    /// Always [`KIND`].
    pub kind: String,
    /// [`PARTIAL_VERSION`].
    pub partial_version: u32,
    /// [`FENDER_VERSION`] of the fender that wrote it.
    pub fender_version: String,
    /// `uncertainty` or `sweep`.
    pub command: String,
    /// The shard's command line after the program name, as given.
    pub arguments: Vec<String>,
    /// SHA-256 of the study: command, the options that change a result, and `inputs_sha256`.
    pub study_sha256: String,
    /// SHA-256 of the content of every file the study read ([`inputs_sha256`]).
    pub inputs_sha256: String,
    /// K and N.
    pub shard: Shard,
    /// The runs held.
    pub runs: Runs,
    /// The names of the numbers of each result, when a result is a list of numbers.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub outputs: Option<Vec<String>>,
}

/// The whole file: the header, then the results and the exact bits of their numbers.
#[derive(Debug, Serialize, Deserialize)]
struct PartialFile {
    #[serde(flatten)]
    header: Header,
    results: Vec<Value>,
    results_f64_bits: Vec<Vec<u64>>,
}

/// The study's identity, known once its inputs are read: what the partial's header checks.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Study {
    /// `uncertainty` or `sweep`.
    pub command: &'static str,
    /// SHA-256 of the content of every file read ([`inputs_sha256`]).
    pub inputs_sha256: String,
    /// SHA-256 of the command, the result-changing options and the inputs' digest.
    pub study_sha256: String,
}

impl Study {
    /// The study of `command` with `options` (the text of every option that changes a result:
    /// not the case's path, the outputs, the shard or `--force`), whose case is `case` and whose
    /// other files are those `inputs` read so far.
    ///
    /// # Errors
    ///
    /// An I/O error when a file read before can no longer be read.
    pub fn identify(
        command: &'static str,
        options: &str,
        inputs: &Inputs,
        case: &Path,
    ) -> Result<Study> {
        let inputs_sha256 = inputs_sha256(inputs, case)?;
        let study_sha256 = sha256_hex(
            format!("{KIND} {PARTIAL_VERSION}\n{FENDER_VERSION}\n{command}\n{options}\n{inputs_sha256}\n")
                .as_bytes(),
        );
        Ok(Study {
            command,
            inputs_sha256,
            study_sha256,
        })
    }
}

/// SHA-256 of the files a study read: the case's text (which may be served from memory) and
/// the content of every file read from disk.
fn inputs_sha256(inputs: &Inputs, case: &Path) -> Result<String> {
    let case_text = inputs.read_text(case)?;
    let files = inputs.content_sha256()?;
    Ok(sha256_hex(
        format!("{}\n{files}\n", sha256_hex(case_text.as_bytes())).as_bytes(),
    ))
}

/// Every floating-point number of `value`, in document order (serde_json orders object keys).
fn floats_mut<'v>(value: &'v mut Value, found: &mut Vec<&'v mut Value>) {
    if value.is_f64() {
        found.push(value);
        return;
    }
    match value {
        Value::Array(items) => items.iter_mut().for_each(|v| floats_mut(v, found)),
        Value::Object(map) => map.values_mut().for_each(|v| floats_mut(v, found)),
        _ => {}
    }
}

/// The JSON of the partial for `path` holding `results` (runs `runs` of the study, shard
/// `shard`), written by the command line `argv` (the program name first).
///
/// # Errors
///
/// An input error when an argument is not UTF-8 text (the merge re-reads the command line), or
/// when the partial would be larger than the merge reads ([`MAX_INPUT_BYTES`]).
pub fn partial_json<R: Serialize>(
    path: &Path,
    study: &Study,
    argv: &[OsString],
    (shard, runs): (Shard, Runs),
    outputs: Option<Vec<String>>,
    results: &[R],
) -> Result<String> {
    let arguments = argv
        .iter()
        .skip(1)
        .map(|a| {
            a.to_str().map(str::to_string).ok_or_else(|| {
                Error::from(InputError::new(
                    Path::new(a),
                    "--shard stores the command line in the partial result, and this argument is not UTF-8 text",
                    "rename the file to a UTF-8 name",
                ))
            })
        })
        .collect::<Result<Vec<String>>>()?;
    let (results, results_f64_bits) = results
        .iter()
        .map(|r| {
            let mut value = serde_json::to_value(r).expect("a result serialises");
            let bits: Vec<u64> = {
                let mut floats = Vec::new();
                floats_mut(&mut value, &mut floats);
                floats
                    .iter()
                    .map(|v| v.as_f64().expect("a float").to_bits())
                    .collect()
            };
            (value, bits)
        })
        .unzip();
    let file = PartialFile {
        header: Header {
            kind: KIND.into(),
            partial_version: PARTIAL_VERSION,
            fender_version: FENDER_VERSION.into(),
            command: study.command.into(),
            arguments,
            study_sha256: study.study_sha256.clone(),
            inputs_sha256: study.inputs_sha256.clone(),
            shard,
            runs,
            outputs,
        },
        results,
        results_f64_bits,
    };
    let text = serde_json::to_string(&file).expect("a partial serialises");
    if text.len() as u64 > MAX_INPUT_BYTES {
        let per_run = text.len() / runs.count.max(1);
        return Err(InputError::at(
            path,
            "--shard",
            format!(
                "the partial result would be {} MiB ({per_run} bytes a run), more than the {} MiB \
                 fender reads back",
                text.len() >> 20,
                MAX_INPUT_BYTES >> 20
            ),
            format!(
                "split the study into at least {} shards",
                (text.len() as u64 * shard.count as u64).div_ceil(MAX_INPUT_BYTES)
            ),
        )
        .into());
    }
    Ok(text)
}

/// One partial result read back.
#[derive(Debug)]
pub struct Part {
    /// The file it was read from.
    pub path: PathBuf,
    /// Its header.
    pub header: Header,
    results: Vec<Value>,
    bits: Vec<Vec<u64>>,
}

/// The fix for a file that is not a partial result.
const NOT_A_PARTIAL_FIX: &str =
    "give the --json files that `uncertainty --shard K/N` or `sweep --shard K/N` wrote";

impl Part {
    /// Reads the partial result `path` through `inputs`, checking its kind, versions, shard
    /// and runs.
    ///
    /// # Errors
    ///
    /// An input error naming the file (and the key) when it is not a partial result, comes from
    /// another fender or partial format version, or its shard or runs do not add up.
    pub fn read(inputs: &Inputs, path: &Path) -> Result<Part> {
        let bad = |key: &str, problem: String, fix: &str| -> Error {
            InputError::at(path, key, problem, fix).into()
        };
        let text = inputs.read_text(path)?;
        let value: Value = serde_json::from_str(&text).map_err(|e| {
            InputError::new(
                path,
                format!("is not a fender partial result: not JSON ({e})"),
                NOT_A_PARTIAL_FIX,
            )
        })?;
        if value.get("kind").and_then(Value::as_str) != Some(KIND) {
            return Err(InputError::new(
                path,
                format!("is not a fender partial result (its `kind` is not \"{KIND}\")"),
                NOT_A_PARTIAL_FIX,
            )
            .into());
        }
        let version = value.get("partial_version").and_then(Value::as_u64);
        if version != Some(u64::from(PARTIAL_VERSION)) {
            return Err(bad(
                "partial_version",
                format!(
                    "partial format version {}, this fender reads version {PARTIAL_VERSION}",
                    version.map_or("(none)".into(), |v| v.to_string())
                ),
                "rerun the shard with the fender that merges",
            ));
        }
        let written_by = value.get("fender_version").and_then(Value::as_str);
        if written_by != Some(FENDER_VERSION) {
            return Err(bad(
                "fender_version",
                format!(
                    "written by fender {}, this is fender {FENDER_VERSION}",
                    written_by.unwrap_or("(unknown)")
                ),
                "run every shard and the merge with the same fender",
            ));
        }
        let file: PartialFile = serde_json::from_value(value).map_err(|e| {
            InputError::new(
                path,
                format!("is not a complete partial result ({e})"),
                NOT_A_PARTIAL_FIX,
            )
        })?;
        let header = file.header;
        header
            .shard
            .check()
            .map_err(|p| bad("shard", p, "give the parts as --shard wrote them"))?;
        let expected = header.shard.runs(header.runs.total);
        if header.runs.first != expected.start
            || header.runs.count != expected.len()
            || file.results.len() != expected.len()
            || file.results_f64_bits.len() != expected.len()
        {
            return Err(bad(
                "runs",
                format!(
                    "shard {}/{} of {} runs must hold runs {}..{}, it holds {} results from run {}",
                    header.shard.index,
                    header.shard.count,
                    header.runs.total,
                    expected.start,
                    expected.end,
                    file.results.len(),
                    header.runs.first
                ),
                "give the parts as --shard wrote them",
            ));
        }
        Ok(Part {
            path: path.to_path_buf(),
            header,
            results: file.results,
            bits: file.results_f64_bits,
        })
    }

    /// The results, each with its exact numbers restored, as `R`.
    fn results<R: DeserializeOwned>(&self) -> Result<Vec<R>> {
        let bad = |i: usize, problem: String| -> Error {
            InputError::at(
                &self.path,
                format!("results[{i}]"),
                problem,
                "give the parts as --shard wrote them",
            )
            .into()
        };
        let mut typed = Vec::with_capacity(self.results.len());
        for (i, (result, bits)) in self.results.iter().zip(&self.bits).enumerate() {
            let mut value = result.clone();
            let mut floats = Vec::new();
            floats_mut(&mut value, &mut floats);
            if floats.len() != bits.len() {
                return Err(bad(
                    i,
                    format!(
                        "{} numbers but {} exact values in results_f64_bits",
                        floats.len(),
                        bits.len()
                    ),
                ));
            }
            for (number, &b) in floats.into_iter().zip(bits) {
                let exact = f64::from_bits(b);
                let written = number.as_f64().expect("a float");
                // The decimal text is the shortest that reads back as the exact value; a
                // parser may miss it by an ulp, never by more.
                if !((written - exact).abs()
                    <= 4.0 * f64::EPSILON * exact.abs() + f64::MIN_POSITIVE)
                {
                    return Err(bad(
                        i,
                        format!("the number {written} disagrees with its exact value {exact}"),
                    ));
                }
                *number = Value::from(exact);
            }
            typed.push(
                serde_json::from_value(value).map_err(|e| bad(i, format!("not a result: {e}")))?,
            );
        }
        Ok(typed)
    }
}

/// The N parts of one study, in shard order.
#[derive(Debug)]
pub struct Parts(Vec<Part>);

impl Parts {
    /// Reads `paths` and checks that they are the N shards of one study, each once.
    ///
    /// # Errors
    ///
    /// An input error naming a file when it is not a partial result (see [`Part::read`]), is of
    /// another study or sharding than the first, repeats a shard, or when shards are missing.
    pub fn read(inputs: &Inputs, paths: &[PathBuf]) -> Result<Parts> {
        // The parts are read through their own registry (serving the files `inputs` serves), so
        // that the study's digest covers only the study's files; `protect` then guards the
        // parts against being overwritten.
        let registry = inputs.with_same_files();
        let mut parts = paths
            .iter()
            .map(|p| Part::read(&registry, p))
            .collect::<Result<Vec<_>>>()?;
        let first = &parts[0];
        for part in &parts[1..] {
            check_same_study(first, part)?;
        }
        parts.sort_by_key(|p| p.header.shard.index);
        for pair in parts.windows(2) {
            if pair[0].header.shard.index == pair[1].header.shard.index {
                return Err(InputError::at(
                    &pair[1].path,
                    "shard",
                    format!(
                        "shard {}/{} is given twice (also {})",
                        pair[1].header.shard.index,
                        pair[1].header.shard.count,
                        pair[0].path.display()
                    ),
                    "give each shard's part once",
                )
                .into());
            }
        }
        let n = parts[0].header.shard.count;
        if parts.len() != n {
            let have: Vec<usize> = parts.iter().map(|p| p.header.shard.index).collect();
            let missing: Vec<String> = (1..=n)
                .filter(|k| !have.contains(k))
                .map(|k| format!("{k}/{n}"))
                .collect();
            return Err(InputError::new(
                &parts[0].path,
                format!("shard {} of this study missing", missing.join(", ")),
                format!("give all {n} parts (run the missing shards first)"),
            )
            .into());
        }
        Ok(Parts(parts))
    }

    /// The header the parts share (the first part's).
    pub fn header(&self) -> &Header {
        &self.0[0].header
    }

    /// The file of the first part (where a merge's problem is reported).
    pub fn first_path(&self) -> &Path {
        &self.0[0].path
    }

    /// Checks that `study`, read again by the merge, is the one the shards ran, then notes the
    /// parts as read in `inputs`, so that no output is written onto one of them.
    ///
    /// # Errors
    ///
    /// An input error when the study's files or options differ from the shards'.
    pub fn check_study(&self, study: &Study, inputs: &Inputs) -> Result<()> {
        let header = self.header();
        if study.inputs_sha256 != header.inputs_sha256 {
            return Err(InputError::at(
                self.first_path(),
                "inputs_sha256",
                "the case's files differ from those the shards read (changed since, or the \
                 case path leads to other files from here)",
                "merge in the folder the shards ran in, with the files unchanged, or rerun the shards",
            )
            .into());
        }
        if study.study_sha256 != header.study_sha256 {
            return Err(InputError::at(
                self.first_path(),
                "study_sha256",
                "the study read back from the stored command line is not the one the shards ran",
                "rerun the shards with this fender",
            )
            .into());
        }
        self.0.iter().for_each(|p| inputs.note(&p.path));
        Ok(())
    }

    /// Every run's result, in run order, as `R`.
    ///
    /// # Errors
    ///
    /// An input error naming the part and result that does not read back as `R`.
    pub fn results<R: DeserializeOwned>(&self) -> Result<Vec<R>> {
        let mut all = Vec::with_capacity(self.header().runs.total);
        for part in &self.0 {
            all.extend(part.results()?);
        }
        Ok(all)
    }
}

/// Refuses `part` unless it is another shard of `first`'s study and sharding.
fn check_same_study(first: &Part, part: &Part) -> Result<()> {
    let (a, b) = (&first.header, &part.header);
    let problem = if a.command != b.command {
        Some(format!(
            "is a part of `{}`, {} of `{}`",
            b.command,
            first.path.display(),
            a.command
        ))
    } else if a.inputs_sha256 != b.inputs_sha256 {
        Some(format!(
            "read other case files than {} (a different study)",
            first.path.display()
        ))
    } else if a.study_sha256 != b.study_sha256 {
        Some(format!(
            "was run with other options than {} (seed, samples, model, method or ranges: a \
             different study)",
            first.path.display()
        ))
    } else if a.shard.count != b.shard.count {
        Some(format!(
            "is one of {} shards, {} one of {}",
            b.shard.count,
            first.path.display(),
            a.shard.count
        ))
    } else {
        None
    };
    match problem {
        Some(problem) => Err(InputError::new(
            &part.path,
            problem,
            "merge the parts of one study, all run with the same options and N",
        )
        .into()),
        None => Ok(()),
    }
}
