//! The report tables as other tools read them: every column name carries its unit, the Parquet
//! files hold the same columns as the CSV files, flags are booleans, text is plain (large) UTF-8
//! rather than `string_view` — which pyarrow before 15 cannot read — and, where CI provides a
//! Python with the oldest pyarrow the project supports (`AIRLUBE_PYARROW_PYTHON`, set by
//! `.ci/run`), pyarrow itself reads every table.

mod common;

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    common::scratch_path("report-tables", name)
}

fn airlube(args: &[&str]) {
    let out = common::airlube()
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run airlube");
    assert!(
        out.status.success(),
        "airlube {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Unit suffixes a numeric column may end with (`_frac` a fraction, `_nd` another
/// dimensionless number, `_pu` a per-unit gain).
const UNITS: [&str; 31] = [
    "_usd_per_t",
    "_m",
    "_m_per_s",
    "_kn",
    "_rev_per_s",
    "_rpm",
    "_n",
    "_n_m",
    "_w",
    "_kw",
    "_pa",
    "_k",
    "_kg_per_s",
    "_g_per_kwh",
    "_frac",
    "_nd",
    "_pu",
    "_per_s",
    "_t_per_yr",
    "_h_per_yr",
    "_usd",
    "_yr",
    "_s",
    "_w_per_pa",
    "_pct",
    "_g_per_t_nm",
    "_g_per_mj",
    "_mj_per_yr",
    "_t_co2e_per_yr",
    "_eur_per_yr",
    "_usd_per_yr",
];

/// Text and flag columns (no unit), and the long-format `value`/`relaxed_to` of the limit-price
/// table and `value`/`low_value`/`high_value` of the sensitivity table, whose unit is in their
/// `unit` column.
const UNITLESS: [&str; 32] = [
    "design",
    "sample",
    "transients_passed",
    "transient_verdict",
    "condition",
    "policy",
    "outside_envelope",
    "status",
    "violated",
    "binding",
    "cond",
    "mode",
    "assist",
    "feasible",
    "als_on",
    "assist_law",
    "air_supply",
    "transient_checked",
    "limit",
    "kind",
    "where",
    "unit",
    "note",
    "parameter",
    "value",
    "relaxed_to",
    "low_value",
    "high_value",
    "scenario",
    "year",
    "rating_without",
    "rating_with",
];

/// The column's name without the `base_`/`als_` prefix of the per-bin tables.
fn bare(name: &str) -> &str {
    for p in ["base_", "als_"] {
        if let Some(rest) = name.strip_prefix(p) {
            if !UNITLESS.contains(&name) && !name.ends_with("_h_per_yr") {
                return rest;
            }
        }
    }
    name
}

fn has_unit(name: &str) -> bool {
    // An uncertain input's column is its study key path (`table.key`): study keys carry their
    // unit in their name, a dimensionless one none; `profile.hours_scale` and the fuel price are
    // the two inputs outside the study tables.
    if let Some((table, key)) = name.rsplit_once('.') {
        let study = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/bulker60k.toml"),
        )
        .unwrap();
        return (table == "profile" && key == "hours_scale")
            || study
                .lines()
                .any(|l| l.trim_start().starts_with(&format!("{key} ")));
    }
    // Statistics of a sweep column keep the column's unit before their own suffix.
    let name = ["_mean", "_p10", "_p90"]
        .iter()
        .find_map(|s| name.strip_suffix(s))
        .unwrap_or(name);
    let b = bare(name);
    UNITLESS.contains(&b) || UNITS.iter().any(|u| b.ends_with(u))
}

/// The CSV header of `csv`.
fn csv_header(csv: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(csv).unwrap();
    let first = text.lines().next().unwrap_or_default();
    first.split(',').map(str::to_string).collect()
}

/// `(name, value)` pairs: a schema's columns and types, or its metadata.
type Pairs = Vec<(String, String)>;

/// The Arrow schema stored in the Parquet footer (`ARROW:schema`, decoded as written, before
/// polars' reader converts its types): (name, Arrow type) per column, and the schema's metadata.
fn parquet_schema(parquet: &Path) -> (Pairs, Pairs) {
    use base64::Engine as _;
    let mut f = File::open(parquet).unwrap();
    let meta = polars_parquet::read::read_metadata(&mut f).unwrap();
    let encoded = meta
        .key_value_metadata()
        .as_ref()
        .and_then(|kv| kv.iter().find(|e| e.key == "ARROW:schema"))
        .and_then(|e| e.value.clone())
        .unwrap_or_else(|| panic!("{}: no ARROW:schema", parquet.display()));
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(encoded)
        .unwrap();
    // Arrow's legacy IPC framing: 0xFFFFFFFF, a 4-byte length, then the schema message.
    let message = if bytes[..4] == [255; 4] {
        &bytes[8..]
    } else {
        &bytes[..]
    };
    let (schema, _, custom) = polars_arrow::io::ipc::read::deserialize_schema(message).unwrap();
    let fields = schema
        .iter_values()
        .map(|field| (field.name.to_string(), format!("{:?}", field.dtype)))
        .collect();
    // The schema message's custom metadata (what pyarrow shows as `schema.metadata`).
    let metadata = custom
        .iter()
        .flatten()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    (fields, metadata)
}

/// Every `.csv` table under `dir` (recursively) with its Parquet twin checked; with
/// `provenance`, the Parquet file's Arrow schema metadata (what pyarrow's `schema.metadata`
/// shows) must carry the airlube version and commit and the study's hash.
fn check_tables(dir: &Path, provenance: bool) -> usize {
    let mut n = 0;
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            if p.extension().is_none_or(|x| x != "csv") {
                continue;
            }
            n += 1;
            let header = csv_header(&p);
            for c in &header {
                assert!(has_unit(c), "{}: column {c:?} has no unit", p.display());
            }
            let (schema, metadata) = parquet_schema(&p.with_extension("parquet"));
            if provenance {
                for key in ["airlube.version", "airlube.commit", "airlube.study.sha256"] {
                    assert!(
                        metadata.iter().any(|(k, v)| k == key && !v.is_empty()),
                        "{}: no {key} in the Arrow schema metadata: {metadata:?}",
                        p.display()
                    );
                }
            }
            let names: Vec<&str> = schema.iter().map(|(n, _)| n.as_str()).collect();
            assert_eq!(names, header, "{}: Parquet and CSV columns", p.display());
            for (name, dtype) in &schema {
                assert!(
                    !dtype.contains("View"),
                    "{}: column {name} is {dtype} (pyarrow < 15 cannot read view types)",
                    p.display()
                );
                let flag = [
                    "als_on",
                    "feasible",
                    "transient_checked",
                    "transients_passed",
                ]
                .contains(&bare(name));
                if flag {
                    assert_eq!(dtype, "Boolean", "{}: flag {name}", p.display());
                }
            }
        }
    }
    n
}

