//! The signals identification needs, read from a `simulate` CSV: the joint encoders'
//! angles and the chamber pressures and load pins as the sensors read them (the `_meas`
//! columns), at a uniform sample time. Every problem is reported at its line and column.

/// Per sample, one value per cylinder (boom, arm, bucket).
pub type PerCylinder = [f64; 3];

/// A log's measured signals.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct JointLog {
    /// s, uniformly spaced.
    pub time: Vec<f64>,
    /// θ from the encoders, rad.
    pub joint_angles: Vec<PerCylinder>,
    /// P₁, P₂, Pa.
    pub head_pressures: Vec<PerCylinder>,
    pub rod_pressures: Vec<PerCylinder>,
    /// The load pins' rod forces, N.
    pub ram_forces: Vec<PerCylinder>,
}

impl JointLog {
    /// Every sample's sensor readings of a simulated run (at the axis rate, as a machine
    /// that logged every axis sample would have them).
    pub fn from_recording(rec: &crate::run::Recording) -> JointLog {
        let s = &rec.samples;
        JointLog {
            time: s.iter().map(|x| x.time).collect(),
            joint_angles: s.iter().map(|x| x.readings.joint_angles).collect(),
            head_pressures: s.iter().map(|x| x.readings.head_pressures).collect(),
            rod_pressures: s.iter().map(|x| x.readings.rod_pressures).collect(),
            ram_forces: s.iter().map(|x| x.readings.ram_forces).collect(),
        }
    }

    /// The sample time, s.
    pub fn sample_time(&self) -> f64 {
        match self.time.as_slice() {
            [a, b, ..] => b - a,
            _ => 0.0,
        }
    }
}

const CYLINDERS: [&str; 3] = ["boom", "arm", "bucket"];

/// (column name stem, unit) of each signal read.
const SIGNALS: [(&str, &str); 4] =
    [("q_meas", "rad"), ("p_head_meas", "Pa"), ("p_rod_meas", "Pa"), ("ram_force_meas", "N")];

/// Relative jitter of the sample time a log may have (the CSV's time column has four
/// decimals).
const TIME_JITTER: f64 = 0.01;

/// Reads a `simulate` CSV; `name` is how errors name the file.
pub fn read_csv(text: &str, name: &str) -> Result<JointLog, String> {
    let mut lines = text.lines().enumerate();
    let header = match lines.next() {
        Some((_, h)) if !h.trim().is_empty() => h,
        _ => return Err(format!("{name}:1:1: the log is empty (expected a simulate CSV with a header row)")),
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let find = |stem: &str, unit: &str| -> Result<usize, String> {
        let wanted = format!("{stem} [{unit}]");
        names
            .iter()
            .position(|n| *n == wanted)
            .ok_or_else(|| format!("{name}:1:1: no column {wanted:?} (a CSV written by `excavator simulate` has it)"))
    };
    let time = find("time", "s")?;
    let mut columns = [[0usize; 3]; 4];
    for (s, (stem, unit)) in SIGNALS.iter().enumerate() {
        for (i, c) in CYLINDERS.iter().enumerate() {
            columns[s][i] = find(&format!("{stem}_{c}"), unit)?;
        }
    }
    let mut log = JointLog::default();
    for (index, line) in lines {
        let number = index + 1;
        if line.trim().is_empty() {
            continue;
        }
        let fields: Vec<(usize, &str)> = line
            .split(',')
            .scan(1usize, |col, f| {
                let at = *col;
                *col += f.chars().count() + 1;
                Some((at, f))
            })
            .collect();
        if fields.len() != names.len() {
            return Err(format!(
                "{name}:{number}:1: {} fields, the header has {}: a truncated or corrupted row",
                fields.len(),
                names.len()
            ));
        }
        let value = |c: usize| -> Result<f64, String> {
            let (col, text) = fields[c];
            match text.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(format!(
                    "{name}:{number}:{col}: {:?} in column {} is not a finite number",
                    text.trim(),
                    names[c]
                )),
            }
        };
        let t = value(time)?;
        if let (Some(&last), Some(&first)) = (log.time.last(), log.time.first()) {
            let step = if log.time.len() > 1 { log.sample_time() } else { t - last };
            if t <= last || ((t - last) - step).abs() > TIME_JITTER * step.max(1e-9) + 1e-9 {
                return Err(format!(
                    "{name}:{number}:{}: time {t} s after {last} s: identification needs a uniformly sampled log (steps of {step} s from {first} s)",
                    fields[time].0
                ));
            }
        }
        log.time.push(t);
        let read = |s: usize| -> Result<PerCylinder, String> {
            Ok([value(columns[s][0])?, value(columns[s][1])?, value(columns[s][2])?])
        };
        let row = [read(0)?, read(1)?, read(2)?, read(3)?];
        log.joint_angles.push(row[0]);
        log.head_pressures.push(row[1]);
        log.rod_pressures.push(row[2]);
        log.ram_forces.push(row[3]);
    }
    if log.time.is_empty() {
        return Err(format!("{name}:2:1: the log has a header and no samples"));
    }
    Ok(log)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header() -> String {
        let mut h = vec!["time [s]".to_owned(), "phase".to_owned()];
        for (stem, unit) in SIGNALS {
            for c in CYLINDERS {
                h.push(format!("{stem}_{c} [{unit}]"));
            }
        }
        h.join(",")
    }

    fn row(t: f64) -> String {
        format!("{t},free{}", ",1".repeat(12))
    }

    #[test]
    fn a_log_is_read_by_column_name() {
        let text = format!("{}\n{}\n{}\n", header(), row(0.0), row(0.01));
        let log = read_csv(&text, "run.csv").unwrap();
        assert_eq!(log.time, vec![0.0, 0.01]);
        assert_eq!(log.joint_angles[1], [1.0; 3]);
    }

    #[test]
    fn bad_logs_are_refused_at_their_line_and_column() {
        let cases = [
            (String::new(), "run.csv:1:1: the log is empty"),
            ("time [s],phase\n0,free\n".to_owned(), "run.csv:1:1: no column \"q_meas_boom [rad]\""),
            (format!("{}\n", header()), "run.csv:2:1: the log has a header and no samples"),
            (format!("{}\n{}\n0.01,free,1\n", header(), row(0.0)), "run.csv:3:1: 3 fields, the header has 14"),
            (
                format!("{}\n{}\n{}\n", header(), row(0.0), row(0.01).replacen(",1", ",x", 1)),
                "run.csv:3:11: \"x\" in column q_meas_boom [rad]",
            ),
            (
                format!("{}\n{}\n{}\n", header(), row(0.0), row(0.01).replacen(",1", ",NaN", 1)),
                "is not a finite number",
            ),
            (
                format!("{}\n{}\n{}\n{}\n", header(), row(0.0), row(0.01), row(0.05)),
                "run.csv:4:1: time 0.05 s after 0.01 s",
            ),
            (format!("{}\n{}\n{}\n", header(), row(0.0), row(0.0)), "run.csv:3:1: time 0 s after 0 s"),
        ];
        for (text, expected) in cases {
            let e = read_csv(&text, "run.csv").unwrap_err();
            assert!(e.contains(expected), "{e:?} does not contain {expected:?}");
        }
    }
}
