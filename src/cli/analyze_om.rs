//! `cuebench analyze om`: the oscillation model per axis (paper Table 2 as corrected in
//! DESIGN.md §4): poles and zeros as [ζ, ω], DC gain, and the ZOH-discretised matrices at --dt.

use cuebench::analysis::om_discretisation::om_axis_reports;
use models::oscillation::SecondOrder;

#[derive(clap::Args)]
pub struct Args {
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
    /// Discretisation step, s (the MPMCA cycle).
    #[arg(long, default_value_t = 0.012)]
    dt: f64,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let reports = om_axis_reports(args.dt)?;
    if args.json {
        println!("{}", cuebench::json_output::to_text(&reports, None)?);
        return Ok(());
    }
    let pairs = |v: &[SecondOrder]| {
        v.iter()
            .map(|p| format!("[{:.4}, {:.3}]", p.zeta, p.omega))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let matrix = |m: &[Vec<f64>]| {
        m.iter()
            .map(|r| {
                r.iter()
                    .map(|v| format!("{v:>14.9}"))
                    .collect::<Vec<_>>()
                    .join(" ")
            })
            .collect::<Vec<_>>()
            .join("\n           ")
    };
    for r in &reports {
        println!("axis f{}  (ZOH at dt = {} s)", r.axis, r.dt_s);
        println!("  zeros [ζ̄, ω̄]: {}", pairs(&r.zeros));
        println!("  poles [ζ, ω]: {}", pairs(&r.poles));
        println!(
            "  DC gain: {:.12} (discrete {:.12})",
            r.dc_gain, r.discrete_dc_gain
        );
        println!("  Φ      = {}", matrix(&r.phi));
        println!("  Γ      = {}", matrix(&r.gamma));
        println!("  C      = {}", matrix(&r.c));
        println!("  D      = {}", matrix(&r.d));
        println!("  H(z) num {:?}", r.discrete_num_z);
        println!("       den {:?}", r.discrete_den_z);
    }
    Ok(())
}
