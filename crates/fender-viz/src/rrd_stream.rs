//! Deterministic `.rrd` encoding. The rerun SDK stamps rows and chunks with wall-clock ids; here
//! every id comes from a counter and the only timeline is `sim_time`, so the same input always
//! encodes to the same bytes.

use re_chunk::{Chunk, ChunkComponents, ChunkId, RowId, TimeColumn};
use re_log_encoding::rrd::{
    CrateVersion, Encodable, Encoder, EncodingOptions, MessageHeader, MessageKind, RrdFooter,
    RrdManifestBuilder, StreamFooter,
};
use re_log_encoding::ToTransport;
use re_log_types::external::arrow::datatypes::Schema;
use re_log_types::{
    BlueprintActivationCommand, EntityPath, LogMsg, SetStoreInfo, StoreId, StoreInfo, StoreKind,
    StoreSource, TimePoint, Timeline,
};
use re_sdk_types::{AsComponents, SerializedComponentColumn};

/// Application id of every fender recording.
pub const APPLICATION_ID: &str = "fender";

/// Name of the simulation timeline (a duration, in seconds; zero is first contact).
pub const TIMELINE: &str = "sim_time";

/// A failure inside the rerun encoder (a bug, not a user error); the caller adds the file name.
pub type EncodeResult<T> = std::result::Result<T, String>;

/// One recording's messages, built in order with reproducible ids.
pub struct RecordingStream {
    store_id: StoreId,
    messages: Vec<LogMsg>,
    next_id: u128,
}

impl RecordingStream {
    /// A recording with id `recording_id` in the `fender` application.
    pub fn new(recording_id: &str) -> Self {
        Self::for_store(StoreId::recording(APPLICATION_ID, recording_id))
    }

    /// A viewer layout (blueprint) with id `blueprint_id` for the `fender` application.
    pub fn blueprint(blueprint_id: &str) -> Self {
        Self::for_store(StoreId::new(
            StoreKind::Blueprint,
            APPLICATION_ID,
            blueprint_id,
        ))
    }

    fn for_store(store_id: StoreId) -> Self {
        let info = StoreInfo::new(store_id.clone(), StoreSource::Other("fender".into()));
        let mut stream = RecordingStream {
            store_id,
            messages: Vec::new(),
            next_id: 1,
        };
        let row_id = stream.next_row_id().as_tuid();
        stream
            .messages
            .push(LogMsg::SetStoreInfo(SetStoreInfo { row_id, info }));
        stream
    }

    fn next_row_id(&mut self) -> RowId {
        self.next_id += 1;
        RowId::from_u128(self.next_id)
    }

    fn next_chunk_id(&mut self) -> ChunkId {
        self.next_id += 1;
        ChunkId::from_u128(self.next_id)
    }

    fn push(&mut self, chunk: Chunk) -> EncodeResult<()> {
        let msg = chunk.to_arrow_msg().map_err(|e| e.to_string())?;
        self.messages
            .push(LogMsg::ArrowMsg(self.store_id.clone(), msg));
        Ok(())
    }

    /// Logs `archetype` at `entity` as static data (valid at every time).
    pub fn log_static(&mut self, entity: &str, archetype: &dyn AsComponents) -> EncodeResult<()> {
        let chunk_id = self.next_chunk_id();
        let row_id = self.next_row_id();
        let chunk = Chunk::builder_with_id(chunk_id, EntityPath::from(entity))
            .with_archetype(row_id, TimePoint::default(), archetype)
            .build()
            .map_err(|e| e.to_string())?;
        self.push(chunk)
    }

    /// Logs `archetype` at `entity` of a blueprint, at step 0 of the `blueprint` timeline the
    /// viewer reads layouts from.
    pub fn log_blueprint(
        &mut self,
        entity: &str,
        archetype: &dyn AsComponents,
    ) -> EncodeResult<()> {
        let chunk_id = self.next_chunk_id();
        let row_id = self.next_row_id();
        let step = TimePoint::default().with(Timeline::new_sequence("blueprint"), 0);
        let chunk = Chunk::builder_with_id(chunk_id, EntityPath::from(entity))
            .with_archetype(row_id, step, archetype)
            .build()
            .map_err(|e| e.to_string())?;
        self.push(chunk)
    }

    /// Ends a blueprint: asks the viewer to use it as the application's default layout.
    pub fn activate_blueprint(&mut self) {
        self.messages.push(LogMsg::BlueprintActivationCommand(
            BlueprintActivationCommand {
                blueprint_id: self.store_id.clone(),
                make_active: true,
                make_default: true,
            },
        ));
    }

