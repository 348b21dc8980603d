//! The summary of one run, and the comparison of several on the same task, as text tables.

use std::fmt::Write;

use super::metrics::Summary;

const CYLINDERS: [&str; 3] = ["boom", "arm", "bucket"];

fn mm(m: f64) -> String {
    format!("{:.1}", m * 1e3)
}

fn triple(v: [f64; 3], f: impl Fn(f64) -> String) -> String {
    format!("{} / {} / {}", f(v[0]), f(v[1]), f(v[2]))
}

/// Rows of (quantity, unit, value per run).
fn rows(runs: &[&Summary]) -> Vec<(String, &'static str, Vec<String>)> {
    let each = |f: &dyn Fn(&Summary) -> String| runs.iter().map(|s| f(s)).collect::<Vec<_>>();
    let transient = |f: &dyn Fn(&super::metrics::ContactTransient) -> String| {
        runs.iter().map(|s| s.transient.as_ref().map_or_else(|| "no contact".to_string(), f)).collect::<Vec<_>>()
    };
    let kn = |v: f64| format!("{:.2}", v / 1e3);
    let mut rows = vec![
        ("tip error, free motion, RMS".to_string(), "mm", each(&|s| mm(s.free.rms))),
        ("tip error, free motion, max".into(), "mm", each(&|s| mm(s.free.max))),
        (
            "tip error, in the soil, RMS".into(),
            "mm",
            each(&|s| if s.contact.samples > 0 { mm(s.contact.rms) } else { "-".into() }),
        ),
        (
            "tip error, in the soil, max".into(),
            "mm",
            each(&|s| if s.contact.samples > 0 { mm(s.contact.max) } else { "-".into() }),
        ),
        ("first contact".into(), "s", transient(&|t| format!("{:.2}", t.time))),
    ];
    rows.push((
        format!("peak ram force 0.5 s after contact ({})", CYLINDERS.join("/")),
        "kN",
        transient(&|t| triple(t.peak_ram_force, kn)),
    ));
    rows.push((
        "ram force overshoot at contact".into(),
        "%",
        transient(&|t| triple(t.ram_force_overshoot, |v| format!("{v:.0}"))),
    ));
    rows.push((
        "peak joint acceleration after contact".into(),
        "rad/s²",
        transient(&|t| triple(t.peak_joint_acceleration, |v| format!("{v:.2}"))),
    ));
    rows.push((
        "oscillation: RMS of 2 Hz high-passed θ̇".into(),
        "mrad/s",
        transient(&|t| triple(t.oscillation, |v| format!("{:.1}", v * 1e3))),
    ));
    rows.push(("peak soil force F_t".into(), "kN", each(&|s| kn(s.peak_digging_force))));
    rows.push(("payload at the end".into(), "kg", each(&|s| format!("{:.1}", s.payload))));
    rows.push(("peak ram force over the run".into(), "kN", each(&|s| triple(s.peak_ram_force, kn))));
    rows.push(("hydraulic energy (supply − tank)".into(), "kJ", each(&|s| format!("{:.1}", s.hydraulic_energy / 1e3))));
    rows.push(("time with a valve saturated".into(), "s", each(&|s| format!("{:.2}", s.valve_saturation_time))));
    rows.push(("valve voltage RMS".into(), "V", each(&|s| triple(s.valve_rms, |v| format!("{v:.2}")))));
    rows
}

fn render(header: &[String], rows: &[(String, &'static str, Vec<String>)]) -> String {
    let first = rows.iter().map(|r| r.0.chars().count() + r.1.chars().count() + 3).max().unwrap_or(0).max(8);
    let widths: Vec<usize> = (0..header.len())
        .map(|k| rows.iter().map(|r| r.2[k].chars().count()).chain([header[k].chars().count()]).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    let pad = |s: &str, w: usize| format!("{s}{}", " ".repeat(w.saturating_sub(s.chars().count())));
    let _ = write!(out, "{}", pad("", first));
    for (h, w) in header.iter().zip(&widths) {
        let _ = write!(out, "  {}", pad(h, *w));
    }
    out.push('\n');
    for (name, unit, values) in rows {
        let _ = write!(out, "{}", pad(&format!("{name} [{unit}]"), first));
        for (v, w) in values.iter().zip(&widths) {
            let _ = write!(out, "  {}", pad(v, *w));
        }
        out.push('\n');
    }
    out
}

/// One run's summary.
pub fn summary(s: &Summary) -> String {
    render(&["value".to_string()], &rows(&[s]))
}

/// Several runs side by side, each column headed by its name.
pub fn comparison(runs: &[(String, Summary)]) -> String {
    let header: Vec<String> = runs.iter().map(|r| r.0.clone()).collect();
    let summaries: Vec<&Summary> = runs.iter().map(|r| &r.1).collect();
    render(&header, &rows(&summaries))
}
