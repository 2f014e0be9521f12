//! `cuebench analyze cms [--json] [--q "v0,...,v7"]`: the CMS kinematics at one pose (default the
//! neutral pose x̂ of Table 1): head position and orientation in W, the output y = [f; ω] of
//! eq. (6) at rest, the axis limits, and the exact Jacobians of y at rest.

use cuebench::analysis::cms_pose::{cms_pose_report, parse_pose, CmsPoseReport};
use models::cms::{Cms, N_AXES};

#[derive(clap::Args)]
pub struct Args {
    /// Print one JSON object instead of the text report.
    #[arg(long)]
    pub json: bool,
    /// The pose q as eight comma-separated SI values: rail (m), A1..A6 (rad), cabin (rad).
    /// Default: x̂ of Table 1 = "4.45,-1.15,-1.44,1.42,1.51,0.30,-1.51,1.55".
    #[arg(long, allow_hyphen_values = true)]
    pub q: Option<String>,
}

fn print_matrix(title: &str, m: &[[f64; N_AXES]; 6]) {
    println!("{title} (rows fx fy fz wx wy wz; columns rail a1..a6 cabin)");
    for (name, row) in ["fx", "fy", "fz", "wx", "wy", "wz"].iter().zip(m.iter()) {
        let cells: Vec<String> = row.iter().map(|v| format!("{v:>9.4}")).collect();
        println!("  {name} {}", cells.join(" "));
    }
}

fn print_text(r: &CmsPoseReport) {
    let deg = |v: f64| v.to_degrees();
    println!("CMS kinematics at q = {:?}", r.q);
    let [x, y, z] = r.head_position_w;
    println!("head position in W (x rail, z down): [{x:.4}, {y:.4}, {z:.4}] m");
    println!(
        "head height above floor: {:.4} m; axis 1 to head (horizontal): {:.4} m",
        r.head_height, r.axis1_to_head
    );
    let [ro, pi, ya] = r.head_roll_pitch_yaw;
    println!(
        "head orientation (R_WH = Rz·Ry·Rx): roll {:.4}°, pitch {:.4}°, yaw {:.4}°",
        deg(ro),
        deg(pi),
        deg(ya)
    );
    let y = r.y_at_rest;
    println!(
        "y at rest (H): f = [{:.6}, {:.6}, {:.6}] m/s², ω = [{:.6}, {:.6}, {:.6}] rad/s",
        y[0], y[1], y[2], y[3], y[4], y[5]
    );
    println!("axis limits (SI; rail m, others rad):");
    println!(
        "  {:<12} {:>9} {:>9} {:>9} {:>9}",
        "axis", "min", "max", "|vel|", "|acc|"
    );
    let l = &r.limits;
    for (i, name) in r.axes.iter().enumerate() {
        println!(
            "  {:<12} {:>9.4} {:>9.4} {:>9.4} {:>9.4}",
            name, l.position_min[i], l.position_max[i], l.velocity_max[i], l.acceleration_max[i]
        );
    }
    print_matrix("dy/dq at rest", &r.dy_dq);
    print_matrix("dy/dqd at rest", &r.dy_dqd);
    print_matrix("dy/dqdd at rest", &r.dy_dqdd);
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let cms = Cms::default_fixture();
    let q = match &args.q {
        Some(text) => parse_pose(text, cms.limits())?,
        None => cms.neutral(),
    };
    let r = cms_pose_report(&cms, &q);
    // Collision clearance of the cabin (with the person) at this pose, from the URDF's
    // collision shapes (parry3d, the same monitor the plant runs every physics step).
    let clearance = plant::clearance_at_pose(&cms, &q, &plant::CollisionConfig::default())
        .map_err(|e| anyhow::anyhow!("clearance at the pose: {e}"))?;
    if args.json {
        let mut v = serde_json::to_value(&r)?;
        v["clearance"] = serde_json::to_value(&clearance)?;
        println!(
            "{}",
            serde_json::to_string_pretty(&cuebench::json_output::envelope(v, None))?
        );
    } else {
        print_text(&r);
        let m = &clearance.minimum;
        println!(
            "minimum clearance: {:.4} m ({} to {}); configured stop below {} m",
            m.distance_m,
            m.cabin_shape,
            m.other_shape,
            plant::CollisionConfig::default().clearance_stop_m
        );
        for p in &clearance.pairs {
            println!(
                "  {:<28} {:<28} {:>8.4} m",
                p.cabin_shape, p.other_shape, p.distance_m
            );
        }
    }
    Ok(())
}
