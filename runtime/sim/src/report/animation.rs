//! `view.gif`: a few seconds of a run around its first contact as an animated GIF (issue
//! 24), for READMEs and issue trackers, where a page cannot be opened. The frames are the
//! side view of `view.html` (the same geometry and transform, at a smaller size), drawn
//! with plotters into memory and encoded with the `image` crate.

use excavator_control::Machine;
use excavator_model::ReferenceModel;
use image::codecs::gif::{GifEncoder, Repeat};
use image::{Delay, Frame, RgbaImage};
use plotters::prelude::*;

use crate::report::csv::decimated;
use crate::report::metrics::summarize;
use crate::report::view::{Transform, frame_points};
use crate::run::{Recording, Sample};

/// The GIF's size, px.
pub const SIZE: (u32, u32) = (480, 320);
/// Seconds before and after the first contact the GIF shows (the run's first seconds
/// without one).
pub const WINDOW: (f64, f64) = (1.0, 3.0);
/// One GIF frame every this many controller samples (10 frames a second at 10 ms).
const EVERY: usize = 10;

/// The GIF's bytes.
pub fn gif(model: &ReferenceModel, rec: &Recording) -> Result<Vec<u8>, String> {
    let frames: Vec<&Sample> = decimated(rec).collect();
    let points: Vec<_> = frames.iter().map(|s| frame_points(model, s)).collect();
    let t = Transform::fitting_points(points.iter().flatten(), (f64::from(SIZE.0), f64::from(SIZE.1)));
    let stroke = model.parameters().cylinders.each_ref().map(|c| c.stroke);
    let fractions = |s: &Sample| [0, 1, 2].map(|i| s.cylinder_positions[i] / stroke[i]);
    let centre = summarize(rec).transient.map_or(WINDOW.0, |c| c.time);
    let (from, to) = (centre - WINDOW.0, centre + WINDOW.1);
    let mut out = Vec::new();
    {
        let mut encoder = GifEncoder::new_with_speed(&mut out, 10);
        encoder.set_repeat(Repeat::Infinite).map_err(|e| format!("the GIF: {e}"))?;
        for (k, s) in frames.iter().enumerate().step_by(EVERY) {
            if s.time < from || s.time > to {
                continue;
            }
            let rgba = draw_frame(&t, &points[k], &points[..=k], &fractions(s))?;
            let delay = Delay::from_numer_denom_ms((EVERY as f64 * rec.controller_sample_time * 1e3).round() as u32, 1);
            encoder.encode_frame(Frame::from_parts(rgba, 0, 0, delay)).map_err(|e| format!("the GIF: {e}"))?;
        }
    }
    Ok(out)
}

/// One frame: the ground and soil, the tip's path so far, the links, the cylinders (red
/// within 5 % of an end stop) and the tip.
fn draw_frame(
    t: &Transform,
    p: &[excavator_model::planar::Point],
    so_far: &[Vec<excavator_model::planar::Point>],
    stroke_fraction: &[f64; 3],
) -> Result<RgbaImage, String> {
    let (w, h) = SIZE;
    let mut rgb = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        let px = |q: &excavator_model::planar::Point| {
            let (x, y) = t.pixel(q[0], q[1]);
            (x.round() as i32, y.round() as i32)
        };
        let fail = |e: DrawingAreaErrorKind<_>| format!("a GIF frame: {e:?}");
        let ground = t.pixel(0.0, 0.0).1.round() as i32;
        root.draw(&Rectangle::new([(0, ground), (w as i32, h as i32)], RGBColor(239, 230, 210).filled()))
            .map_err(fail)?;
        root.draw(&PathElement::new(vec![(0, ground), (w as i32, ground)], RGBColor(138, 117, 80))).map_err(fail)?;
        let path: Vec<(i32, i32)> = so_far.iter().map(|f| px(&f[3])).collect();
        root.draw(&PathElement::new(path, RGBColor(106, 143, 208))).map_err(fail)?;
        let line = |a: usize, b: usize, width: u32, colour: RGBColor| {
            root.draw(&PathElement::new(vec![px(&p[a]), px(&p[b])], colour.stroke_width(width))).map_err(fail)
        };
        for k in 0..3 {
            line(k, k + 1, 5, RGBColor(240, 160, 32))?;
        }
        for (c, &fraction) in stroke_fraction.iter().enumerate() {
            let colour = if !(0.05..=0.95).contains(&fraction) { RGBColor(208, 32, 32) } else { RGBColor(85, 85, 85) };
            line(4 + 2 * c, 5 + 2 * c, 4, colour)?;
        }
        line(9, 10, 2, RGBColor(85, 85, 85))?;
        line(10, 11, 2, RGBColor(85, 85, 85))?;
        root.draw(&Circle::new(px(&p[3]), 4, RGBColor(255, 0, 255).filled())).map_err(fail)?;
        root.present().map_err(fail)?;
    }
    let rgba: Vec<u8> = rgb.chunks(3).flat_map(|c| [c[0], c[1], c[2], 255]).collect();
    RgbaImage::from_raw(w, h, rgba).ok_or_else(|| "a GIF frame of the wrong size".to_owned())
}
