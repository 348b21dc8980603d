//! The readable summary `excavator check` prints for a valid spec.

use std::fmt::Write;

use crate::can::{MAX_BUS_LOAD, bus_load, message_bit_rate};
use crate::ir::{BoundaryLayer, CylinderLinkage, Joint, LinkageSource, MachineSpec, round_sig};
use crate::validate::controller::{OBSERVER_SPEED_BAND, poles, slowest_decay};

/// Four significant digits; scientific notation for the very small and very large.
fn n(x: f64) -> String {
    let r = round_sig(x);
    if r != 0.0 && (r.abs() < 1e-3 || r.abs() >= 1e7) { format!("{r:.3e}") } else { format!("{r}") }
}

fn deg(rad: f64) -> f64 {
    (rad.to_degrees() * 10.0).round() / 10.0
}

/// The summary as text, one section after another.
pub fn summary(spec: &MachineSpec) -> String {
    let mut s = String::new();
    // Writing to a String cannot fail.
    let _ = write_summary(&mut s, spec);
    s
}

fn write_summary(s: &mut String, m: &MachineSpec) -> std::fmt::Result {
    writeln!(s, "machine {}: {}", m.name, m.description)?;
    writeln!(s, "  gravity (x, z): [{}, {}] m/s^2", m.gravity[0], m.gravity[1])?;

    let l = &m.linkage;
    match &l.source {
        LinkageSource::Yaml => writeln!(s, "linkage (from the YAML)")?,
        LinkageSource::Urdf { written, .. } => writeln!(s, "linkage (from the URDF {written})")?,
    }
    let total: f64 = l.links.iter().map(|k| k.mass).sum();
    for j in Joint::ALL {
        let g = &l.joints[j.index()];
        let k = &l.links[j.index()];
        writeln!(
            s,
            "  {:<7} joint {:<14} range {:<21} mass {} kg   pitch inertia {} kg m^2",
            j.key(),
            l.joint_names[j.index()],
            format!("[{}, {}] deg", deg(g.lower), deg(g.upper)),
            round_sig(k.mass),
            round_sig(k.pitch_inertia)
        )?;
    }
    writeln!(s, "  tip O4 in the bucket frame: [{}, {}] m; moving mass {} kg", l.tip[0], l.tip[1], round_sig(total))?;
    if let Some(b) = &l.bucket {
        writeln!(s, "  bucket: width {} m, capacity {} m^3", b.width, b.capacity)?;
    }

    writeln!(s, "cylinders")?;
    for c in &m.cylinders {
        let kind = match c.linkage {
            CylinderLinkage::TwoPin { .. } => "two-pin",
            CylinderLinkage::FourBar(_) => "four-bar",
        };
        writeln!(
            s,
            "  {:<7} {:<8} bore {} mm  rod {} mm  A1 {} cm^2  A2 {} cm^2  stroke {} m  retracted {} m  K {} m^3/(s V Pa^0.5){}",
            c.joint.key(),
            kind,
            round_sig(c.bore * 1e3),
            round_sig(c.rod_diameter * 1e3),
            round_sig(c.head_area() * 1e4),
            round_sig(c.annulus_area() * 1e4),
            c.stroke,
            c.retracted_length,
            n(c.valve.flow_gain),
            if c.load_pin { "  load pin" } else { "" }
        )?;
    }

    let h = &m.hydraulics;
    writeln!(
        s,
        "hydraulics: supply {} bar, tank {} bar, relief {} bar, bulk modulus {} GPa, leakage {} m^3/(s Pa)",
        round_sig(h.supply_pressure / 1e5),
        round_sig(h.tank_pressure / 1e5),
        round_sig(h.relief_pressure / 1e5),
        round_sig(h.bulk_modulus / 1e9),
        n(h.internal_leakage)
    )?;

    let c = &m.controller;
    writeln!(
        s,
        "controller: sample time {} ms (outer law), {} ms (observers and cylinder controllers)",
        round_sig(c.sample_time * 1e3),
        round_sig(c.axis_sample_time * 1e3)
    )?;
    let imp = &c.impedance;
    for (i, axis) in ["x4", "z4", "θ_O4"].iter().enumerate() {
        let (mt, bt, kt) = (imp.mass[i][i], imp.damping[i][i], imp.stiffness[i][i]);
        writeln!(
            s,
            "  impedance {axis:<5} M_t {mt}  B_t {bt}  K_t {kt}   ω_n {} rad/s  ζ {}",
            round_sig((kt / mt).sqrt()),
            round_sig(bt / (2.0 * (kt * mt).sqrt()))
        )?;
    }
    let surface = c.hydraulic.surface_poles();
    let observer = c.observer.poles();
    writeln!(
        s,
        "  sliding surface poles {} (c1 = {}, c2 = {})",
        poles(&surface),
        round_sig(c.hydraulic.c1),
        round_sig(c.hydraulic.c2)
    )?;
    match c.hydraulic.boundary_layer {
        BoundaryLayer::Sampled => writeln!(
            s,
            "  switching ρ_sw {} V, fuzzy u_fm {} V, boundary layer sampled (S removed within one sample)",
            c.hydraulic.switching_gain, c.hydraulic.fuzzy_gain
        )?,
        BoundaryLayer::Fixed(phi) => writeln!(
            s,
            "  switching ρ_sw {} V, fuzzy u_fm {} V, boundary layer {} m/s^2",
            c.hydraulic.switching_gain, c.hydraulic.fuzzy_gain, phi
        )?,
    }
    writeln!(
        s,
        "  observer poles {}: {}x the surface's decay rate (Remark 5 band {}-{}x)",
        poles(&observer),
        round_sig(slowest_decay(&observer) / slowest_decay(&surface)),
        OBSERVER_SPEED_BAND.0,
        OBSERVER_SPEED_BAND.1
    )?;

    let pg = &c.position;
    writeln!(
        s,
        "  position baseline: joint computed-torque PD, ω {} rad/s, ζ {}",
        pg.natural_frequency, pg.damping_ratio
    )?;
    let hg = &c.hybrid;
    let axes: Vec<&str> =
        ["x4", "z4", "theta_O4"].iter().zip(hg.force_axes).filter(|(_, on)| *on).map(|(a, _)| *a).collect();
    writeln!(
        s,
        "  hybrid baseline: force control on {} above {} N (release below {} N), k_I {} 1/s, damping {} N s/m",
        axes.join(", "),
        hg.contact_threshold,
        hg.release_threshold,
        hg.force_integral_gain,
        hg.force_damping
    )?;

    let can = &m.can;
    writeln!(
        s,
        "CAN: {} kbit/s, {} messages; the cylinder loops run {}",
        round_sig(can.bitrate / 1e3),
        can.messages.len(),
        match can.axis_loops() {
            crate::ir::AxisLoops::OnTheMachine => "on the machine's axis controllers (the PC sends set-points)",
            crate::ir::AxisLoops::OnThePc => "on the PC (it sends valve voltages)",
        }
    )?;
    for msg in &can.messages {
        writeln!(
            s,
            "  0x{:03X} {:<22} {:>2} bytes every {} ms  {} bit/s",
            msg.id,
            msg.name,
            msg.length,
            round_sig(msg.cycle_time * 1e3),
            round_sig(message_bit_rate(msg))
        )?;
    }
    writeln!(
        s,
        "  bus load {:.1} % (worst-case bit stuffing; limit {} %)",
        100.0 * bus_load(can),
        100.0 * MAX_BUS_LOAD
    )?;
    Ok(())
}
