//! The paper's figures from a recording, as PNG and SVG: Fig. 5 (digging responses around
//! the first contact), Fig. 6 (the whole planned digging trajectory), Fig. 7 (arm cylinder
//! tracking and valve voltage, the rotary-cutting figure), Fig. 11 (joint angles) and
//! Fig. 12 (bucket ram force).
//!
//! A figure is data first ([`Figure`]: panels of named series) and drawn second, so that
//! what a figure shows is testable without looking at pixels. Text is drawn with DejaVu
//! Sans compiled in (the `ab_glyph` backend): no system fonts or libraries are needed.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::run::{Recording, Sample};

/// One line of a panel.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    /// References are dashed, measured values solid.
    pub reference: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Equal scales on both axes (a trajectory in the x–z plane).
    pub equal_axes: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// The file stem, e.g. `fig05_digging_contact`.
    pub name: &'static str,
    pub title: String,
    pub panels: Vec<Panel>,
}

/// At most this many points per series are drawn (every k-th sample).
const MAX_POINTS: usize = 2500;

fn stride(n: usize) -> usize {
    n.div_ceil(MAX_POINTS).max(1)
}

fn series(label: &str, samples: &[Sample], reference: bool, f: impl Fn(&Sample) -> (f64, f64)) -> Series {
    let points = samples.iter().step_by(stride(samples.len())).map(f).collect();
    Series { label: label.into(), points, reference }
}

fn time_panel(title: &str, y_label: &str, series: Vec<Series>) -> Panel {
    Panel { title: title.into(), x_label: "time [s]".into(), y_label: y_label.into(), series, equal_axes: false }
}

fn trajectory_panel(samples: &[Sample]) -> Panel {
    Panel {
        title: "bucket tip in the x–z plane".into(),
        x_label: "x₄ [m]".into(),
        y_label: "z₄ [m]".into(),
        series: vec![
            series("planned", samples, true, |s| (s.reference.pose[0], s.reference.pose[1])),
            series("actual", samples, false, |s| (s.tip[0], s.tip[1])),
        ],
        equal_axes: true,
    }
}

fn force_panel(samples: &[Sample]) -> Panel {
    time_panel(
        "bucket ram force and soil load",
        "force [kN]",
        vec![
            series("bucket ram force", samples, false, |s| (s.time, s.ram_forces[2] / 1e3)),
            series("soil F_t", samples, false, |s| (s.time, s.contact.tangential / 1e3)),
            series("soil F_n", samples, false, |s| (s.time, s.contact.normal / 1e3)),
        ],
    )
}

const JOINTS: [&str; 3] = ["boom", "arm", "bucket"];

fn joint_panel(samples: &[Sample], i: usize) -> Panel {
    time_panel(
        &format!("{} joint angle θ{}", JOINTS[i], i + 2),
        "angle [deg]",
        vec![
            series("commanded", samples, true, |s| (s.time, s.joint_reference[i].to_degrees())),
            series("actual", samples, false, |s| (s.time, s.joint_angles[i].to_degrees())),
        ],
    )
}

