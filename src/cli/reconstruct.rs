//! `fender reconstruct CASE --max-deformation M`: impact speed and ΔVs from the damage-matched
//! maximum deformation.

use super::tables::{mer_table, summary_table};
use crate::output::Outputs;
use fender_core::bounds::{check_1d, check_extent};
use fender_core::model::reconstruct_with_resistance;
use fender_core::model::{Collision, Resistance, SimOptions};
use fender_core::Case;
use fender_core::Inputs;
use fender_core::Result;
use std::path::PathBuf;

/// Arguments of `reconstruct`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The case file (TOML); its impact speed is ignored.
    pub case: PathBuf,
    /// Maximum deformation from damage matching, m.
    #[arg(long, allow_hyphen_values = true, value_parser = fender_core::limits::parse_max_deformation)]
    pub max_deformation: f64,
    /// Write the JSON result here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Runs `reconstruct`.
pub fn run(args: Args, inputs: &Inputs, outputs: &mut Outputs) -> Result<()> {
    let case = Case::load(inputs, &args.case)?;
    let law = case.law_with(
        inputs,
        super::simulate::recording_restitution(inputs, &case)?,
    )?;
    outputs.check(args.json.as_deref())?;
    let (collision, resistance) = (Collision::from_case(&case), Resistance::from_case(&case));
    check_extent(&args.case, &law, args.max_deformation)?;
    let mut r = reconstruct_with_resistance(
        &collision,
        &resistance,
        &law,
        args.max_deformation,
        &SimOptions::default(),
    )?;
    let unused = case.unused_inputs(false);
    r.simulation.summary.warnings.extend(unused.iter().cloned());
    super::vet_summary(&args.case, &mut r.simulation.summary)?;
    check_1d(
        &args.case,
        &collision.at_speed(r.impact_speed_mps),
        &resistance,
        &law,
        &mut r.simulation.summary,
    )?;
    crate::console::print(format_args!(
        "Impact speed that reaches D_max = {:.1} mm: {:.3} m/s ({:.1} km/h)\n\n",
        args.max_deformation * 1e3,
        r.impact_speed_mps,
        r.impact_speed_mps * 3.6
    ));
    crate::console::print(format_args!(
        "{}",
        summary_table(&case.name, &r.simulation.summary)
    ));
    crate::console::print(format_args!("{}", mer_table(&r.mer)));
    super::say_unused(&unused);
    if let Some(path) = &args.json {
        let mut value = serde_json::to_value(&r.simulation.summary).expect("serialises");
        let map = value.as_object_mut().expect("summary is an object");
        map.insert("impact_speed_mps".into(), r.impact_speed_mps.into());
        map.insert(
            "mer_delta_v_target_mps".into(),
            r.mer.delta_v_target_mps.into(),
        );
        map.insert(
            "mer_delta_v_bullet_mps".into(),
            r.mer.delta_v_bullet_mps.into(),
        );
        map.insert("mer_crush_energy_j".into(), r.mer.crush_energy_j.into());
        super::write_json(
            outputs,
            path,
            &serde_json::to_string_pretty(&value).expect("serialises"),
        )?;
    }
    Ok(())
}
