//! Figures of the reports: the files each command writes, and what their SVG text says (titles
//! with condition and speed, legends naming the optimum and the start design, transient file
//! names carrying their scenarios, tornado rows in order of effect).

mod common;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use airlube::report::{
    render, render_tornado, Colour, Draw, Figure, Marker, Panel, Series, SeriesStyle, Stroke,
    Tornado, TornadoRow,
};

fn airlube() -> Command {
    common::airlube()
}

/// A fresh, not yet existing scratch path.
fn scratch(name: &str) -> PathBuf {
    common::scratch_path("report-figures", name)
}

fn run(args: &[&str]) {
    let out = airlube().args(args).output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn svg(dir: &Path, stem: &str) -> String {
    fs::read_to_string(dir.join(format!("{stem}.svg")))
        .unwrap_or_else(|e| panic!("{stem}.svg in {}: {e}", dir.display()))
}

/// File stems of `dir` with extension `ext`.
fn stems(dir: &Path, ext: &str) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == ext).then(|| p.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    v.sort();
    v
}

/// The `(y, text)` of every `<text>` element of an SVG, text trimmed and `&apos;` unescaped.
fn texts(svg: &str) -> Vec<(f64, String)> {
    let mut out = Vec::new();
    for part in svg.split("<text ").skip(1) {
        let Some(close) = part.find('>') else {
            continue;
        };
        let attrs = &part[..close];
        let y = attrs
            .split("y=\"")
            .nth(1)
            .and_then(|r| r.split('"').next())
            .and_then(|v| v.parse().ok())
            .unwrap_or(f64::NAN);
        let body = part[close + 1..].split("</text>").next().unwrap_or("");
        out.push((y, body.trim().replace("&apos;", "'")));
    }
    out
}

/// The value of attribute `name` in an SVG element's text.
fn attr<'a>(element: &'a str, name: &str) -> Option<&'a str> {
    element
        .split(&format!(" {name}=\""))
        .nth(1)
        .and_then(|r| r.split('"').next())
}

/// The legend boxes of an SVG (black-edged unfilled rectangles) as `(x0, y0, x1, y1)`, each
/// with its element's place in drawing order.
fn legend_boxes(svg: &str) -> Vec<(usize, (f64, f64, f64, f64))> {
    svg.split('<')
        .enumerate()
        .filter_map(|(k, r)| Some((k, r.strip_prefix("rect").filter(|t| t.starts_with(' '))?)))
        .filter(|(_, r)| attr(r, "fill") == Some("none") && attr(r, "stroke") == Some("#000000"))
        .filter_map(|(k, r)| {
            let v = |n: &str| attr(r, n).and_then(|s| s.parse::<f64>().ok());
            let (x, y) = (v("x")?, v("y")?);
            Some((k, (x, y, x + v("width")?, y + v("height")?)))
        })
        .collect()
}

/// The points of the vertical two-point segments of colour `stroke` (dashed event lines), each
/// with its element's place in drawing order.
fn vertical_dashes(svg: &str, stroke: &str) -> Vec<(usize, (f64, f64))> {
    let mut out = Vec::new();
    for (k, p) in svg.split('<').enumerate().filter_map(|(k, p)| {
        Some((
            k,
            p.strip_prefix("polyline").filter(|t| t.starts_with(' '))?,
        ))
    }) {
        if attr(p, "stroke") != Some(stroke) {
            continue;
        }
        let pts: Vec<(f64, f64)> = attr(p, "points")
            .unwrap_or("")
            .split_whitespace()
            .filter_map(|xy| xy.split_once(','))
            .filter_map(|(x, y)| Some((x.parse().ok()?, y.parse().ok()?)))
            .collect();
        if pts.len() == 2 && pts[0].0 == pts[1].0 {
            out.extend(pts.into_iter().map(|q| (k, q)));
        }
    }
    out
}

/// The text of an HTML fragment: tags removed.
fn strip_tags(html: &str) -> String {
    let mut out = String::new();
    let mut inside = false;
    for c in html.chars() {
        match c {
            '<' => inside = true,
            '>' => inside = false,
            c if !inside => out.push(c),
            _ => {}
        }
    }
    out
}