/// The recording's figures; Fig. 5 only when the tip entered the soil.
pub fn figures(rec: &Recording) -> Vec<Figure> {
    let s = &rec.samples[..];
    let what = format!("{} task, {} control", rec.task, rec.controller.name());
    let mut figures = Vec::new();
    if let Some(k) = s.iter().position(|x| x.contact.depth > 0.0) {
        let before = (1.5 / rec.sample_time).round() as usize;
        let after = (2.5 / rec.sample_time).round() as usize;
        let window = &s[k.saturating_sub(before)..(k + after).min(s.len())];
        figures.push(Figure {
            name: "fig05_digging_contact",
            title: format!("Fig. 5: digging responses at the first contact ({what})"),
            panels: vec![force_panel(window), joint_panel(window, 1), trajectory_panel(window)],
        });
    }
    figures.push(Figure {
        name: "fig06_digging_trajectory",
        title: format!("Fig. 6: responses to the planned trajectory ({what})"),
        panels: vec![force_panel(s), joint_panel(s, 1), trajectory_panel(s)],
    });
    figures.push(Figure {
        name: "fig07_arm_cylinder",
        title: format!("Fig. 7: arm cylinder tracking ({what})"),
        panels: vec![
            time_panel(
                "arm cylinder position",
                "position [m]",
                vec![
                    series("reference y_r", s, true, |x| (x.time, x.cylinder_references[1])),
                    series("actual y", s, false, |x| (x.time, x.cylinder_positions[1])),
                ],
            ),
            time_panel(
                "arm servovalve voltage",
                "voltage [V]",
                vec![series("u", s, false, |x| (x.time, x.valve_voltages[1]))],
            ),
        ],
    });
    figures.push(Figure {
        name: "fig11_joint_angles",
        title: format!("Fig. 11: joint angles ({what})"),
        panels: vec![joint_panel(s, 2), joint_panel(s, 1), joint_panel(s, 0)],
    });
    figures.push(Figure {
        name: "fig12_bucket_ram_force",
        title: format!("Fig. 12: bucket ram force ({what})"),
        panels: vec![time_panel(
            "bucket ram force",
            "force [kN]",
            vec![
                series("reference F_r", s, true, |x| (x.time, x.ram_force_references[2] / 1e3)),
                series("actual F", s, false, |x| (x.time, x.ram_forces[2] / 1e3)),
            ],
        )],
    });
    figures
}

const COLOURS: [RGBColor; 4] =
    [RGBColor(0, 90, 181), RGBColor(220, 50, 32), RGBColor(0, 140, 70), RGBColor(120, 60, 160)];

/// The links and cylinders of a machine drawn in a figure.
const MACHINE_GREY: RGBColor = RGBColor(120, 120, 120);

fn bounds(panel: &Panel) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for (x, y) in panel.series.iter().flat_map(|s| s.points.iter()).filter(|(x, y)| x.is_finite() && y.is_finite()) {
        x0 = x0.min(*x);
        x1 = x1.max(*x);
        y0 = y0.min(*y);
        y1 = y1.max(*y);
    }
    if !x0.is_finite() {
        return ((0.0, 1.0), (0.0, 1.0));
    }
    let pad = |a: f64, b: f64| {
        let m = if b > a { 0.05 * (b - a) } else { 0.5f64.max(a.abs() * 0.05) };
        (a - m, b + m)
    };
    let (mut xr, mut yr) = (pad(x0, x1), pad(y0, y1));
    if panel.equal_axes {
        let (w, h) = (xr.1 - xr.0, yr.1 - yr.0);
        if w > h {
            let c = 0.5 * (yr.0 + yr.1);
            yr = (c - 0.5 * w, c + 0.5 * w);
        } else {
            let c = 0.5 * (xr.0 + xr.1);
            xr = (c - 0.5 * h, c + 0.5 * h);
        }
    }
    (xr, yr)
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let ((x0, x1), (y0, y1)) = bounds(panel);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 15))
        .draw()
        .map_err(err)?;
    for (k, s) in panel.series.iter().enumerate() {
        // A series without a label is a part of a drawn machine: grey, out of the legend.
        let colour = if s.label.is_empty() { MACHINE_GREY } else { COLOURS[k % COLOURS.len()] };
        let style = colour.stroke_width(2);
        let points = s.points.iter().copied().filter(|(x, y)| x.is_finite() && y.is_finite());
        let drawn = if s.reference {
            chart.draw_series(DashedLineSeries::new(points, 8, 5, style)).map_err(err)?
        } else {
            chart.draw_series(LineSeries::new(points, style)).map_err(err)?
        };
        if !s.label.is_empty() {
            drawn.label(s.label.as_str()).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
        }
    }
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 13))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(err)
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, figure: &Figure) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(&figure.title, ("sans-serif", 22)).map_err(err)?;
    let areas = root.split_evenly((figure.panels.len(), 1));
    for (area, panel) in areas.iter().zip(&figure.panels) {
        draw_panel(area, panel)?;
    }
    root.present().map_err(err)
}

