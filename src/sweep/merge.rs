//! Shard outputs and their merge. A run of one shard K of N > 1 writes its rows as
//! `partition.{csv,parquet}` and a record `shard.json` (the spec, its SHA-256, K and N); a run of
//! the whole sweep (shard 0/1) writes the results ([`super::write_results`]) and no shard
//! files. `merge` reads the partitions of shards 0..N−1 of one spec and writes the results from
//! their rows, which are the unsharded run's rows: the same bytes.
//!
//! A shard folder is file content, so `merge` trusts nothing in it: the folder must be a
//! complete output folder of `airlube sweep` (its manifest written by `sweep`, no publish under
//! way), every file its manifest records must hold the recorded size and SHA-256 (a partition
//! rewritten after the sweep, even with its metadata kept, is refused), the bytes parsed are the
//! bytes hashed, and every value must be finite. Each refusal names the shard folder at fault.

use std::path::Path;

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::rows::{rows_of, write_rows, Row, MAX_PARTITION_BYTES};
use super::spec::SpecRecord;
use super::{Shard, MAX_ROWS, MAX_SHARDS};
use crate::outdir::manifest::RecordedFolder;
use crate::outdir::OutputError;

/// File name of a shard's record.
pub const SHARD_RECORD: &str = "shard.json";
/// File stem of a shard's rows.
pub const PARTITION: &str = "partition";
/// Largest shard record read (bytes).
const MAX_RECORD_BYTES: u64 = 1 << 20;
/// Format tag of the shard record.
pub const FORMAT: &str = "airlube sweep shard 1";

/// The record of one shard (`shard.json`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardRecord {
    /// [`FORMAT`].
    pub format: String,
    /// SHA-256 of the canonical spec ([`spec_hash`]).
    pub spec_hash: String,
    /// The spec.
    pub spec: SpecRecord,
    /// K.
    pub shard: usize,
    /// N.
    pub shards: usize,
    /// Designs of the whole sweep.
    pub designs: usize,
    /// Rows of this shard.
    pub rows: usize,
}

/// SHA-256 (lower-case hex) of the spec's canonical JSON (strings and integers only, fields in
/// declaration order); the serialiser's error if the spec cannot be written as JSON.
pub fn spec_hash(spec: &SpecRecord) -> Result<String, serde_json::Error> {
    let text = serde_json::to_string(spec)?;
    Ok(Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect())
}

/// Writes a shard's rows and record into `dir`.
pub fn write_shard(record: &ShardRecord, rows: &[Row], dir: &Path) -> Result<(), OutputError> {
    write_rows(
        rows,
        dir,
        PARTITION,
        &record.spec.key_values(&record.spec_hash),
    )?;
    let path = crate::outdir::atomic::output_path(dir, "shard", "json")?;
    let text = crate::outdir::atomic::json_text(&path, record)?;
    crate::outdir::write_atomic(&path, format!("{text}\n").as_bytes())
        .map_err(|source| OutputError::Io { path, source })
}

/// The output folder of a shard, checked against its manifest ([`RecordedFolder`]).
fn shard_folder(dir: &Path) -> Result<RecordedFolder, String> {
    let folder = RecordedFolder::open(dir, "sweep")
        .map_err(|e| format!("{e}: not a shard folder of `airlube sweep --shard K/N`"))?;
    folder.verify()?;
    Ok(folder)
}

/// Reads the record of the shard in `dir`, after checking every file of the shard folder
/// against its manifest.
fn read_record(dir: &Path) -> Result<ShardRecord, String> {
    let path = dir.join(SHARD_RECORD);
    let at = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let folder = shard_folder(dir)?;
    if !folder.records(SHARD_RECORD) {
        return Err(format!(
            "{}: holds no {SHARD_RECORD}: not a shard of `airlube sweep --shard K/N` (an unsharded sweep writes its results, nothing to merge)",
            dir.display()
        ));
    }
    let text = folder.read(SHARD_RECORD, MAX_RECORD_BYTES)?;
    let r: ShardRecord = serde_json::from_slice(&text).map_err(|e| at(&e))?;
    if r.format != FORMAT {
        return Err(at(&format!("format {:?}, expected {FORMAT:?}", r.format)));
    }
    if spec_hash(&r.spec).map_err(|e| at(&e))? != r.spec_hash {
        return Err(at(&"the spec does not match its recorded spec_hash"));
    }
    if r.shards == 0 || r.shards > MAX_SHARDS || r.shard >= r.shards || r.designs > MAX_ROWS {
        return Err(at(&format!(
            "shard {}/{} of {} designs is not a valid shard",
            r.shard, r.shards, r.designs
        )));
    }
    Ok(r)
}