/// The optimisation report: a map for every law searched with the optimum / best design and the
/// start design marked and the fixed variables named; two Pareto figures; tornados whose rows
/// run in order of effect (from `sensitivity.csv`); one index entry per figure.
#[test]
fn optimise_report_figures() {
    let dir = scratch("opt");
    run(&[
        "optimise",
        "studies/bulker60k.toml",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let svgs = stems(&dir, "svg");
    assert_eq!(svgs, stems(&dir, "png"), "every figure as PNG and SVG");

    // The maps are those of the optimum's air supply, one set per law searched with it, named
    // by supply and law ("hybrid_droop"; the law alone for the bleed, "blower" for the blower).
    let tag = |supply: &str, law: &str| match supply {
        "bleed" => law.to_string(),
        "blower" => "blower".to_string(),
        _ => format!("{supply}_{law}"),
    };
    let group = |supply: &str, law: &str| match supply {
        "blower" => "blower".to_string(),
        _ => format!("{supply}/{law}"),
    };
    let best_supply = summary["design"]["air_supply"]
        .as_str()
        .unwrap()
        .to_string();
    let best_law = summary["design"]["assist_law"]
        .as_str()
        .unwrap()
        .to_string();
    for s in summary["searches"].as_array().unwrap() {
        let supply = s["air_supply"].as_str().unwrap();
        if s["best_fuel_saved_t_per_yr"].is_null() || supply != best_supply {
            continue;
        }
        let law = s["assist_law"].as_str().unwrap();
        let maps: Vec<&String> = svgs
            .iter()
            .filter(|n| n.starts_with(&format!("map_{}_", tag(supply, law))))
            .collect();
        assert!(
            !maps.is_empty(),
            "no design map of {supply}/{law}: {svgs:?}"
        );
        for m in maps {
            let text = svg(&dir, m);
            let mark = if law == best_law {
                "optimum".to_string()
            } else {
                format!("best {} design", group(supply, law))
            };
            assert!(text.contains(&mark), "{m}: no {mark:?} mark");
            // The optimum's law is mapped around the optimum, the others around their best.
            let held = if law == best_law {
                "held at the optimum"
            } else {
                "held at the law"
            };
            assert!(
                text.contains(held),
                "{m}: fixed variables not named ({held:?})"
            );
        }
    }
    // The start design (bleed, droop) is marked on its own map where the optimum's supply is
    // the bleed.
    if best_supply == "bleed" {
        let start_law = summary["start"]["design"]["assist_law"].as_str().unwrap();
        let start_map = svgs
            .iter()
            .find(|n| n.starts_with(&format!("map_{start_law}_")))
            .unwrap();
        assert!(svg(&dir, start_map).contains("start design"));
    }
    // An optimum on a bound of its domain says so in the maps of that variable (the shipped
    // optimum's droop gain is on its lower bound).
    let bounds: Vec<&str> = summary["bound_active"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|b| b.as_str())
        .collect();
    assert!(
        bounds.contains(&"droop_gain_w_per_pa (lower)"),
        "the shipped optimum's droop gain is on its lower bound (README): {bounds:?}"
    );
    let kd = svgs
        .iter()
        .filter(|n| n.ends_with("droop_gain_w_per_pa") && n.contains(&best_law))
        .collect::<Vec<_>>();
    assert!(!kd.is_empty());
    for m in kd {
        let note = "★ on the lower bound of K_d";
        assert!(svg(&dir, m).contains(note), "{m}: no {note:?}");
    }
    let by_supply = svg(&dir, "saving_by_supply");
    assert!(by_supply.contains("hybrid optimum: ALS on (achieved)"));
    // Its title names each supply's own optimum (the curves are different designs).
    let t = texts(&by_supply);
    for start in ["bleed: droop law", "blower, ", "hybrid, droop law"] {
        assert!(
            t.iter().take(6).any(|(_, s)| s.starts_with(start)),
            "saving_by_supply: no title line {start:?}"
        );
    }

    for stem in ["pareto", "pareto_capital"] {
        let text = svg(&dir, stem);
        for label in ["optimum", "start design", "evaluated, bleed/droop"] {
            assert!(text.contains(label), "{stem}: no {label:?}");
        }
        // The optimum is drawn last, on top of every other marker: its legend entry is last.
        let legend: Vec<String> = texts(&text).into_iter().map(|t| t.1).collect();
        assert_eq!(legend.last().map(String::as_str), Some("optimum"), "{stem}");
    }
    assert!(svg(&dir, "pareto_capital").contains("capital cost [kUSD]"));
    assert!(svg(&dir, "saving_vs_speed").contains("ALS on (achieved)"));

    // Tornado rows: top to bottom (increasing SVG y) in order of decreasing effect.
    let base = summary["fuel_saved_t_per_yr"].as_f64().unwrap();
    let npv = summary["npv_usd"].as_f64().unwrap();
    let csv = fs::read_to_string(dir.join("sensitivity.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let cols = [
        "fuel_saved_low_t_per_yr",
        "fuel_saved_high_t_per_yr",
        "npv_low_usd",
        "npv_high_usd",
    ]
    .map(col);
    let rows: Vec<(String, f64, f64)> = csv
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let v = |i: usize| f[cols[i]].parse::<f64>().unwrap();
            let fuel = (v(0) - base).abs().max((v(1) - base).abs());
            let money = (v(2) - npv).abs().max((v(3) - npv).abs());
            (f[0].to_string(), fuel, money)
        })
        .collect();
    assert!(
        rows.len() >= 9,
        "only {} sensitivity parameters",
        rows.len()
    );
    for (stem, fuel) in [("sensitivity", true), ("sensitivity_npv", false)] {
        let t = texts(&svg(&dir, stem));
        let mut placed: Vec<(f64, f64, String)> = rows
            .iter()
            .filter(|r| !(fuel && r.0 == "fuel price"))
            .map(|r| {
                let y = t
                    .iter()
                    .find(|(_, s)| s.starts_with(&format!("{} = ", r.0)))
                    .unwrap_or_else(|| panic!("{stem}: no row {:?}", r.0))
                    .0;
                (y, if fuel { r.1 } else { r.2 }, r.0.clone())
            })
            .collect();
        placed.sort_by(|a, b| a.0.total_cmp(&b.0));
        for w in placed.windows(2) {
            assert!(w[0].1 >= w[1].1, "{stem}: {:?} above {:?}", w[0].2, w[1].2);
        }
        // Every row has a bar: no parameter group is empty.
        assert!(placed.iter().all(|p| p.1 > 0.0), "{stem}: {placed:?}");
    }
    assert!(!svg(&dir, "sensitivity").contains("fuel price = "));

    // A bin that does not run the ALS bleeds nothing and saves nothing, in the table as on the
    // page (its ALS point's would-be values are in their own columns).
    let bins = fs::read_to_string(dir.join("optimum_bins.csv")).unwrap();
    let head: Vec<&str> = bins.lines().next().unwrap().split(',').collect();
    let at = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (on, beta, saving) = (at("als_on"), at("beta_frac"), at("net_saving_frac"));
    let mut off = 0;
    for line in bins.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f[on] == "false" {
            off += 1;
            assert_eq!(
                f[beta].parse::<f64>().unwrap(),
                0.0,
                "off bin with β: {line}"
            );
            assert_eq!(
                f[saving].parse::<f64>().unwrap(),
                0.0,
                "off bin saving: {line}"
            );
        }
    }
    assert!(
        off > 0,
        "the shipped optimum keeps the ALS off in some bins"
    );

    // index.html shows every figure once, the optimum's transients named by scenario.
    let index = fs::read_to_string(dir.join("index.html")).unwrap();
    // No Markdown syntax reaches the page's text (outside the figures): no backticks, bold
    // markers or "- " bullets; lists are lists, code is <code>.
    let body = index.split("<h2 id=\"figures\">").next().unwrap();
    let text = strip_tags(body);
    for leak in ["`", "**", "\n- "] {
        assert!(
            !text.contains(leak),
            "index.html text has Markdown {leak:?}"
        );
    }
    assert!(body.contains("<li>") && body.contains("<code>"));
    // Text cells are left-aligned; only number cells carry the right-aligned class.
    for cell in body.split("<td class=\"num\">").skip(1) {
        let v = cell.split("</td>").next().unwrap().replace(',', "");
        let v = v.trim_end_matches('%').trim();
        assert!(
            v == "–" || v.parse::<f64>().is_ok(),
            "a text cell marked as a number: {v:?}"
        );
    }
    assert!(body.contains("td,th{border:1px solid #bbb;padding:4px 8px;text-align:left"));
    // The profile's path as the reader finds it, and the limit prices' "where" in a few words.
    assert!(body.contains("profile <code>profiles/bulker60k_sample.toml</code>"));
    assert!(!body.contains("/../"));
    for row in body
        .split("<tr>")
        .filter(|r| r.contains("<td>valve_pressure"))
    {
        let cell = strip_tags(row.split("</td>").nth(2).unwrap());
        assert!(cell.len() < 160, "limit-price where cell runs long: {cell}");
    }
    assert_eq!(index.matches("<figure>").count(), svgs.len());
    let transients: Vec<&String> = svgs
        .iter()
        .filter(|n| n.starts_with("optimum_transient_"))
        .collect();
    // One set of four per bin checked: the hybrid optimum's bleed runs at the bleed's most
    // demanding bin, its blower runs at the blower's, each against its own bin's limits and set
    // points (a title names one bin).
    assert_eq!(transients.len(), 8, "{svgs:?}");
    for t in &transients {
        let blower_set = t.starts_with("optimum_transient_blower_");
        let bin_line = &texts(&svg(&dir, t))
            .into_iter()
            .map(|(_, s)| s)
            .find(|s| s.contains(" kn, β"))
            .unwrap_or_else(|| panic!("{t}: no bin in the title"));
        assert!(
            !bin_line.contains(" / "),
            "{t}: two bins in one set: {bin_line}"
        );
        assert_eq!(
            t.contains("blower_onoff"),
            blower_set,
            "{t}: the runs of one source per set"
        );
    }
    // The optimum's transients draw the optimum's own assist rating, not the start design's.
    let rating = summary["design"]["assist_rating_kw"].as_f64().unwrap();
    // The limit is labelled to four significant digits, trailing zeros dropped (220.2, 40).
    let shown = format!("{rating:.1}");
    let shown = shown.strip_suffix(".0").unwrap_or(&shown);
    let limit = format!("W_as,max = {shown} kW");
    let assist = transients
        .iter()
        .find(|n| n.ends_with("_valve_assist") && !n.contains("blower"))
        .unwrap();
    assert!(svg(&dir, assist).contains(&limit), "{assist}: no {limit:?}");
    // The blower's runs show the blower (flow and shaft power against the optimum's rating),
    // not a shut valve and an idle assist.
    let rating = summary["design"]["blower_rating_kw"].as_f64().unwrap();
    let shown = format!("{rating:.1}");
    let shown = shown.strip_suffix(".0").unwrap_or(&shown);
    let limit = format!("W_bl,max = {shown} kW");
    let blower = transients
        .iter()
        .find(|n| n.ends_with("_valve_assist") && n.contains("blower"))
        .unwrap();
    let text = svg(&dir, blower);
    assert!(text.contains(&limit), "{blower}: no {limit:?}");
    assert!(text.contains("Blower flow and power"), "{blower}: title");
    assert!(!text.contains("valve opening"), "{blower}: a valve panel");
    fs::remove_dir_all(&dir).unwrap();
}