/// Registers the compiled-in font (idempotent).
fn register_font() -> Result<(), String> {
    plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
        .map_err(|_| "the compiled-in DejaVu Sans font could not be loaded".to_string())
}

/// Every figure drawn in memory as `(<name>.png, bytes)` and `(<name>.svg, bytes)`: the
/// caller decides where and how they are written (the command line stages them with the
/// rest of a run's files and puts them in place together).
pub fn render(figures: &[Figure]) -> Result<Vec<(String, Vec<u8>)>, String> {
    let mut rendered = Vec::new();
    for f in figures {
        rendered.extend(render_sized(f, (960, 300 * f.panels.len() as u32 + 40))?);
    }
    Ok(rendered)
}

/// One figure at `(w, h)` pixels, as [`render`] draws each.
pub fn render_sized(f: &Figure, (w, h): (u32, u32)) -> Result<Vec<(String, Vec<u8>)>, String> {
    register_font()?;
    let mut rendered = Vec::new();
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    draw(BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area(), f)
        .map_err(|e| format!("{}.png: {e}", f.name))?;
    let mut png = Vec::new();
    image::ImageEncoder::write_image(image::codecs::png::PngEncoder::new(&mut png), &rgb, w, h, image::ColorType::Rgb8)
        .map_err(|e| format!("{}.png: {e}", f.name))?;
    let mut svg = String::new();
    draw(SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area(), f)
        .map_err(|e| format!("{}.svg: {e}", f.name))?;
    rendered.push((format!("{}.png", f.name), png));
    rendered.push((format!("{}.svg", f.name), svg.into_bytes()));
    Ok(rendered)
}

/// Several controllers on one task, overlaid: the tip error over the run, and the bucket
/// ram force and arm joint velocity around the first contact (what the comparison judges).
pub fn comparison_figures(recordings: &[Recording]) -> Vec<Figure> {
    let task = recordings.first().map_or("", |r| r.task);
    let per_run = |f: &dyn Fn(&Recording) -> Series| recordings.iter().map(f).collect::<Vec<_>>();
    let label = |r: &Recording| r.controller.name().to_string();
    let error = per_run(&|r| Series {
        label: label(r),
        ..series("", &r.samples, false, |s| {
            let e = (s.reference.pose[0] - s.tip[0]).hypot(s.reference.pose[1] - s.tip[1]);
            (s.time, e * 1e3)
        })
    });
    let mut figures = vec![Figure {
        name: "compare_tip_error",
        title: format!("Tip position error, {task} task"),
        panels: vec![time_panel("|(x, z)_r − (x, z)|", "error [mm]", error)],
    }];
    // Around the earliest first contact of the runs.
    let contact = recordings.iter().filter_map(|r| r.samples.iter().find(|s| s.contact.depth > 0.0)).map(|s| s.time);
    if let Some(t) = contact.reduce(f64::min) {
        let window = |r: &Recording| -> Vec<Sample> {
            r.samples.iter().filter(|s| s.time >= t - 0.5 && s.time <= t + 1.5).copied().collect()
        };
        let force = per_run(&|r| Series {
            label: label(r),
            ..series("", &window(r), false, |s| (s.time, s.ram_forces[2] / 1e3))
        });
        let velocity = per_run(&|r| Series {
            label: label(r),
            ..series("", &window(r), false, |s| (s.time, s.joint_velocities[1]))
        });
        figures.push(Figure {
            name: "compare_contact",
            title: format!("At the first contact, {task} task"),
            panels: vec![
                time_panel("bucket ram force", "force [kN]", force),
                time_panel("arm joint velocity θ̇₃", "velocity [rad/s]", velocity),
            ],
        });
    }
    figures
}
