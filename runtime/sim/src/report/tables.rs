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

/// What a figure computed over no samples shows: never a 0 that looks measured.
pub const NO_SAMPLES: &str = "n/a";

/// `f` of a tracking statistic, or [`NO_SAMPLES`] when the phase had no samples.
fn tracked(t: &super::metrics::Tracking, f: impl Fn(&super::metrics::Tracking) -> f64) -> String {
    if t.samples > 0 { mm(f(t)) } else { NO_SAMPLES.into() }
}

/// Rows of (quantity, unit, value per run).
fn rows(runs: &[&Summary]) -> Vec<(String, &'static str, Vec<String>)> {
    // A run without samples has no figures at all.
    let each = |f: &dyn Fn(&Summary) -> String| {
        runs.iter().map(|s| if s.samples > 0 { f(s) } else { NO_SAMPLES.to_string() }).collect::<Vec<_>>()
    };
    let transient = |f: &dyn Fn(&super::metrics::ContactTransient) -> String| {
        runs.iter()
            .map(|s| match (&s.transient, s.samples) {
                (_, 0) => NO_SAMPLES.to_string(),
                (None, _) => "no contact".to_string(),
                (Some(t), _) => f(t),
            })
            .collect::<Vec<_>>()
    };
    let kn = |v: f64| format!("{:.2}", v / 1e3);
    let mut rows = vec![
        ("tip error, free motion, RMS".to_string(), "mm", each(&|s| tracked(&s.free, |t| t.rms))),
        ("tip error, free motion, max".into(), "mm", each(&|s| tracked(&s.free, |t| t.max))),
        ("tip error, in the soil, RMS".into(), "mm", each(&|s| tracked(&s.contact, |t| t.rms))),
        ("tip error, in the soil, max".into(), "mm", each(&|s| tracked(&s.contact, |t| t.max))),
        ("first contact".into(), "s", transient(&|t| format!("{:.2}", t.time))),
    ];
    rows.push((
        format!("peak ram force 0.5 s after contact ({})", CYLINDERS.join("/")),
        "kN",
        transient(&|t| triple(t.peak_ram_force, kn)),
    ));
    // The overshoot is against the force settled in the window after: a run that ends
    // first has none to measure it against.
    rows.push((
        "ram force overshoot at contact".into(),
        "%",
        transient(&|t| {
            if t.settle_samples > 0 { triple(t.ram_force_overshoot, |v| format!("{v:.0}")) } else { NO_SAMPLES.into() }
        }),
    ));
    rows.push((
        "peak joint acceleration after contact".into(),
        "rad/s²",
        transient(&|t| {
            if t.acceleration_samples > 0 {
                triple(t.peak_joint_acceleration, |v| format!("{v:.2}"))
            } else {
                NO_SAMPLES.into()
            }
        }),
    ));
    rows.push((
        "oscillation: RMS of 2 Hz high-passed θ̇".into(),
        "mrad/s",
        transient(&|t| triple(t.oscillation, |v| format!("{:.1}", v * 1e3))),
    ));
    rows.push(("peak soil force F_t".into(), "kN", each(&|s| kn(s.peak_digging_force))));
    rows.push(("payload at the end".into(), "kg", each(&|s| format!("{:.1}", s.payload))));
    rows.push((
        "payload at the end as the controller estimates it".into(),
        "kg",
        each(&|s| format!("{:.1}", s.payload_estimate)),
    ));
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::metrics::{ContactTransient, Tracking};

    fn row<'a>(table: &'a str, name: &str) -> &'a str {
        table.lines().find(|l| l.starts_with(name)).unwrap_or_default().trim_end()
    }

    /// Class 8 (summaries never mislead) of issue 18: a figure over no samples is "n/a",
    /// never a 0.0 that reads as measured.
    #[test]
    fn summaries_a_metric_without_samples_is_n_a() {
        // No free motion after the first second (a run under 1 s, or a bucket that sank).
        let s = Summary {
            samples: 500,
            contact: Tracking { rms: 0.01, max: 0.02, samples: 500 },
            transient: Some(ContactTransient { window_samples: 1, ..ContactTransient::default() }),
            ..Summary::default()
        };
        let table = summary(&s);
        assert!(row(&table, "tip error, free motion, RMS [mm]").ends_with("  n/a"), "{table}");
        assert!(row(&table, "tip error, free motion, max [mm]").ends_with("  n/a"), "{table}");
        assert!(row(&table, "tip error, in the soil, RMS [mm]").ends_with("  10.0"), "{table}");
        // Contact in the last samples: no settled force to measure the overshoot against.
        assert!(row(&table, "ram force overshoot at contact [%]").ends_with("  n/a"), "{table}");
        assert!(row(&table, "peak joint acceleration after contact").ends_with("  n/a"), "{table}");
        // A run of no samples has no figures at all.
        let table = summary(&Summary::default());
        for line in table.lines().skip(1) {
            assert!(line.trim_end().ends_with("n/a"), "{line}");
        }
        assert!(!table.contains("0.0"), "{table}");
    }
}
