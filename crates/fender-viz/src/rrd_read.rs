//! Reading `.rrd` files back with rerun's own decoder (`re_log_encoding`), for tests and for
//! inspecting what a file holds without the viewer.

use super::rrd_stream::TIMELINE;
use fender_core::{Error, Result};
use re_chunk::Chunk;
use re_log_encoding::rrd::DecoderApp;
use re_log_types::{LogMsg, StoreKind, TimelineName};
use re_sdk_types::archetypes::{Arrows3D, Scalars, Transform3D};
use re_sdk_types::components::{Scalar, Translation3D, Vector3D};
use re_sdk_types::{Component, ComponentIdentifier};
use std::collections::BTreeSet;
use std::path::Path;

/// The chunks of one store (a recording, or the layout) in a file.
#[derive(Debug, Clone)]
pub struct RecordingContents {
    /// The store's id (for recordings fender uses the run name).
    pub recording_id: String,
    /// Its data chunks, in file order.
    pub chunks: Vec<Chunk>,
}

/// Reads every recording in an `.rrd` file (several when it holds several runs).
///
/// # Errors
///
/// An I/O error when the file cannot be opened or decoded as an `.rrd` stream.
pub fn read_rrd(path: &Path) -> Result<Vec<RecordingContents>> {
    read_stores(path, StoreKind::Recording)
}

/// Reads the viewer layout (blueprint) stored in an `.rrd` file, if any.
///
/// # Errors
///
/// As [`read_rrd`].
pub fn read_rrd_layout(path: &Path) -> Result<Option<RecordingContents>> {
    Ok(read_stores(path, StoreKind::Blueprint)?.into_iter().next())
}

fn read_stores(path: &Path, kind: StoreKind) -> Result<Vec<RecordingContents>> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, "reading", e))?;
    let decode_error = |e: String| Error::io(path, "decoding", std::io::Error::other(e));
    let mut stores: Vec<RecordingContents> = Vec::new();
    for message in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        let message = message.map_err(|e| decode_error(e.to_string()))?;
        let LogMsg::ArrowMsg(store_id, arrow) = message else {
            continue;
        };
        if store_id.kind() != kind {
            continue;
        }
        let chunk = Chunk::from_arrow_msg(&arrow).map_err(|e| decode_error(e.to_string()))?;
        let id = store_id.recording_id().to_string();
        match stores.iter_mut().find(|r| r.recording_id == id) {
            Some(r) => r.chunks.push(chunk),
            None => stores.push(RecordingContents {
                recording_id: id,
                chunks: vec![chunk],
            }),
        }
    }
    Ok(stores)
}

impl RecordingContents {
    /// Every entity path that holds data, without the leading `/`.
    pub fn entity_paths(&self) -> BTreeSet<String> {
        self.chunks
            .iter()
            .map(|c| {
                c.entity_path()
                    .to_string()
                    .trim_start_matches('/')
                    .to_string()
            })
            .collect()
    }

    /// The names of every timeline any chunk is indexed by.
    pub fn timeline_names(&self) -> BTreeSet<String> {
        self.chunks
            .iter()
            .flat_map(|c| c.timelines().keys().map(|name| name.to_string()))
            .collect()
    }

    fn chunks_of<'a>(&'a self, entity: &'a str) -> impl Iterator<Item = &'a Chunk> + 'a {
        self.chunks
            .iter()
            .filter(move |c| c.entity_path().to_string().trim_start_matches('/') == entity)
    }

    /// The rows of `component` logged at `entity` on `sim_time`, as (time s, batch), by time.
    pub fn rows<C: Component + Clone>(
        &self,
        entity: &str,
        component: ComponentIdentifier,
    ) -> Vec<(f64, Vec<C>)> {
        let timeline = TimelineName::from(TIMELINE);
        let mut rows: Vec<(f64, Vec<C>)> = self
            .chunks_of(entity)
            .filter(|c| !c.is_static())
            .flat_map(|c| {
                let times = c
                    .iter_component_indices(timeline, component)
                    .map(|(t, _)| t.as_i64() as f64 * 1e-9);
                let batches = c.iter_component::<C>(component).map(|b| b.to_vec());
                times.zip(batches).collect::<Vec<_>>()
            })
            .collect();
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        rows
    }

    /// A `Scalars` series at `entity` as (time s, value in its display unit).
    pub fn scalars(&self, entity: &str) -> Vec<(f64, f64)> {
        self.rows::<Scalar>(entity, Scalars::descriptor_scalars().component)
            .into_iter()
            .filter_map(|(t, batch)| batch.first().map(|s| (t, s.0 .0)))
            .collect()
    }

    /// The translations of the `Transform3D` at `entity` as (time s, [x, y, z] m).
    pub fn translations(&self, entity: &str) -> Vec<(f64, [f32; 3])> {
        self.rows::<Translation3D>(entity, Transform3D::descriptor_translation().component)
            .into_iter()
            .filter_map(|(t, batch)| batch.first().map(|v| (t, v.0 .0)))
            .collect()
    }

    /// The arrow vectors at `entity` per time (empty batches where nothing is drawn).
    pub fn arrow_vectors(&self, entity: &str) -> Vec<(f64, Vec<[f32; 3]>)> {
        self.rows::<Vector3D>(entity, Arrows3D::descriptor_vectors().component)
            .into_iter()
            .map(|(t, batch)| (t, batch.iter().map(|v| v.0 .0).collect()))
            .collect()
    }
}
