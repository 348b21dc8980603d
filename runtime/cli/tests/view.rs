//! `view.html` in a real browser (issue 24): headless Chromium opens the default run's page
//! at a time after first contact; the page must load without errors or requests, and its
//! screenshot must show the bucket tip where the recorded pose puts it and the plots'
//! cursor at that time. Chromium is Debian's `chromium` (`.ci/run` installs it;
//! `EXCAVATOR_CHROMIUM` names another); without it the test says so and passes, unless
//! `CI` is set, when it fails.

use std::path::{Path, PathBuf};
use std::process::Command;

use excavator_model::ReferenceModel;
use excavator_sim::report::view;
use excavator_sim::scenario::{Scenario, simulate};

fn chromium() -> Option<PathBuf> {
    let path = std::env::var_os("EXCAVATOR_CHROMIUM").map_or_else(|| PathBuf::from("/usr/bin/chromium"), PathBuf::from);
    if path.is_file() {
        return Some(path);
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "CI is set and there is no Chromium at {} (apt-get install chromium)",
        path.display()
    );
    eprintln!("skipped: no Chromium at {} (apt-get install chromium, or set EXCAVATOR_CHROMIUM)", path.display());
    None
}

/// Runs headless Chromium on `url` with `args`; its stdout and stderr.
fn headless(chromium: &Path, args: &[&str], url: &str) -> (String, String) {
    let o = Command::new(chromium)
        .args(["--headless", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr", "--virtual-time-budget=3000"])
        // One layout for the DOM and the screenshot: the canvases' places depend on it.
        .args(["--window-size=1280,1000", "--hide-scrollbars"])
        .args(args)
        .arg(url)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", chromium.display()));
    assert!(o.status.success(), "chromium failed: {}", String::from_utf8_lossy(&o.stderr));
    (String::from_utf8_lossy(&o.stdout).into_owned(), String::from_utf8_lossy(&o.stderr).into_owned())
}

/// The value of `data-NAME` on the dumped page's body.
fn body_data<'a>(dom: &'a str, name: &str) -> &'a str {
    let body = &dom[dom.find("<body").unwrap_or_else(|| panic!("no body in {dom}"))..];
    let key = format!("data-{name}=\"");
    let at = body.find(&key).unwrap_or_else(|| panic!("no data-{name} on the body")) + key.len();
    &body[at..at + body[at..].find('"').unwrap_or(0)]
}

fn pair(text: &str) -> (f64, f64) {
    let (a, b) = text.split_once(',').unwrap_or_else(|| panic!("{text:?}"));
    (a.parse().unwrap_or_else(|e| panic!("{e}")), b.parse().unwrap_or_else(|e| panic!("{e}")))
}

/// RGB of the decoded screenshot at (x, y).
struct Shot {
    width: usize,
    height: usize,
    rgb: Vec<u8>,
    channels: usize,
}

impl Shot {
    fn read(path: &Path) -> Shot {
        let decoder = png::Decoder::new(std::fs::File::open(path).unwrap_or_else(|e| panic!("{e}")));
        let mut reader = decoder.read_info().unwrap_or_else(|e| panic!("{e}"));
        let mut rgb = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut rgb).unwrap_or_else(|e| panic!("{e}"));
        Shot { width: info.width as usize, height: info.height as usize, rgb, channels: info.color_type.samples() }
    }

    fn at(&self, x: usize, y: usize) -> [u8; 3] {
        let i = (y * self.width + x) * self.channels;
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// The centroid of the pixels of colour `c` (within `tolerance` per channel) in the box.
    fn centroid(&self, c: [u8; 3], tolerance: u8, from: (usize, usize), to: (usize, usize)) -> Option<(f64, f64)> {
        let (mut sx, mut sy, mut k) = (0.0, 0.0, 0.0);
        for y in from.1..to.1.min(self.height) {
            for x in from.0..to.0.min(self.width) {
                if self.at(x, y).iter().zip(c).all(|(a, b)| a.abs_diff(b) <= tolerance) {
                    (sx, sy, k) = (sx + x as f64, sy + y as f64, k + 1.0);
                }
            }
        }
        (k > 0.0).then(|| (sx / k, sy / k))
    }
}

