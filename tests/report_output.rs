//! Report output: atomic writes, tables and figures on disk (the output-directory policy:
//! tests/output_policy.rs).

mod common;

use std::fs;
use std::path::{Path, PathBuf};

use airlube::outdir::{write_atomic, OutputError};
use airlube::report::{
    frame, render, render_bars, render_heatmap, write_table, BarChart, BarGroup, Colour, Column,
    Draw, Figure, Heatmap, Panel, Series, SeriesStyle,
};

/// A fresh, empty directory under the system temp dir, unique per test and process.
fn scratch(name: &str) -> PathBuf {
    common::scratch_dir("report-output", name)
}

/// Names of the entries of `dir`, sorted.
fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn write_atomic_overwrites_and_leaves_no_temp_files() {
    let dir = scratch("atomic");
    let path = dir.join("out.txt");
    write_atomic(&path, b"first version, longer than the second").unwrap();
    assert_eq!(
        fs::read(&path).unwrap(),
        b"first version, longer than the second"
    );
    write_atomic(&path, b"second").unwrap();
    assert_eq!(fs::read(&path).unwrap(), b"second");
    assert_eq!(entries(&dir), vec!["out.txt"]);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn write_atomic_failure_keeps_old_file_and_cleans_up() {
    let dir = scratch("atomic-fail");
    // A directory cannot be replaced by a file: the rename fails after the temp file is written.
    let target = dir.join("taken");
    fs::create_dir(&target).unwrap();
    fs::write(target.join("keep"), b"x").unwrap();
    assert!(write_atomic(&target, b"data").is_err());
    assert_eq!(entries(&dir), vec!["taken"]);
    assert_eq!(fs::read(target.join("keep")).unwrap(), b"x");
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn frame_refuses_ragged_and_duplicate_columns() {
    let ragged = frame(vec![
        Column::F64("a".into(), vec![1.0, 2.0]),
        Column::F64("b".into(), vec![1.0]),
    ]);
    let err = ragged.unwrap_err().to_string();
    assert!(
        err.contains("\"b\"") && err.contains('1') && err.contains('2'),
        "{err}"
    );
    let dup = frame(vec![
        Column::F64("a".into(), vec![1.0]),
        Column::Bool("a".into(), vec![true]),
    ]);
    assert!(dup.unwrap_err().to_string().contains("twice"));
}

#[test]
fn write_table_writes_csv_and_parquet_with_the_same_numbers() {
    let dir = scratch("table");
    let speed = vec![10.0, 12.5, 14.0, 1.0 / 3.0];
    let saving = vec![0.1, -2.5e-7, 123_456.789, 6.02e23];
    let mut df = frame(vec![
        Column::F64("speed_kn".into(), speed.clone()),
        Column::F64("saving".into(), saving.clone()),
        Column::Str(
            "binding".into(),
            vec!["none".into(), "surge".into(), "power".into(), "none".into()],
        ),
        Column::Bool("feasible".into(), vec![true, false, false, true]),
    ])
    .unwrap();
    write_table(&mut df, &dir, "sweep").unwrap();
    assert_eq!(entries(&dir), vec!["sweep.csv", "sweep.parquet"]);

    let parquet = fs::read(dir.join("sweep.parquet")).unwrap();
    assert!(parquet.len() > 8);
    assert_eq!(&parquet[..4], b"PAR1");
    assert_eq!(&parquet[parquet.len() - 4..], b"PAR1");

    let csv = fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("speed_kn,saving,binding,feasible"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 4);
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row[0].parse::<f64>().unwrap(), speed[i], "row {i}: {row:?}");
        assert_eq!(
            row[1].parse::<f64>().unwrap(),
            saving[i],
            "row {i}: {row:?}"
        );
    }
    assert_eq!(rows[1][2], "surge");
    assert_eq!(rows[1][3], "false");

    // Rewriting replaces both files and leaves nothing else behind.
    write_table(&mut df, &dir, "sweep").unwrap();
    assert_eq!(entries(&dir), vec!["sweep.csv", "sweep.parquet"]);
    assert!(write_table(&mut df, &dir, "../escape").is_err());
    fs::remove_dir_all(&dir).unwrap();
}

/// A 1 × 2 figure with a NaN in one series and a fixed range in the second panel.
fn sample_figure() -> Figure {
    let x: Vec<f64> = (0..21).map(|i| 8.0 + 0.5 * f64::from(i)).collect();
    let power: Vec<f64> = x.iter().map(|v| 0.01 * v * v * v).collect();
    let mut with_gap = power.iter().map(|p| 0.9 * p).collect::<Vec<_>>();
    with_gap[5] = f64::NAN;
    with_gap[6] = f64::INFINITY;
    Figure {
        title: "Test figure title".into(),
        panels: vec![
            Panel {
                title: "Shaft power".into(),
                x_label: "ship speed [kn]".into(),
                y_label: "shaft power [MW]".into(),
                series: vec![
                    Series {
                        label: "baseline".into(),
                        x: x.clone(),
                        y: power,
                        style: SeriesStyle {
                            draw: Draw::Line,
                            colour: Colour::Palette(0),
                        },
                    },
                    Series {
                        label: "with ALS".into(),
                        x: x.clone(),
                        y: with_gap,
                        style: SeriesStyle {
                            draw: Draw::LineAndPoints,
                            colour: Colour::Palette(1),
                        },
                    },
                ],
                y_range: None,
                x_range: None,
            },
            Panel {
                title: "All NaN".into(),
                x_label: "bleed fraction [-]".into(),
                y_label: "saving [%]".into(),
                series: vec![Series {
                    label: String::new(),
                    x: vec![f64::NAN; 3],
                    y: vec![1.0, 2.0, 3.0],
                    style: SeriesStyle {
                        draw: Draw::Points,
                        colour: Colour::Rgb(10, 20, 30),
                    },
                }],
                y_range: Some((-1.0, 1.0)),
                x_range: None,
            },
        ],
        layout: (1, 2),
        size: (1200, 800),
    }
}

