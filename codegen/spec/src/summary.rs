//! The readable summary `excavator check` prints for a valid spec.

use std::fmt::Write;

use crate::can::{MAX_BUS_LOAD, bus_load, message_bit_rate};
use crate::fmt::{faithful, number as n, pair};
use crate::ir::{BoundaryLayer, CylinderLinkage, Joint, LinkageSource, MachineSpec};
use crate::validate::controller::{OBSERVER_SPEED_BAND, poles, slowest_decay, speed_ratio};

/// An angle in degrees, to four significant digits like every other number rather than
/// to one decimal: the kinematic margins and the diagnostics print the same limits so,
/// and a limit written as `-118.23 deg` or `-0.4532` (rad) then reads alike in each.
fn deg(rad: f64) -> String {
    n(rad.to_degrees())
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
    writeln!(s, "  gravity (x, z): [{}, {}] m/s^2", n(m.gravity[0]), n(m.gravity[1]))?;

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
            n(k.mass),
            n(k.pitch_inertia)
        )?;
    }
    writeln!(s, "  tip O4 in the bucket frame: [{}, {}] m; moving mass {} kg", n(l.tip[0]), n(l.tip[1]), n(total))?;
    if let Some(b) = &l.bucket {
        writeln!(s, "  bucket: width {} m, capacity {} m^3", n(b.width), n(b.capacity))?;
    }

    writeln!(s, "cylinders")?;
    for c in &m.cylinders {
        let kind = match c.linkage {
            CylinderLinkage::TwoPin { .. } => "two-pin",
            CylinderLinkage::FourBar(_) => "four-bar",
        };
        // The retracted length exceeds the stroke: printed so that it reads as longer.
        let (stroke, retracted) = pair(c.stroke, c.retracted_length);
        writeln!(
            s,
            "  {:<7} {:<8} bore {} mm  rod {} mm  A1 {} cm^2  A2 {} cm^2  stroke {} m  retracted {} m  K {} m^3/(s V Pa^0.5){}",
            c.joint.key(),
            kind,
            n(c.bore * 1e3),
            n(c.rod_diameter * 1e3),
            n(c.head_area() * 1e4),
            n(c.annulus_area() * 1e4),
            stroke,
            retracted,
            n(c.valve.flow_gain),
            if c.load_pin { "  load pin" } else { "" }
        )?;
    }

    let h = &m.hydraulics;
    // Tank below supply, relief at or above it: printed so that they read so.
    let [supply, tank, relief] =
        faithful([h.supply_pressure / 1e5, h.tank_pressure / 1e5, h.relief_pressure / 1e5], |[s, t, r]| {
            t < s && r >= s && (r > s) == (h.relief_pressure > h.supply_pressure)
        });
    writeln!(
        s,
        "hydraulics: supply {} bar, tank {} bar, relief {} bar, bulk modulus {} GPa, leakage {} m^3/(s Pa)",
        supply,
        tank,
        relief,
        n(h.bulk_modulus / 1e9),
        n(h.internal_leakage)
    )?;

    let c = &m.controller;
    writeln!(
        s,
        "controller: sample time {} ms (outer law), {} ms (observers and cylinder controllers)",
        n(c.sample_time * 1e3),
        n(c.axis_sample_time * 1e3)
    )?;
    let imp = &c.impedance;
    for (i, axis) in ["x4", "z4", "θ_O4"].iter().enumerate() {
        let (mt, bt, kt) = (imp.mass[i][i], imp.damping[i][i], imp.stiffness[i][i]);
        writeln!(
            s,
            "  impedance {axis:<5} M_t {}  B_t {}  K_t {}   ω_n {} rad/s  ζ {}",
            n(mt),
            n(bt),
            n(kt),
            n((kt / mt).sqrt()),
            n(bt / (2.0 * (kt * mt).sqrt()))
        )?;
    }
    let surface = c.hydraulic.surface_poles();
    let observer = c.observer.poles();
    writeln!(
        s,
        "  sliding surface poles {} (c1 = {}, c2 = {})",
        poles(&surface),
        n(c.hydraulic.c1),
        n(c.hydraulic.c2)
    )?;
    match c.hydraulic.boundary_layer {
        BoundaryLayer::Sampled => writeln!(
            s,
            "  switching ρ_sw {} V, fuzzy u_fm {} V, boundary layer sampled (S removed within one sample)",
            n(c.hydraulic.switching_gain),
            n(c.hydraulic.fuzzy_gain)
        )?,
        BoundaryLayer::Fixed(phi) => writeln!(
            s,
            "  switching ρ_sw {} V, fuzzy u_fm {} V, boundary layer {} m/s^2",
            n(c.hydraulic.switching_gain),
            n(c.hydraulic.fuzzy_gain),
            n(phi)
        )?,
    }
    writeln!(
        s,
        "  observer poles {}: {}x the surface's decay rate (Remark 5 band {}-{}x)",
        poles(&observer),
        speed_ratio(slowest_decay(&observer) / slowest_decay(&surface)),
        n(OBSERVER_SPEED_BAND.0),
        n(OBSERVER_SPEED_BAND.1)
    )?;

    let pg = &c.position;
    writeln!(
        s,
        "  position baseline: joint computed-torque PD, ω {} rad/s, ζ {}",
        n(pg.natural_frequency),
        n(pg.damping_ratio)
    )?;
    let hg = &c.hybrid;
    let (contact, release) = pair(hg.contact_threshold, hg.release_threshold);
    let axes: Vec<&str> =
        ["x4", "z4", "theta_O4"].iter().zip(hg.force_axes).filter(|(_, on)| *on).map(|(a, _)| *a).collect();
    writeln!(
        s,
        "  hybrid baseline: force control on {} above {} N (release below {} N), k_I {} 1/s, damping {} N s/m",
        axes.join(", "),
        contact,
        release,
        n(hg.force_integral_gain),
        n(hg.force_damping)
    )?;

    let can = &m.can;
    writeln!(
        s,
        "CAN: {} kbit/s, {} messages; the cylinder loops run {}",
        n(can.bitrate / 1e3),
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
            n(msg.cycle_time * 1e3),
            n(message_bit_rate(msg))
        )?;
    }
    let (load, limit) = pair(100.0 * bus_load(can), 100.0 * MAX_BUS_LOAD);
    writeln!(s, "  bus load {load} % (worst-case bit stuffing; limit {limit} %)")?;
    Ok(())
}