/// Transient figures: file names carry the scenarios (a later run of another scenario into the
/// same folder leaves them alone); titles carry condition, speed and design, panels the mode;
/// the switch-on and switch-off events are drawn, and no legend hides them.
#[test]
fn transient_figures_carry_their_scenarios() {
    let dir = scratch("tr");
    let out = dir.to_str().unwrap();
    run(&["simulate", "studies/bulker60k.toml", "--all", "--out", out]);
    let on = "switch_on_on_n_droop-on_n_astatic-on_v_droop-on_v_astatic";
    let off = "switch_off_onoff_n_droop-onoff_v_droop";
    for kind in ["speed_airlayer", "valve_assist", "engine", "turbocharger"] {
        for set in [on, off] {
            let text = svg(&dir, &format!("{set}_{kind}"));
            // The title's two lines: the conditions, then the design.
            let t = texts(&text);
            let title = &format!("{} {}", t[0].1, t[1].1);
            // The study's scenarios run the laden condition at 13 kn, β = 0.2.
            for part in ["laden at 13.0 kn", "β 0.200", "W_as,max 800 kW"] {
                assert!(
                    title.contains(part),
                    "{set}_{kind}: title {title:?} lacks {part:?}"
                );
            }
            assert!(text.contains("(mode N)") && text.contains("(mode V)"));
            assert!(text.contains("ALS switch-on t = 20 s"), "{set}_{kind}");
        }
        assert!(svg(&dir, &format!("{off}_{kind}")).contains("ALS switch-off t = 320 s"));
        // No legend box hides a switch-on (black), switch-off (purple) or deadline (olive)
        // line: the line passes beside the box or is drawn over it.
        for set in [on, off] {
            let text = svg(&dir, &format!("{set}_{kind}"));
            let boxes = legend_boxes(&text);
            assert!(!boxes.is_empty(), "{set}_{kind}: no legend");
            for colour in ["#000000", "#9467BD", "#BCBD22"] {
                let dashes = vertical_dashes(&text, colour);
                for &(k, (x, y)) in &dashes {
                    for (kb, b) in &boxes {
                        let over = |&(j, q): &(usize, (f64, f64))| j > *kb && q == (x, y);
                        assert!(
                            k > *kb
                                || !(x >= b.0 && x <= b.2 && y >= b.1 && y <= b.3)
                                || dashes.iter().any(over),
                            "{set}_{kind}: the legend {b:?} hides the event line at ({x}, {y})"
                        );
                    }
                }
            }
        }
    }
    let engine = svg(&dir, &format!("{on}_engine"));
    assert!(engine.contains("droop (on_n_droop)") && engine.contains("astatic (on_n_astatic)"));
    assert!(engine.contains("set point n_ref"));
    // Every limit is drawn in its panel or named off scale, with its value and unit; the binding
    // transient limit (the scavenge dip, P_s ≥ P_ref − ΔP_s,max,tr) is one of them, beside the
    // steady deficit limit the settled pressure must keep (P_ref − ΔP_s,max); the settling
    // band and deadline of §4.5 are drawn on the scavenge pressure, after switch-on and -off.
    for set in [on, off] {
        for (kind, limits) in [
            ("valve_assist", &["upper limit W_as,max = 800 kW"][..]),
            (
                "turbocharger",
                &[
                    "lower limit AFR_min,tr = 22",
                    "upper limit T_exh,max = 450 °C",
                    "lower limit P_ref − ΔP_s,max,tr = ",
                    "steady limit P_ref − ΔP_s,max = ",
                ][..],
            ),
        ] {
            let t = texts(&svg(&dir, &format!("{set}_{kind}")));
            for limit in limits {
                assert!(
                    t.iter().any(|(_, s)| s.contains(*limit)),
                    "{set}_{kind}: no {limit:?} drawn or named"
                );
            }
            for (_, s) in t.iter().filter(|(_, s)| s.contains(" limit ")) {
                let unit = ["kW", "°C", "bar", "1/min"].iter().any(|u| s.contains(u));
                let dimensionless = s.contains("AFR") || s.contains("F_max");
                assert!(
                    unit || dimensionless,
                    "{set}_{kind}: limit without unit: {s:?}"
                );
            }
        }
        let tc = svg(&dir, &format!("{set}_turbocharger"));
        assert!(tc.contains("±1 % band of P"), "{set}: no settling band");
        assert!(
            tc.contains("deadline t = 200"),
            "{set}: no settling deadline"
        );
    }
    // The note may wrap; its unit stays with its number ("500 s", never a lone "s").
    let note: Vec<String> = texts(&svg(&dir, &format!("{off}_turbocharger")))
        .into_iter()
        .map(|(_, s)| s)
        .collect();
    assert!(
        note.join(" ").contains("deadline t = 200, 500 s"),
        "{note:?}"
    );
    assert!(!note.iter().any(|s| s == "s"), "{note:?}");

    let before = fs::read(dir.join(format!("{on}_engine.png"))).unwrap();
    run(&[
        "simulate",
        "studies/bulker60k.toml",
        "--scenario",
        "on_n_droop",
        "--out",
        out,
    ]);
    assert!(dir.join("switch_on_on_n_droop_engine.svg").is_file());
    assert_eq!(
        fs::read(dir.join(format!("{on}_engine.png"))).unwrap(),
        before,
        "a later run replaced another set's figure"
    );
    fs::remove_dir_all(&dir).unwrap();
}

