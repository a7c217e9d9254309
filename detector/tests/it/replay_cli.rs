//! `detector calibrate` and `detector replay` from the outside, on logs written here: the Table
//! 1 arm held still against gravity (τ = g(q)), and the same with an external torque on joint 2
//! for half a second (the drive then applies g(q) + δ to hold the arm still: r sees δ).

use crate::common::{assert_refused, detector, scratch, stderr};
use detector::log::LogWriter;
use dynamics::{DynamicsModel, Elbow3R};
use std::path::Path;

const Q: [f64; 3] = [0.3, 0.4, -0.8];

/// A 3 s log at 1 kHz of the arm at rest at `Q`, with the drives holding it against gravity
/// plus `delta` \[N·m\] on joint 2 while 1 s ≤ t < 1.5 s.
fn still_log(path: &Path, delta: f64) {
    let g = Elbow3R.gravity(&Q);
    let file = std::fs::File::create(path).unwrap();
    let mut log = LogWriter::<_, 3>::new(file, false).unwrap();
    for k in 0..3000 {
        let t = f64::from(k) / 1000.0;
        let push = if (1.0..1.5).contains(&t) { delta } else { 0.0 };
        log.write(t, &Q, &[g[0], g[1] + push, g[2]], None).unwrap();
    }
    log.finish().unwrap();
}

fn text(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn calibrate_then_replay_finds_the_torque_on_joint_2() {
    let dir = scratch("replay");
    let (free, pushed) = (dir.join("free.csv"), dir.join("pushed.csv"));
    still_log(&free, 0.0);
    still_log(&pushed, 5.0);
    let thresholds = dir.join("th.toml");
    let out = detector(&[
        "calibrate",
        free.to_str().unwrap(),
        "--robot",
        "elbow3r",
        "--out",
        thresholds.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let written = text(&thresholds);
    for key in [
        "[settings]",
        "estimator = \"observer\"",
        "[thresholds]",
        "[calibration]",
        "margin = 2.0",
    ] {
        assert!(written.contains(key), "{key} in {written}");
    }
    let replayed = dir.join("out");
    let out = detector(&[
        "replay",
        pushed.to_str().unwrap(),
        "--robot",
        "elbow3r",
        "--thresholds",
        thresholds.to_str().unwrap(),
        "--out",
        replayed.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let summary: serde_json::Value =
        serde_json::from_str(&text(&replayed.join("summary.json"))).unwrap();
    let detections = summary["detections"].as_array().unwrap();
    assert_eq!(detections.len(), 1, "{detections:?}");
    let start = detections[0]["start"].as_f64().unwrap();
    // Within the 20 ms that detection on a real arm is asked for, and not before the push.
    assert!((1.0..=1.02).contains(&start), "{start}");
    assert_eq!(detections[0]["joints"], serde_json::json!([2]));
    let timeseries = text(&replayed.join("timeseries.csv"));
    let mut lines = timeseries.lines();
    assert_eq!(
        lines.next(),
        Some("t,sigma,r1,r2,r3,qd_hat1,qd_hat2,qd_hat3,collision,over1,over2,over3")
    );
    assert_eq!(lines.count(), 3000);
    for figure in ["sigma.svg", "momentum.svg"] {
        assert!(text(&replayed.join(figure)).starts_with("<svg"), "{figure}");
    }
}

#[test]
fn bad_inputs_are_refused_naming_what_is_wrong_and_nothing_is_written() {
    let dir = scratch("replay-refused");
    let free = dir.join("free.csv");
    still_log(&free, 0.0);
    let thresholds = dir.join("th.toml");
    let calibrate = |extra: &[&str]| {
        let mut args = vec!["calibrate", free.to_str().unwrap(), "--robot", "elbow3r"];
        args.extend_from_slice(extra);
        detector(&args)
    };
    // A measured velocity the log does not have.
    let out = calibrate(&[
        "--estimator",
        "true-velocity",
        "--out",
        thresholds.to_str().unwrap(),
    ]);
    assert_refused(&out, "no `qd1` … `qd3` columns", &thresholds);
    // A margin below 1.
    let out = calibrate(&["--margin", "0.5", "--out", thresholds.to_str().unwrap()]);
    assert_refused(&out, "--margin 0.5", &thresholds);
    // An existing file is kept unless --force.
    std::fs::write(&thresholds, "mine").unwrap();
    let out = calibrate(&["--out", thresholds.to_str().unwrap()]);
    assert!(
        !out.status.success()
            && stderr(&out).contains(
                "th.toml`: exists: give a new path, or --force to replace it; nothing was written"
            )
            && !stderr(&out).contains("--force-log"),
        "{}",
        stderr(&out)
    );
    assert_eq!(text(&thresholds), "mine");
    assert!(
        calibrate(&["--out", thresholds.to_str().unwrap(), "--force"])
            .status
            .success()
    );
    // Thresholds of a 3-joint arm for the 7-joint one.
    let out_dir = dir.join("out");
    let replay = |robot: &str, log: &Path, thresholds: &Path| {
        detector(&[
            "replay",
            log.to_str().unwrap(),
            "--robot",
            robot,
            "--thresholds",
            thresholds.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
        ])
    };
    assert_refused(
        &replay("panda7", &free, &thresholds),
        "`settings.k_r`: 3 values for an arm of 7 joints",
        &out_dir,
    );
    // A thresholds file with a key out of range.
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, text(&thresholds).replace("\nsigma = ", "\nsigma = -")).unwrap();
    assert_refused(
        &replay("elbow3r", &free, &bad),
        "`thresholds.sigma` = -",
        &out_dir,
    );
    // A log with a value that is not a number names its line and column.
    let broken = dir.join("broken.csv");
    let mut lines: Vec<String> = text(&free).lines().map(str::to_owned).collect();
    lines[100] = lines[100].replacen(',', ",x", 1);
    std::fs::write(&broken, lines.join("\n")).unwrap();
    let out = replay("elbow3r", &broken, &thresholds);
    assert_refused(&out, "line 101", &out_dir);
    assert!(stderr(&out).contains("column `q1`"), "{}", stderr(&out));
}

/// The recorded PUMA's wrapper without its `[armature]` (`tests/data/logs/`): its wrist joints'
/// dry friction, 0.55 N·m over a band of 0.01 rad/s, against their own small inertia, is too
/// steep for the observer's explicit step at 1 kHz.
#[test]
fn an_estimator_that_diverges_is_an_error_naming_the_line_and_nothing_is_written() {
    let dir = scratch("replay-diverged");
    let logs = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/logs");
    let wrapper = text(&logs.join("puma560.toml"));
    let wrapper = wrapper[..wrapper.find("[armature]").unwrap()].replacen(
        "urdf = \"puma560.urdf\"",
        &format!("urdf = {:?}", logs.join("puma560.urdf").to_str().unwrap()),
        1,
    );
    let robot = dir.join("puma560.toml");
    std::fs::write(&robot, wrapper).unwrap();
    let thresholds = dir.join("th.toml");
    let out = detector(&[
        "calibrate",
        logs.join("puma560-free.csv").to_str().unwrap(),
        "--robot",
        robot.to_str().unwrap(),
        "--out",
        thresholds.to_str().unwrap(),
    ]);
    assert_refused(&out, "the estimator diverged", &thresholds);
    assert!(
        stderr(&out).contains("puma560-free.csv`, line "),
        "{}",
        stderr(&out)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