/// pyarrow (CI installs the oldest supported version, 10.0.1) reads every Parquet file under
/// `dir` with the CSV's columns; says so and returns false where no such Python is given — except
/// in CI (CI=true), where .ci/run provides it and its absence fails the test.
fn pyarrow_reads(dir: &Path) -> bool {
    let Some(python) = std::env::var_os("AIRLUBE_PYARROW_PYTHON") else {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "CI=true but AIRLUBE_PYARROW_PYTHON is not set: .ci/run must install pyarrow 10.0.1"
        );
        eprintln!(
            "AIRLUBE_PYARROW_PYTHON not set: pyarrow not run, Parquet checked by its schema only"
        );
        return false;
    };
    let script = r#"
import sys, glob, csv, pyarrow, pyarrow.parquet as pq
files = sorted(glob.glob(sys.argv[1] + "/**/*.parquet", recursive=True))
assert files, "no parquet files"
for f in files:
    t = pq.read_table(f)
    with open(f[:-len("parquet")] + "csv") as c:
        header = next(csv.reader(c))
    assert t.column_names == header, (f, t.column_names, header)
    assert not any("view" in str(x.type) for x in t.schema), (f, t.schema)
print(pyarrow.__version__, len(files))
"#;
    let out = Command::new(python)
        .args(["-c", script])
        .arg(dir)
        .output()
        .expect("run the pyarrow Python");
    assert!(
        out.status.success(),
        "pyarrow failed on {}: {}",
        dir.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    eprintln!("pyarrow {}", String::from_utf8_lossy(&out.stdout).trim());
    true
}

