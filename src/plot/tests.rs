//! The plot functions write real PNGs with drawn content.

use super::*;
use models::lti::{bode as bode_points, log_space, Complex};
use std::path::PathBuf;

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cuebench-plot-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// PNG signature and a size a blank 1200×800 image (a few KB) cannot reach.
fn assert_png_with_content(path: &std::path::Path) -> Vec<u8> {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    assert!(
        bytes.len() > 15_000,
        "{}: only {} bytes",
        path.display(),
        bytes.len()
    );
    bytes
}

#[test]
fn lines_bode_and_histogram_write_pngs() {
    let sine: Vec<(f64, f64)> = (0..500)
        .map(|i| (i as f64 * 0.01, (i as f64 * 0.03).sin()))
        .collect();
    let p1 = temp("lines.png");
    lines(
        &p1,
        "Test lines",
        "t [s]",
        "y [-]",
        &[Series::new("sin", sine.clone())],
    )
    .unwrap();
    let a = assert_png_with_content(&p1);
    // Different data must give a different picture.
    let cosine: Vec<(f64, f64)> = sine.iter().map(|&(t, _)| (t, (t * 3.0).cos())).collect();
    lines(
        &p1,
        "Test lines",
        "t [s]",
        "y [-]",
        &[Series::new("cos", cosine)],
    )
    .unwrap();
    assert_ne!(a, assert_png_with_content(&p1));

    let w = log_space(0.1, 100.0, 200);
    let lag = bode_points(&|w| Complex::new(1.0, 0.0) / Complex::new(1.0, w), &w);
    let p2 = temp("bode.png");
    bode(
        &p2,
        "Test Bode",
        &[BodeCurve::new("1/(s+1)", lag.clone())],
        &[BodeCurve::new(
            "points",
            lag.into_iter().step_by(20).collect(),
        )],
    )
    .unwrap();
    assert_png_with_content(&p2);

    let p3 = temp("hist.png");
    let values: Vec<f64> = (0..1000)
        .map(|i| ((i * 7919) % 1000) as f64 / 100.0)
        .collect();
    histogram(&p3, "Test histogram", "x", &values, 30, &[]).unwrap();
    assert_png_with_content(&p3);
    let _ = std::fs::remove_dir_all(p1.parent().unwrap());
}
