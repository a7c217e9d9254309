//! The desired end-effector path of the paper's experiment (Fig. 2, digitized in docs/paper.md).

use std::f64::consts::PI;

use super::{Path, Segment};

/// Start of the path p₀ \[m\], base frame.
const START: [f64; 3] = [0.4, 0.5, 0.7];
/// Centre of both circles \[m\], base frame (radius 0.3 m).
const CENTER: [f64; 3] = [0.4, 0.2, 0.7];

/// The paper's path, 13 s:
///
/// | phase | time \[s\] | motion |
/// |---|---|---|
/// | A | 0–2 | rest at p₀ = (0.4, 0.5, 0.7) |
/// | B | 2–4 | full circle about +x through (0.4, 0.2, 0.7), z rises first |
/// | C | 4–5 | rest |
/// | D | 5–7 | rest |
/// | E | 7–8 | line to (0.7, 0.2, 0.7) |
/// | F | 8–11 | rest |
/// | G | 11–12 | half circle about +y through (0.4, 0.2, 0.7), z dips first, to (0.1, 0.2, 0.7) |
/// | G | 12–13 | rest |
pub fn paper_path() -> Path {
    let segments = vec![
        Segment::rest(2.0).phase("A"),
        Segment::arc(CENTER, [1.0, 0.0, 0.0], 2.0 * PI, 2.0).phase("B"),
        Segment::rest(1.0).phase("C"),
        Segment::rest(2.0).phase("D"),
        Segment::line([0.7, 0.2, 0.7], 1.0).phase("E"),
        Segment::rest(3.0).phase("F"),
        Segment::arc(CENTER, [0.0, 1.0, 0.0], PI, 1.0).phase("G"),
        Segment::rest(1.0).phase("G"),
    ];
    // Every value above is finite and every duration positive: `Path::new` cannot fail.
    Path::new(START, segments).expect("the paper's path is valid")
}