const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];

#[test]
fn render_writes_png_and_svg() {
    let dir = scratch("render");
    render(&sample_figure(), &dir, "fig").unwrap();
    assert_eq!(entries(&dir), vec!["fig.png", "fig.svg"]);
    let png = fs::read(dir.join("fig.png")).unwrap();
    assert_eq!(png[..8], PNG_SIGNATURE);
    let svg = fs::read_to_string(dir.join("fig.svg")).unwrap();
    for text in [
        "Test figure title",
        "Shaft power",
        "ship speed [kn]",
        "shaft power [MW]",
        "bleed fraction [-]",
        "baseline",
        "with ALS",
        "no finite data",
    ] {
        assert!(svg.contains(text), "SVG lacks {text:?}");
    }
    // Rendering again replaces the files without leaving temporary files.
    render(&sample_figure(), &dir, "fig").unwrap();
    assert_eq!(entries(&dir), vec!["fig.png", "fig.svg"]);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn render_refuses_bad_shapes() {
    let dir = scratch("render-bad");
    let mut fig = sample_figure();
    fig.panels[0].series[0].y.pop();
    let err = render(&fig, &dir, "bad").unwrap_err();
    assert!(matches!(err, OutputError::InvalidData { .. }), "{err}");
    let mut fig = sample_figure();
    fig.layout = (1, 1);
    assert!(render(&fig, &dir, "bad").is_err());
    assert!(entries(&dir).is_empty());
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bar_chart_renders() {
    let dir = scratch("bars");
    let chart = BarChart {
        title: "Fuel breakdown".into(),
        x_label: "consumer".into(),
        y_label: "fuel [t/day]".into(),
        categories: vec!["main engine".into(), "aux engines".into(), "boiler".into()],
        groups: vec![
            BarGroup {
                label: "baseline".into(),
                values: vec![40.0, 6.0, 1.5],
                colour: Colour::Palette(0),
            },
            BarGroup {
                label: "ALS".into(),
                values: vec![37.0, 6.4, f64::NAN],
                colour: Colour::Palette(1),
            },
        ],
        size: (1200, 800),
    };
    render_bars(&chart, &dir, "bars").unwrap();
    assert_eq!(fs::read(dir.join("bars.png")).unwrap()[..8], PNG_SIGNATURE);
    let svg = fs::read_to_string(dir.join("bars.svg")).unwrap();
    assert!(svg.contains("Fuel breakdown") && svg.contains("aux engines"));
    let mut bad = chart.clone();
    bad.groups[1].values.pop();
    assert!(render_bars(&bad, &dir, "bad").is_err());
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn heatmap_renders() {
    let dir = scratch("heat");
    let x = vec![10.0, 12.0, 14.0, 16.0];
    let y = vec![0.0, 0.05, 0.1];
    let values = vec![
        vec![Some(1.0), Some(2.0), Some(3.0), None],
        vec![Some(1.5), Some(f64::NAN), Some(3.5), None],
        vec![Some(-1.0), Some(0.0), None, None],
    ];
    let labels = vec![
        vec![
            String::new(),
            "2.0".into(),
            String::new(),
            "compressor surge".into(),
        ],
        vec![String::new(); 4],
        vec![
            String::new(),
            String::new(),
            "power".into(),
            "power limit".into(),
        ],
    ];
    let map = Heatmap {
        title: "Feasibility".into(),
        x_label: "ship speed [kn]".into(),
        y_label: "bleed fraction [-]".into(),
        value_label: "net saving [%]".into(),
        x,
        y,
        values,
        labels: Some(labels),
        missing_label: "infeasible".into(),
        size: (1200, 800),
    };
    render_heatmap(&map, &dir, "map").unwrap();
    assert_eq!(fs::read(dir.join("map.png")).unwrap()[..8], PNG_SIGNATURE);
    let svg = fs::read_to_string(dir.join("map.svg")).unwrap();
    for text in ["Feasibility", "net saving [%]", "surge", "infeasible"] {
        assert!(svg.contains(text), "SVG lacks {text:?}");
    }
    let mut bad = map.clone();
    bad.y = vec![0.0, 0.1, 0.05];
    assert!(render_heatmap(&bad, &dir, "bad").is_err());
    fs::remove_dir_all(&dir).unwrap();
}