/// Evaluation figures: saving per bin says which bins achieve it and which break a limit, the
/// fuel difference has its own figure, the fuel figures name the design, the feasibility maps
/// name their grey cells.
#[test]
fn evaluation_figures() {
    let dir = scratch("eval");
    run(&[
        "evaluate",
        "studies/bulker60k.toml",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let saving = svg(&dir, "saving_vs_speed");
    // The study design runs the ALS at 13–14 kn laden and breaks the valve pressure drop below.
    assert!(saving.contains("laden: ALS on (achieved)"));
    assert!(saving.contains("laden: ALS off, point breaks a limit (would-be saving)"));
    // The design on the title's second line (the first line alone would nearly fill the width).
    assert!(texts(&saving)[1]
        .1
        .contains("droop law, d_p 0.300 m, β_lim 0.2000, W_as,max 800.0 kW, K_d 10.00 W/Pa"));
    let diff = svg(&dir, "fuel_difference");
    assert!(texts(&diff)[0]
        .1
        .starts_with("Fuel with ALS minus baseline"));
    // Both fuel figures name the design they are of, on the title's second line.
    for stem in ["fuel_difference", "fuel_breakdown"] {
        let t = texts(&svg(&dir, stem));
        assert!(
            t[1].1.contains("droop law, d_p 0.300 m, β_lim 0.2000"),
            "{stem}: {:?}",
            t[1].1
        );
    }
    for c in ["laden", "ballast"] {
        assert!(svg(&dir, &format!("feasibility_{c}")).contains("infeasible (binding limit"));
    }
    fs::remove_dir_all(&dir).unwrap();
}

/// Tornado rows are drawn largest effect first whatever their given order; a row without a
/// finite change goes last.
#[test]
fn tornado_sorts_rows_by_effect() {
    let row = |label: &str, low: f64, high: f64| TornadoRow {
        label: label.into(),
        low,
        high,
    };
    let t = Tornado {
        title: "tornado".into(),
        value_label: "change [t/yr]".into(),
        rows: vec![
            row("a", 1.0, -0.5),
            row("none", f64::NAN, f64::NAN),
            row("b", -5.0, 2.0),
            row("c", 0.1, 3.0),
        ],
        low_label: "lowered".into(),
        high_label: "raised".into(),
        size: (900, 600),
    };
    let order: Vec<&str> = t.sorted_rows().iter().map(|r| r.label.as_str()).collect();
    assert_eq!(order, ["b", "c", "a", "none"]);
    let dir = scratch("tornado");
    fs::create_dir_all(&dir).unwrap();
    render_tornado(&t, &dir, "t").unwrap();
    let txt = texts(&svg(&dir, "t"));
    let y = |l: &str| txt.iter().find(|(_, s)| s == l).unwrap().0;
    assert!(y("b") < y("c") && y("c") < y("a") && y("a") < y("none"));
    fs::remove_dir_all(&dir).unwrap();
}

/// Every marker, stroke, event line and limit band renders, with its legend entry; the
/// subscript labels render (written to `$AIRLUBE_FIGS_DEMO` for a look when it is set).
#[test]
fn markers_strokes_and_references_render() {
    let x: Vec<f64> = (0..8).map(f64::from).collect();
    let markers = [
        Marker::Circle,
        Marker::Square,
        Marker::Triangle,
        Marker::Diamond,
        Marker::Ring,
        Marker::Cross,
        Marker::Star,
    ];
    let strokes = [Stroke::Solid, Stroke::Dashed, Stroke::Steps, Stroke::None];
    let mut series: Vec<Series> = markers
        .iter()
        .enumerate()
        .map(|(i, &m)| Series {
            label: format!("{m:?} {:?}", strokes[i % 4]),
            x: x.clone(),
            y: x.iter().map(|v| v + 2.0 * i as f64).collect(),
            style: SeriesStyle {
                draw: Draw::Styled(strokes[i % 4], m),
                colour: Colour::Palette(i),
            },
        })
        .collect();
    for (label, draw, v) in [
        ("upper limit", Draw::UpperLimit, 20.0),
        ("lower limit", Draw::LowerLimit, -1.0),
        ("event", Draw::Events, 3.5),
    ] {
        series.push(Series {
            label: label.into(),
            x: vec![v],
            y: vec![v],
            style: SeriesStyle {
                draw,
                colour: Colour::Rgb(0, 0, 0),
            },
        });
    }
    let fig = Figure {
        title: "bleed limit β_lim, η_i0, W_as,max".into(),
        panels: vec![Panel {
            title: "markers".into(),
            x_label: "bleed limit β_lim [-]".into(),
            y_label: "efficiency η_iT [-]".into(),
            series,
            y_range: None,
            x_range: None,
        }],
        layout: (1, 1),
        size: (1200, 800),
    };
    let dir = std::env::var("AIRLUBE_FIGS_DEMO").map_or_else(|_| scratch("markers"), PathBuf::from);
    fs::create_dir_all(&dir).unwrap();
    render(&fig, &dir, "markers").unwrap();
    if std::env::var("AIRLUBE_FIGS_DEMO").is_ok() {
        for (w, h) in [(1200u32, 850u32), (1250, 850), (1300, 800)] {
            let mut f = fig.clone();
            f.size = (w, h);
            render(&f, &dir, &format!("markers_{w}x{h}")).unwrap();
        }
    }
    let text = svg(&dir, "markers");
    for l in [
        "Star Steps",
        "Circle Solid",
        "upper limit",
        "event",
        "β_lim",
        "η_iT",
    ] {
        assert!(text.contains(l), "no {l:?}");
    }
    if std::env::var("AIRLUBE_FIGS_DEMO").is_err() {
        fs::remove_dir_all(&dir).unwrap();
    }
}

/// Unicode has subscript forms of only some letters (no b, c, d, f, g, q, w, y, z, T): every
/// subscript keeps its underscore, in titles, axis labels, legends and cell labels alike, so
/// `K_d` and `β_lim` read the same way.
#[test]
fn subscripts_keep_their_underscores() {
    let symbols = [
        "K_d", "β_lim", "W_as,max", "η_i0", "β_bl", "G_bp", "η_iT", "P_ref",
    ];
    let fig = Figure {
        title: format!("title {}", symbols.join(", ")),
        panels: vec![Panel {
            title: "panel η_ic".into(),
            x_label: "bleed limit β_lim [-]".into(),
            y_label: "droop gain K_d [W/Pa]".into(),
            series: vec![Series {
                label: "legend W_bl,max".into(),
                x: vec![0.0, 1.0],
                y: vec![0.0, 1.0],
                style: SeriesStyle {
                    draw: Draw::Line,
                    colour: Colour::Palette(0),
                },
            }],
            y_range: None,
            x_range: None,
        }],
        layout: (1, 1),
        size: (1200, 800),
    };
    let dir = scratch("subscripts");
    fs::create_dir_all(&dir).unwrap();
    render(&fig, &dir, "subscripts").unwrap();
    let text = svg(&dir, "subscripts");
    for l in symbols.iter().chain(&["η_ic", "W_bl,max"]) {
        assert!(text.contains(l), "no {l:?}");
    }
    let unicode_subscript =
        |c: char| ('\u{2080}'..='\u{209C}').contains(&c) || ('\u{1D62}'..='\u{1D6A}').contains(&c);
    assert!(!text.chars().any(unicode_subscript), "a Unicode subscript");
    fs::remove_dir_all(&dir).unwrap();
}