#[test]
fn the_default_runs_page_draws_the_machine_where_the_recording_puts_it() {
    let Some(chromium) = chromium() else { return };
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("view");
    let _ = std::fs::remove_dir_all(&dir);
    let o = Command::new(env!("CARGO_BIN_EXE_excavator"))
        .args(["simulate", "--no-plots", "--out"])
        .arg(&dir)
        .output()
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let page = dir.join("view.html");
    let html = std::fs::read_to_string(&page).unwrap_or_else(|e| panic!("{e}"));
    assert!(!html.contains("http:") && !html.contains("https:"), "the page names a network address");
    assert!(html.len() < 5_000_000, "{} bytes", html.len());

    // The same run in process, for where the page must draw the machine (the default run
    // is deterministic: the page's data are this recording's).
    let path = excavator_tests::workspace_root().join("machine-specs/pc05.yaml");
    let spec = excavator_spec::load(&path, "pc05.yaml").unwrap_or_else(|d| panic!("{d}")).spec;
    let rec = simulate(&pc05::Pc05, &spec, &Scenario::default(), |_| {}).unwrap_or_else(|e| panic!("{e}"));
    let model = ReferenceModel::new(&spec);
    let contact = excavator_sim::report::metrics::summarize(&rec).transient.map_or(0.0, |t| t.time);
    for time in [contact + 1.5, contact + 5.0] {
        let url = format!("file://{}#t={time:.2}", page.display());
        let time: f64 = format!("{time:.2}").parse().unwrap_or(time);
        let (dom, log) = headless(&chromium, &["--dump-dom"], &url);
        assert_eq!(body_data(&dom, "ready"), "1", "the page did not finish drawing");
        assert_eq!(body_data(&dom, "errors"), "0", "errors on the page: {dom}");
        assert!(!log.contains("CONSOLE"), "console messages: {log}");
        let shot_path = dir.join(format!("shot-{time}.png"));
        let shot_arg = format!("--screenshot={}", shot_path.display());
        headless(&chromium, &[&shot_arg], &url);
        let shot = Shot::read(&shot_path);
        let ((tip_x, tip_y), cursor) = view::drawn_at(&model, &rec, time).unwrap_or_else(|| panic!("no frames"));
        let side = pair(body_data(&dom, "side"));
        let expected = (side.0 + tip_x, side.1 + tip_y);
        let near = |c: (f64, f64)| (c.0 as usize).saturating_sub(30);
        let from = (near(expected), (expected.1 as usize).saturating_sub(30));
        let tip = shot
            .centroid([255, 0, 255], 40, from, (expected.0 as usize + 30, expected.1 as usize + 30))
            .unwrap_or_else(|| panic!("at {time} s: no tip drawn within 30 px of {expected:?}"));
        let miss = ((tip.0 - expected.0).powi(2) + (tip.1 - expected.1).powi(2)).sqrt();
        assert!(miss < 3.0, "at {time} s: the tip is drawn at {tip:?}, the recording puts it at {expected:?}");
        // The first plot's cursor: its green column where the frame's time is.
        let plot = pair(body_data(&dom, "plot"));
        let row = (plot.1 + 75.0) as usize;
        let green = shot
            .centroid([0, 192, 0], 40, ((plot.0 as usize), row), ((plot.0 + view::PLOT_WIDTH) as usize, row + 1))
            .unwrap_or_else(|| panic!("at {time} s: no cursor in the first plot"));
        assert!(
            (green.0 - (plot.0 + cursor)).abs() < 2.5,
            "at {time} s: cursor at {} px, expected {}",
            green.0,
            plot.0 + cursor
        );
        eprintln!("at {time} s: tip drawn {miss:.2} px from the recording's; cursor at x = {:.1} px", green.0);
    }
}

#[test]
fn the_comparisons_page_overlays_the_three_controllers() {
    let Some(chromium) = chromium() else { return };
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("view-compare");
    let _ = std::fs::remove_dir_all(&dir);
    let o = Command::new(env!("CARGO_BIN_EXE_excavator"))
        .args(["compare", "--duration", "4", "--no-plots", "--out"])
        .arg(&dir)
        .output()
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let page = dir.join("compare-dig/view.html");
    let (dom, log) = headless(&chromium, &["--dump-dom"], &format!("file://{}#t=3", page.display()));
    assert_eq!(body_data(&dom, "ready"), "1", "the page did not finish drawing");
    assert_eq!(body_data(&dom, "errors"), "0", "errors on the page: {dom}");
    assert!(!log.contains("CONSOLE"), "console messages: {log}");
    for name in ["impedance", "position", "hybrid"] {
        assert!(dom.contains(&format!(">{name}</option>")), "no {name} to choose in {dom}");
    }
}

#[test]
fn gif_writes_the_seconds_around_first_contact() {
    use image::AnimationDecoder;
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("view-gif");
    let _ = std::fs::remove_dir_all(&dir);
    let o = Command::new(env!("CARGO_BIN_EXE_excavator"))
        .args(["simulate", "--duration", "6", "--no-plots", "--gif", "--out"])
        .arg(&dir)
        .output()
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bytes = std::fs::read(dir.join("view.gif")).unwrap_or_else(|e| panic!("{e}"));
    let decoder = image::codecs::gif::GifDecoder::new(std::io::Cursor::new(bytes)).unwrap_or_else(|e| panic!("{e}"));
    let frames = decoder.into_frames().collect_frames().unwrap_or_else(|e| panic!("{e}"));
    // From 1 s before the first contact (2.57 s) to 3 s after it, at 10 frames a second.
    assert!((38..=42).contains(&frames.len()), "{} frames", frames.len());
    for f in &frames {
        let img = f.buffer();
        assert_eq!(img.dimensions(), excavator_sim::report::animation::SIZE);
        // The tip is magenta; the palette of a GIF frame keeps its hue, not its exact value.
        let tip = |p: &image::Rgba<u8>| p.0[0] > 180 && p.0[2] > 180 && u16::from(p.0[1]) + 50 < u16::from(p.0[0]);
        assert!(img.pixels().any(tip), "a frame without the tip");
    }
    assert_ne!(frames[0].buffer(), frames[frames.len() - 1].buffer(), "the machine does not move");
}
