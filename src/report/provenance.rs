//! Provenance of a report: the airlube version and build commit, the UTC date of the run, the
//! exact command line, the seed and the SHA-256 of every input file, so that a report can be
//! traced to what made it.

use std::path::Path;
use std::time::{SystemTime, UNIX_EPOCH};

use serde::Serialize;

/// Seconds per day.
const S_PER_DAY: u64 = 86_400;

/// One input file of a run and its content hash.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct InputFile {
    /// What the file is: `study` or `profile`.
    pub role: String,
    /// The path as given on the command line or resolved from the study.
    pub path: String,
    /// SHA-256 of its bytes (lower-case hex), or `unreadable: <reason>`.
    pub sha256: String,
}

/// Where a report comes from.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Provenance {
    /// airlube version (`CARGO_PKG_VERSION`).
    pub version: String,
    /// The git commit airlube was built from, or `unknown` (recorded by `build.rs`).
    pub commit: String,
    /// Date and time of the run, UTC, RFC 3339 (`2026-12-16T19:30:00Z`).
    pub date_utc: String,
    /// The command line, argument by argument (non-UTF-8 bytes replaced).
    pub command_line: Vec<String>,
    /// Seed of the optimiser's searches, if the command has one.
    pub seed: Option<u64>,
    /// The input files and their hashes.
    pub inputs: Vec<InputFile>,
    /// The `--set KEY=VALUE` overrides of the study, in order ([`crate::study::overrides`]).
    pub overrides: Vec<String>,
}

/// The values of every `--set VALUE` and `--set=VALUE` in `args`, in order.
fn overrides_in(args: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if a == "--set" {
            out.extend(it.next().cloned());
        } else if let Some(v) = a.strip_prefix("--set=") {
            out.push(v.to_string());
        }
    }
    out
}

/// SHA-256 of the bytes of `path` in lower-case hex ([`crate::outdir::sha256_of_file`], the
/// hash of the output manifests), or `unreadable: <reason>`.
pub fn sha256_file(path: &Path) -> String {
    match crate::outdir::sha256_of_file(path) {
        Ok((_, hex)) => hex,
        Err(e) => format!("unreadable: {e}"),
    }
}

/// The UTC date and time `secs` seconds after 1970-01-01T00:00:00Z in RFC 3339, by the
/// proleptic Gregorian calendar (H. Hinnant's `civil_from_days`).
pub fn rfc3339_utc(secs: u64) -> String {
    let days = (secs / S_PER_DAY) as i64;
    let rem = secs % S_PER_DAY;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// `path` as shown in a report: lexically cleaned — `.` components dropped, each `name/..`
/// pair removed (`studies/../profiles/p.toml` → `profiles/p.toml`) — so the reader sees where
/// the file is; a leading `..` stays. The file hashed is the one at the given path.
// Matches another crate's enum: its other variants are all handled alike.
#[allow(clippy::wildcard_enum_match_arm)]
pub fn clean_path(path: &Path) -> String {
    use std::path::Component;
    let mut parts: Vec<Component<'_>> = Vec::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(parts.last(), Some(Component::Normal(_))) => {
                parts.pop();
            }
            other => parts.push(other),
        }
    }
    if parts.is_empty() {
        return ".".to_string();
    }
    parts
        .iter()
        .collect::<std::path::PathBuf>()
        .display()
        .to_string()
}

impl Provenance {
    /// The provenance of this run: now, `std::env::args`, `seed` and the hashes of `inputs`
    /// (role, path).
    pub fn collect(seed: Option<u64>, inputs: &[(&str, &Path)]) -> Provenance {
        let secs = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        let command_line: Vec<String> = std::env::args_os()
            .map(|a| a.to_string_lossy().into_owned())
            .collect();
        Provenance {
            version: env!("CARGO_PKG_VERSION").to_string(),
            commit: env!("AIRLUBE_BUILD_COMMIT").to_string(),
            date_utc: rfc3339_utc(secs),
            overrides: overrides_in(&command_line),
            command_line,
            seed,
            inputs: inputs
                .iter()
                .map(|(role, path)| InputFile {
                    role: (*role).to_string(),
                    path: clean_path(path),
                    sha256: sha256_file(path),
                })
                .collect(),
        }
    }

    /// The command line as one shell-like string (arguments with spaces quoted).
    pub fn command(&self) -> String {
        self.command_line
            .iter()
            .map(|a| {
                if a.is_empty() || a.contains(char::is_whitespace) {
                    format!("{a:?}")
                } else {
                    a.clone()
                }
            })
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// Key-value pairs for file-level metadata (Parquet): `airlube.version`, `airlube.commit`,
    /// `airlube.date_utc`, `airlube.command_line`, `airlube.seed`, `airlube.<role>` (path),
    /// `airlube.<role>.sha256` and `airlube.overrides` (space-separated, when there are any).
    pub fn key_values(&self) -> Vec<(String, String)> {
        let mut kv = vec![
            ("airlube.version".to_string(), self.version.clone()),
            ("airlube.commit".to_string(), self.commit.clone()),
            ("airlube.date_utc".to_string(), self.date_utc.clone()),
            ("airlube.command_line".to_string(), self.command()),
        ];
        if let Some(seed) = self.seed {
            kv.push(("airlube.seed".to_string(), seed.to_string()));
        }
        for f in &self.inputs {
            kv.push((format!("airlube.{}", f.role), f.path.clone()));
            kv.push((format!("airlube.{}.sha256", f.role), f.sha256.clone()));
        }
        if !self.overrides.is_empty() {
            kv.push(("airlube.overrides".to_string(), self.overrides.join(" ")));
        }
        kv
    }

    /// The summary.md section "Provenance".
    pub fn md(&self) -> String {
        let mut m = format!(
            "\n## Provenance\n\n- airlube {} (commit {})\n- run {}\n- command: `{}`\n",
            self.version,
            self.commit,
            self.date_utc,
            self.command()
        );
        if let Some(seed) = self.seed {
            m.push_str(&format!("- seed {seed}\n"));
        }
        for f in &self.inputs {
            m.push_str(&format!(
                "- {} `{}`: SHA-256 {}\n",
                f.role, f.path, f.sha256
            ));
        }
        if !self.overrides.is_empty() {
            m.push_str(&format!(
                "- study keys changed on the command line (--set): `{}`\n",
                self.overrides.join("`, `")
            ));
        }
        m
    }
}
