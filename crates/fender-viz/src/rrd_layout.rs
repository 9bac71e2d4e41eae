//! The viewer layout (a rerun blueprint) written into every `.rrd`: the 3-D replay and the F-D
//! plane on the left, one time-series view per quantity on the right in which the recording's
//! channels overlay the model's. Ids are fixed, so files stay byte-reproducible (the SDK's
//! blueprint API draws random view ids).

use super::rrd_stream::{EncodeResult, RecordingStream};
use super::series::Quantity;
use re_sdk_types::blueprint::archetypes::{
    ContainerBlueprint, ViewBlueprint, ViewContents, ViewportBlueprint,
};
use re_sdk_types::blueprint::components::{
    ColumnShare, ContainerKind, IncludedContent, QueryExpression, RootContainer, RowShare,
    ViewClass,
};
use re_sdk_types::components::Name;
use re_sdk_types::datatypes::{Float32, Uuid};

/// Id of the blueprint store.
pub const LAYOUT_ID: &str = "fender-layout";

/// A view to place: class, title, origin and content queries.
struct ViewSpec {
    class: &'static str,
    title: String,
    origin: &'static str,
    contents: Vec<String>,
}

/// The fixed id of the `k`-th view or container.
fn layout_uuid(k: u8) -> Uuid {
    let mut bytes = [0u8; 16];
    bytes[6] = 0x40; // version 4 layout, so the id parses as an ordinary UUID
    bytes[8] = 0x80;
    bytes[15] = k;
    Uuid { bytes }
}

/// The hyphenated text form of a UUID, as the viewer writes it in entity paths.
fn uuid_text(id: &Uuid) -> String {
    let hex: String = id.bytes.iter().map(|b| format!("{b:02x}")).collect();
    format!(
        "{}-{}-{}-{}-{}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// The blueprint: left column replay and F-D plane; right column the quantities (and the
/// diagnosis text when `with_diagnosis`).
pub fn layout(with_diagnosis: bool) -> EncodeResult<RecordingStream> {
    let mut bp = RecordingStream::blueprint(LAYOUT_ID);
    let mut next_id = 0u8;
    let mut new_id = || {
        next_id += 1;
        layout_uuid(next_id)
    };
    let left = vec![
        ViewSpec {
            class: "3D",
            title: "replay".into(),
            origin: "/world",
            contents: vec!["+ $origin/**".into()],
        },
        ViewSpec {
            class: "2D",
            title: "F-D plane (x: cm, y: -kN)".into(),
            origin: "/fd",
            contents: vec!["+ $origin/**".into()],
        },
    ];
    let mut right: Vec<ViewSpec> = Quantity::ALL
        .iter()
        .map(|q| ViewSpec {
            class: "TimeSeries",
            title: q.title(),
            origin: "/",
            contents: vec![
                format!("+ /plots/{}/**", q.entity()),
                format!("+ /recording/{}/**", q.entity()),
            ],
        })
        .collect();
    if with_diagnosis {
        right.push(ViewSpec {
            class: "TextDocument",
            title: "diagnosis".into(),
            origin: "/recording/diagnosis",
            contents: vec!["+ $origin".into()],
        });
    }
    let mut columns = Vec::new();
    for (views, shares) in [(left, vec![2.0, 1.0]), (right, Vec::new())] {
        let mut children = Vec::new();
        for view in views {
            let id = new_id();
            let path = format!("view/{}", uuid_text(&id));
            bp.log_blueprint(
                &format!("{path}/ViewContents"),
                &ViewContents::new(view.contents.into_iter().map(|q| QueryExpression(q.into()))),
            )?;
            bp.log_blueprint(
                &path,
                &ViewBlueprint::new(ViewClass(view.class.into()))
                    .with_display_name(Name(view.title.into()))
                    .with_space_origin(view.origin),
            )?;
            children.push(IncludedContent(path.into()));
        }
        let id = new_id();
        let path = format!("container/{}", uuid_text(&id));
        let mut column = ContainerBlueprint::new(ContainerKind::Vertical).with_contents(children);
        if !shares.is_empty() {
            column = column.with_row_shares(shares.into_iter().map(|s| RowShare(Float32(s))));
        }
        bp.log_blueprint(&path, &column)?;
        columns.push(IncludedContent(path.into()));
    }
    let root = new_id();
    bp.log_blueprint(
        &format!("container/{}", uuid_text(&root)),
        &ContainerBlueprint::new(ContainerKind::Horizontal)
            .with_contents(columns)
            .with_col_shares([ColumnShare(Float32(1.0)), ColumnShare(Float32(1.0))]),
    )?;
    bp.log_blueprint(
        "viewport",
        &ViewportBlueprint::new().with_root_container(RootContainer(root)),
    )?;
    bp.activate_blueprint();
    Ok(bp)
}
