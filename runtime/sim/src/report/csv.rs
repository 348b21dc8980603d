//! A recording as a CSV time series: a header row of `name [unit]` columns, then one row
//! per controller sample (the axis-rate recording decimated to the outer law's rate, the
//! rate at which the PC05's PC logged).

use std::io::{self, Write};

use crate::run::{Recording, Sample};
use crate::tasks::Phase;

const CYLINDERS: [&str; 3] = ["boom", "arm", "bucket"];

/// One column: its name, its unit and how a sample gives its value.
struct Column {
    name: String,
    unit: &'static str,
    value: Box<dyn Fn(&Sample) -> f64>,
}

fn column(name: impl Into<String>, unit: &'static str, value: impl Fn(&Sample) -> f64 + 'static) -> Column {
    Column { name: name.into(), unit, value: Box::new(value) }
}

/// A column per cylinder (or joint) with the cylinder's name as a suffix.
fn per_cylinder(
    columns: &mut Vec<Column>,
    name: &str,
    unit: &'static str,
    value: impl Fn(&Sample, usize) -> f64 + Copy + 'static,
) {
    for (i, c) in CYLINDERS.iter().enumerate() {
        columns.push(column(format!("{name}_{c}"), unit, move |s| value(s, i)));
    }
}

fn columns() -> Vec<Column> {
    let mut c = vec![
        column("x_ref", "m", |s| s.reference.pose[0]),
        column("z_ref", "m", |s| s.reference.pose[1]),
        column("theta_ref", "rad", |s| s.reference.pose[2]),
        column("x", "m", |s| s.tip[0]),
        column("z", "m", |s| s.tip[1]),
        column("theta", "rad", |s| s.tip[2]),
        column("force_ref_x", "N", |s| s.reference.force[0]),
        column("force_ref_z", "N", |s| s.reference.force[1]),
    ];
    per_cylinder(&mut c, "q_ref", "rad", |s, i| s.joint_reference[i]);
    per_cylinder(&mut c, "q", "rad", |s, i| s.joint_angles[i]);
    per_cylinder(&mut c, "qd", "rad/s", |s, i| s.joint_velocities[i]);
    per_cylinder(&mut c, "y_ref", "m", |s, i| s.cylinder_references[i]);
    per_cylinder(&mut c, "y", "m", |s, i| s.cylinder_positions[i]);
    per_cylinder(&mut c, "v", "m/s", |s, i| s.cylinder_velocities[i]);
    per_cylinder(&mut c, "v_hat", "m/s", |s, i| s.velocity_estimates[i]);
    per_cylinder(&mut c, "ram_force_ref", "N", |s, i| s.ram_force_references[i]);
    per_cylinder(&mut c, "ram_force", "N", |s, i| s.ram_forces[i]);
    per_cylinder(&mut c, "load_force_hat", "N", |s, i| s.load_force_estimates[i]);
    per_cylinder(&mut c, "p_head", "Pa", |s, i| s.head_pressures[i]);
    per_cylinder(&mut c, "p_rod", "Pa", |s, i| s.rod_pressures[i]);
    per_cylinder(&mut c, "q_meas", "rad", |s, i| s.readings.joint_angles[i]);
    per_cylinder(&mut c, "ram_force_meas", "N", |s, i| s.readings.ram_forces[i]);
    per_cylinder(&mut c, "p_head_meas", "Pa", |s, i| s.readings.head_pressures[i]);
    per_cylinder(&mut c, "p_rod_meas", "Pa", |s, i| s.readings.rod_pressures[i]);
    per_cylinder(&mut c, "u", "V", |s, i| s.valve_voltages[i]);
    per_cylinder(&mut c, "cylinder_surface", "m/s^2", |s, i| s.cylinder_surfaces[i]);
    c.extend([
        column("sliding_x", "m/s", |s| s.sliding[0]),
        column("sliding_z", "m/s", |s| s.sliding[1]),
        column("sliding_theta", "rad/s", |s| s.sliding[2]),
        column("tip_force_hat_x", "N", |s| s.tip_force_estimate[0]),
        column("tip_force_hat_z", "N", |s| s.tip_force_estimate[1]),
        column("tip_moment_hat", "N m", |s| s.tip_force_estimate[2]),
        column("soil_tangential", "N", |s| s.contact.tangential),
        column("soil_normal", "N", |s| s.contact.normal),
        column("depth", "m", |s| s.contact.depth),
        column("payload", "kg", |s| s.payload),
        column("payload_hat", "kg", |s| s.payload_estimate),
        column("hydraulic_energy", "J", |s| s.supply_energy),
    ]);
    c
}

fn phase_name(p: Phase) -> &'static str {
    match p {
        Phase::Free => "free",
        Phase::Digging => "digging",
        Phase::Dumping => "dumping",
    }
}

/// The recording's samples at the controller's sample time.
pub fn decimated(rec: &Recording) -> impl Iterator<Item = &Sample> {
    let every = (rec.controller_sample_time / rec.sample_time).round().max(1.0) as usize;
    rec.samples.iter().step_by(every)
}

/// Writes the time series; returns the number of data rows.
pub fn write(rec: &Recording, out: &mut impl Write) -> io::Result<usize> {
    let columns = columns();
    write!(out, "time [s],phase")?;
    for c in &columns {
        write!(out, ",{} [{}]", c.name, c.unit)?;
    }
    writeln!(out)?;
    let mut rows = 0;
    for s in decimated(rec) {
        write!(out, "{:.4},{}", s.time, phase_name(s.phase))?;
        for c in &columns {
            // Shortest round-trip representation: nothing is lost.
            write!(out, ",{}", (c.value)(s))?;
        }
        writeln!(out)?;
        rows += 1;
    }
    Ok(rows)
}