/// The merged sweep: its spec and hash and every row in design, sample order.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// The spec all shards share.
    pub spec: SpecRecord,
    /// Its hash.
    pub spec_hash: String,
    /// Shards merged.
    pub shards: usize,
    /// All rows.
    pub rows: Vec<Row>,
}

/// Reads and checks the records of the shards in `dirs` (no partition is parsed), refusing a
/// folder that is not a complete shard folder of `airlube sweep` or whose files no longer hold
/// what its manifest records, shards of different sweeps (spec hash, shard count or design
/// count), an unsharded sweep, a shard given twice and a missing shard.
pub fn records(dirs: &[&Path]) -> Result<Vec<ShardRecord>, String> {
    let records: Vec<ShardRecord> = dirs
        .iter()
        .map(|d| read_record(d))
        .collect::<Result<_, _>>()?;
    let first = records.first().ok_or("merge: no shard folders given")?;
    for (r, d) in records.iter().zip(dirs) {
        if r.spec_hash != first.spec_hash || r.shards != first.shards || r.designs != first.designs
        {
            return Err(format!(
                "{}: shard of another sweep (spec {} , {} shards, {} designs) than {} (spec {}, {} shards, {} designs)",
                d.display(), r.spec_hash, r.shards, r.designs,
                dirs[0].display(), first.spec_hash, first.shards, first.designs
            ));
        }
    }
    let n = first.shards;
    let mut seen: Vec<Option<&Path>> = vec![None; n];
    for (r, d) in records.iter().zip(dirs) {
        if let Some(other) = seen[r.shard] {
            return Err(format!(
                "shard {}/{n} given twice: {} and {}",
                r.shard,
                other.display(),
                d.display()
            ));
        }
        seen[r.shard] = Some(d);
    }
    let missing: Vec<String> = (0..n)
        .filter(|&k| seen[k].is_none())
        .map(|k| format!("{k}/{n}"))
        .collect();
    if !missing.is_empty() {
        return Err(format!("missing shards: {}", missing.join(", ")));
    }
    Ok(records)
}

/// Merges the shards in `dirs` whose `records` [`records`] checked, refusing a partition that no
/// longer holds what its folder's manifest records, holds a value that is not finite, or whose
/// rows are not exactly its designs × the uncertain samples.
pub fn merge(dirs: &[&Path], records: &[ShardRecord]) -> Result<Merged, String> {
    let first = records.first().ok_or("merge: no shard folders given")?;
    let n = first.shards;
    let m = first.spec.uncertain_samples as u64;
    let mut rows = Vec::new();
    for (r, d) in records.iter().zip(dirs) {
        let name = format!("{PARTITION}.parquet");
        let bytes = shard_folder(d)?.read(&name, MAX_PARTITION_BYTES)?;
        let part = rows_of(bytes, &d.join(&name))?;
        if let Some((row, column)) = part
            .iter()
            .find_map(|x| x.non_finite_column().map(|c| (x, c)))
        {
            return Err(format!(
                "{}: shard {}/{n}: design {} sample {}: {column} is not a finite number",
                d.display(),
                r.shard,
                row.design,
                row.sample
            ));
        }
        let shard = Shard {
            index: r.shard,
            count: n,
        };
        let expected = shard
            .designs(r.designs)
            .flat_map(|i| (0..m).map(move |j| (i as u64, j)));
        let matches =
            part.len() == r.rows && part.iter().map(|x| (x.design, x.sample)).eq(expected);
        if !matches {
            return Err(format!(
                "{}: the partition's rows are not exactly the designs of shard {}/{n} × {m} uncertain samples",
                d.display(),
                r.shard
            ));
        }
        rows.extend(part);
    }
    rows.sort_by_key(|r| (r.design, r.sample));
    Ok(Merged {
        spec: first.spec.clone(),
        spec_hash: first.spec_hash.clone(),
        shards: n,
        rows,
    })
}
