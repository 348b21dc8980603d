//! Class 6, logs and replay: time that goes backwards is counted and sorted (never a log
//! collapsed into one row), hex fields are strict, and a log of several interfaces is
//! replayed one interface at a time.

use crate::harness::{Case, Ran, run_class};

fn replay(name: &str, log: &str) -> Case {
    Case::new(name, &["replay", "{dir}/x.log", "--out", "{dir}/replay", "--no-plots"]).file("x.log", log)
}

fn replay_with(name: &str, log: &str, extra: &[&str]) -> Case {
    let mut case = replay(name, log);
    case.args.extend(extra.iter().map(|s| (*s).to_owned()));
    case
}

/// The times of replay.csv's rows, s.
fn times(ran: &Ran) -> Result<Vec<f64>, String> {
    let csv = std::fs::read_to_string(ran.dir.join("replay/replay.csv")).map_err(|e| e.to_string())?;
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap_or_default().parse::<f64>().map_err(|e| format!("{e}: {l}")))
        .collect()
}

/// The CSV's rows are in time order, one per instant, from 0.
fn rising(ran: &Ran) -> Result<(), String> {
    let t = times(ran)?;
    if t.first() != Some(&0.0) || t.windows(2).any(|w| w[1] <= w[0]) {
        return Err(format!("rows not one per instant in time order from 0: {t:?}"));
    }
    Ok(())
}

fn three_rows(ran: &Ran) -> Result<(), String> {
    rising(ran)?;
    let n = times(ran)?.len();
    if n == 3 { Ok(()) } else { Err(format!("{n} rows, expected 3")) }
}

fn reversed(n: usize) -> String {
    (0..n).rev().map(|k| format!("(1.{:06}) can0 200#0{}\n", k * 10_000, k % 2)).collect()
}