/// The evaluation and transient tables of a fresh run, and the committed report's optimisation
/// tables.
#[test]
fn tables_have_units_and_old_readers_read_the_parquet() {
    let dir = scratch("run");
    std::fs::create_dir_all(&dir).unwrap();
    let eval = dir.join("evaluate");
    let tr = dir.join("transients");
    let (e, t) = (eval.to_str().unwrap(), tr.to_str().unwrap());
    airlube(&["evaluate", "studies/bulker60k.toml", "--out", e]);
    airlube(&[
        "simulate",
        "studies/bulker60k.toml",
        "--scenario",
        "on_n_droop",
        "--out",
        t,
    ]);
    let sweep = dir.join("sweep");
    airlube(&[
        "sweep",
        "studies/bulker60k.toml",
        "--design-grid",
        "d_pipe_m=0.3:0.5:2,bleed_limit=0.1:0.2:2",
        "--vary",
        "max_drag_reduction=0.5:0.7",
        "--uncertain-samples",
        "2",
        "--out",
        sweep.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(check_tables(&sweep, true) >= 2, "sweep samples, designs");
    assert_eq!(
        check_tables(&eval, true),
        4,
        "bins, conditions, cii_path, fueleu"
    );
    assert_eq!(check_tables(&tr, true), 1, "one series");
    let speed_power = dir.join("speed_power");
    airlube(&[
        "resistance",
        "studies/bulker60k.toml",
        "--condition",
        "laden",
        "--speeds",
        "10:14:1",
        "--out",
        speed_power.to_str().unwrap(),
    ]);
    assert_eq!(check_tables(&speed_power, true), 1, "the speed–power table");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(eval.join("summary.json")).unwrap()).unwrap();
    let mut unitless = Vec::new();
    common::numbers_without_unit(&summary, "", false, &mut unitless);
    assert!(unitless.is_empty(), "evaluate's summary.json: {unitless:?}");
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("reports/shipped/bulker60k");
    assert!(
        check_tables(&shipped, false) >= 5,
        "designs, bins, limits, …"
    );
    pyarrow_reads(&dir);
    pyarrow_reads(&shipped);
}

/// The per-year and fraction columns mean what their names say: in the conditions table the
/// total row's fuel is the sum of the conditions and its saving is 1 − F_ALS/F_base
/// (MODEL.md §4.4), a fraction, not a percentage.
#[test]
fn condition_totals_are_per_year_and_fractions() {
    let dir = scratch("totals");
    std::fs::create_dir_all(&dir).unwrap();
    let eval = dir.join("evaluate");
    airlube(&[
        "evaluate",
        "studies/bulker60k.toml",
        "--out",
        eval.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(eval.join("conditions.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    let num = |r: &Vec<String>, n: &str| r[col(n)].parse::<f64>().unwrap();
    let total = rows.iter().find(|r| r[0] == "total").unwrap();
    let parts: Vec<&Vec<String>> = rows.iter().filter(|r| r[0] != "total").collect();
    let sum: f64 = parts.iter().map(|r| num(r, "fuel_base_t_per_yr")).sum();
    // Summation order differs (polars group sums vs this loop): a few ulps of ~6,000 t.
    assert!((sum - num(total, "fuel_base_t_per_yr")).abs() < 1e-9 * sum);
    let s = 1.0 - num(total, "fuel_als_t_per_yr") / num(total, "fuel_base_t_per_yr");
    assert!((s - num(total, "net_saving_frac")).abs() < 1e-12);
    assert!(s > 0.0 && s < 0.1, "a fraction: {s}");
    let hours: f64 = parts.iter().map(|r| num(r, "hours_h_per_yr")).sum();
    assert_eq!(hours, 5350.0, "MODEL.md §4.4 sample profile: 5,350 h/yr");
}