    /// Logs one row per entry of `times_s` at `entity` on the `sim_time` timeline. Each column
    /// must hold one batch per time (see the archetypes' `columns`).
    pub fn log_columns(
        &mut self,
        entity: &str,
        times_s: &[f64],
        columns: impl IntoIterator<Item = SerializedComponentColumn>,
    ) -> EncodeResult<()> {
        if times_s.is_empty() {
            return Ok(());
        }
        let chunk_id = self.next_chunk_id();
        let row_ids: Vec<RowId> = (0..times_s.len()).map(|_| self.next_row_id()).collect();
        let time = TimeColumn::new_duration_secs(TIMELINE, times_s.iter().copied());
        let timelines = std::iter::once((*time.timeline().name(), time)).collect();
        let components: ChunkComponents = columns
            .into_iter()
            .map(|column| (column.descriptor, column.list_array))
            .collect();
        let chunk = Chunk::from_native_row_ids(
            chunk_id,
            EntityPath::from(entity),
            Some(true), // row ids come from an increasing counter
            &row_ids,
            timelines,
            components,
        )
        .map_err(|e| e.to_string())?;
        self.push(chunk)
    }
}

fn message_text(e: &dyn std::fmt::Display) -> String {
    e.to_string()
}

/// Encodes recordings as one complete `.rrd` stream: header, every recording's messages, and
/// the footer with one manifest per recording (the index `rerun rrd verify` requires).
///
/// The encoder's own footer is not used: rerun 0.36.3 orders the manifest's schema fields and
/// the footer's manifests by iterating `HashMap`s, so its bytes change from run to run. The same
/// manifests are built here, with schema fields sorted by name (the order rerun's schema hash
/// already uses) and manifests in recording order.
#[allow(unsafe_code)] // the one documented unsafe call: see the SAFETY note inside
pub fn encode_recordings(recordings: Vec<RecordingStream>) -> EncodeResult<Vec<u8>> {
    let options = EncodingOptions::PROTOBUF_COMPRESSED;
    let err = message_text;
    let mut encoder =
        Encoder::new_eager(CrateVersion::LOCAL, options, Vec::new()).map_err(|e| err(&e))?;
    let mut manifests = Vec::new();
    for recording in recordings {
        let mut manifest = RrdManifestBuilder::default();
        for message in &recording.messages {
            let transport = message
                .to_transport(options.compression)
                .map_err(|e| err(&e))?;
            // SAFETY: `transport` was made with the encoder's own compression setting, which is
            // the contract of `append_transport_without_footer`.
            let (span, uncompressed) =
                unsafe { encoder.append_transport_without_footer(&transport) }
                    .map_err(|e| err(&e))?;
            if let LogMsg::ArrowMsg(_, arrow) = message {
                let batch = TryFrom::try_from(&arrow.batch).map_err(|e| err(&e))?;
                manifest
                    .append(&batch, span, uncompressed)
                    .map_err(|e| err(&e))?;
            }
        }
        let mut raw = manifest
            .build(recording.store_id.clone())
            .map_err(|e| err(&e))?;
        let mut fields: Vec<_> = raw.sorbet_schema.fields().iter().cloned().collect();
        fields.sort_by(|a, b| a.name().cmp(b.name()));
        raw.sorbet_schema = Schema::new_with_metadata(fields, raw.sorbet_schema.metadata().clone());
        manifests.push((recording.store_id, raw));
    }
    // With the built-in footer disabled, `finish` writes nothing; the footer is appended below.
    encoder.finish().map_err(|e| err(&e))?;
    let mut bytes = encoder.into_inner().map_err(|e| err(&e))?;

    let mut footer = RrdFooter::default().to_transport(()).map_err(|e| err(&e))?;
    for (store_id, raw) in manifests {
        let single = RrdFooter {
            manifests: std::iter::once((store_id, raw)).collect(),
        };
        let transport = single.to_transport(()).map_err(|e| err(&e))?;
        footer.manifests.extend(transport.manifests);
    }
    let mut footer_bytes = Vec::new();
    footer
        .to_rrd_bytes(&mut footer_bytes)
        .map_err(|e| err(&e))?;
    MessageHeader {
        kind: MessageKind::End,
        len: footer_bytes.len() as u64,
    }
    .to_rrd_bytes(&mut bytes)
    .map_err(|e| err(&e))?;
    let footer_offset = bytes.len() as u64;
    bytes.extend_from_slice(&footer_bytes);
    StreamFooter::from_rrd_footer_bytes(footer_offset, &footer_bytes)
        .to_rrd_bytes(&mut bytes)
        .map_err(|e| err(&e))?;
    Ok(bytes)
}