pub fn cases() -> Vec<Case> {
    let two = "(1.000000) can0 200#01\n(1.000000) can1 200#00\n(1.010000) can0 200#00\n(1.020000) can1 200#01\n";
    let mut cases = vec![
        // Time that goes backwards: sorted, counted, said.
        replay("reversed-log", &reversed(3))
            .exit(0)
            .stdout_has("3 rows decoded")
            .stdout_has("2 frames out of time order (sorted)")
            .stderr_has("{dir}/x.log:2: note: 2 frames are earlier than a frame before them")
            .may_create("replay/*")
            .check(three_rows),
        replay("reversed-long-log", &reversed(90))
            .exit(0)
            .stdout_has("90 rows decoded")
            .stdout_has("89 frames out of time order (sorted)")
            .may_create("replay/*")
            .check(rising),
        replay("one-frame-back", "(1.000000) can0 200#01\n(1.020000) can0 200#00\n(1.010000) can0 200#01\n")
            .exit(0)
            .stdout_has("1 frames out of time order")
            .stderr_has("{dir}/x.log:3: note: 1 frame is earlier than a frame before it (this one at 1.010000 s, line 2 at 1.020000 s)")
            .may_create("replay/*")
            .check(three_rows),
        replay(
            "spliced-logs",
            "(5.000000) can0 200#01\n(5.010000) can0 200#00\n(1.000000) can0 200#01\n(1.010000) can0 200#00\n",
        )
        .exit(0)
        .stdout_has("2 frames out of time order (sorted)")
        .stdout_has("4 rows decoded")
        .may_create("replay/*")
        .check(rising),
        replay("same-instant-twice", "(1.000000) can0 200#01\n(1.000000) can0 200#00\n(1.010000) can0 200#01\n")
            .exit(0)
            .stdout_has("2 rows decoded")
            .may_create("replay/*"),
        replay("in-order-says-nothing", "(1.000000) can0 200#01\n(1.010000) can0 200#00\n")
            .exit(0)
            .stdout_has("0 malformed lines, 0 frames not used\n")
            .may_create("replay/*"),
        // Several interfaces: refused without a choice, nothing written.
        replay("two-interfaces", two)
            .exit(2)
            .stderr_has("the log has frames from 2 interfaces: can0 (2 frames), can1 (2 frames); choose one with --interface"),
        replay_with("two-interfaces-choose-can1", two, &["--interface", "can1"])
            .exit(0)
            .stdout_has("2 rows decoded")
            .stdout_has("interface can1, 2 frames of other interfaces not used")
            .may_create("replay/*"),
        replay_with("two-interfaces-choose-absent", two, &["--interface", "can7"])
            .exit(2)
            .stderr_has("--interface can7: the log has no frames from it; its interfaces are can0 (2 frames), can1 (2 frames)"),
        replay_with("one-interface-named", "(1.000000) vcan0 200#01\n", &["--interface", "vcan0"])
            .exit(0)
            .stdout_has("1 rows decoded")
            .may_create("replay/*"),
        replay_with("empty-log-with-interface", "", &["--interface", "can0"])
            .exit(2)
            .stderr_has("--interface can0: the log has no frames at all"),
        replay("empty-log", "").exit(0).stdout_has("0 frames in 0 lines").may_create("replay/*"),
        replay("blank-lines-only", "\n\n  \n").exit(0).stdout_has("0 frames in 3 lines").may_create("replay/*"),
        replay("crlf-lines", "(1.000000) can0 200#01\r\n(1.010000) can0 200#00\r\n")
            .exit(0)
            .stdout_has("2 rows decoded")
            .may_create("replay/*"),
        replay("tabs-between-fields", "(1.000000)\tcan0\t200#01\n")
            .exit(0)
            .stdout_has("1 rows decoded")
            .may_create("replay/*"),
        replay("lower-case-hex", "(1.000000) can0 181#0a0b0c0d0e0f0a0b\n")
            .exit(0)
            .stdout_has("1 rows decoded")
            .may_create("replay/*"),
        replay("extended-id", "(1.000000) can0 0CF00400#01\n")
            .exit(0)
            .stdout_has("1 frames not used")
            .stderr_has("0CF00400#01 not in the layout")
            .may_create("replay/*"),
    ];
    // Strict hex: each is one malformed line (exit 1), the good line around it is used.
    for (name, frame, says) in [
        ("data-plus-sign", "200#+1", "the data \"+1\" is not hexadecimal"),
        ("data-minus-sign", "200#-1", "the data \"-1\" is not hexadecimal"),
        ("id-plus-sign", "+20#01", "the identifier \"+20\" is not hexadecimal"),
        ("id-minus-sign", "-20#01", "the identifier \"-20\" is not hexadecimal"),
        ("extended-id-plus-sign", "+CF00400#01", "the identifier \"+CF00400\" is not hexadecimal"),
        ("id-0x-prefix", "0x200#01", "the identifier \"0x200\" is not hexadecimal"),
        ("id-underscore", "2_0#01", "the identifier \"2_0\" is not hexadecimal"),
        ("data-0x-prefix", "200#0x01", "the data \"0x01\" is not hexadecimal"),
        ("data-odd-digits", "200#012", "the data \"012\" has an odd number of hex digits"),
        ("data-nine-bytes", "181#000000000000000000", "9 data bytes"),
        ("id-too-large", "800#01", "exceeds 0x7FF"),
        ("extended-id-too-large", "20000000#01", "exceeds 0x1FFFFFFF"),
        ("id-two-digits", "20#01", "has 2 hex digits"),
        ("no-hash", "20001", "expected ID#DATA"),
        ("fd-frame", "200##101", "CAN FD frame"),
        ("remote-frame", "200#R", "remote frame"),
        ("data-with-space", "200#01 02", "unexpected \"02\" after the frame"),
    ] {
        let log = format!("(1.000000) can0 200#01\n(1.005000) can0 {frame}\n(1.010000) can0 200#00\n");
        cases.push(
            replay(&format!("hex-{name}"), &log)
                .exit(1)
                .stderr_has("{dir}/x.log:2: ")
                .stderr_has(says)
                .stderr_has("1 malformed line")
                .stdout_has("2 rows decoded")
                .may_create("replay/*"),
        );
    }
    for (name, time, says) in [
        ("negative", "(-1.000000)", "does not start with whole seconds"),
        ("plus-sign", "(+1.000000)", "does not start with whole seconds"),
        ("too-large", "(99999999999999999999.000000)", "is too large"),
        ("overflowing-micros", "(18446744073709.551616)", "is too large"),
        ("three-digits", "(1.500)", "exactly six fractional digits"),
        ("no-parentheses", "1.000000", "in parentheses"),
        ("hex-seconds", "(1f.000000)", "does not start with whole seconds"),
    ] {
        let log = format!("(1.000000) can0 200#01\n{time} can0 200#01\n(1.010000) can0 200#00\n");
        cases.push(
            replay(&format!("time-{name}"), &log)
                .exit(1)
                .stderr_has("{dir}/x.log:2: ")
                .stderr_has(says)
                .stdout_has("2 rows decoded")
                .may_create("replay/*"),
        );
    }
    cases
}

#[test]
fn logs() {
    run_class("logs", cases());
}
