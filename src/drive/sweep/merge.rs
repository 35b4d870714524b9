//! Shards' folders merged into one: the same sweep in each (by its
//! fingerprint), every case once, and a search's limits found again over
//! the groups the shards hold.

use super::*;

/// Joins shard folders into `out`: refuses shards of different sweep files,
/// overlapping shards and missing cases.
pub fn merge(shards: &[PathBuf], out: &Path) -> Result<SweepOutcome, SweepError> {
    let first = shards
        .first()
        .ok_or_else(|| SweepError::Merge("no shard folders given".into()))?;
    let mut manifests = Vec::new();
    for d in shards {
        let path = d.join("sweep.json");
        let text = std::fs::read_to_string(&path).map_err(io(&path))?;
        let m: Manifest = serde_json::from_str(&text).map_err(|e| SweepError::Corrupt {
            path: path.clone(),
            reason: e.to_string(),
        })?;
        manifests.push(m);
    }
    let m0 = &manifests[0];
    for (d, m) in shards.iter().zip(&manifests).skip(1) {
        if m.fingerprint != m0.fingerprint {
            return Err(SweepError::Merge(format!(
                "{} is sweep '{}' ({}), {} is sweep '{}' ({}): shards of different sweep files",
                d.display(),
                m.sweep,
                m.fingerprint,
                first.display(),
                m0.sweep,
                m0.fingerprint
            )));
        }
    }
    let spec_path = first.join("sweep.toml");
    let text = std::fs::read_to_string(&spec_path).map_err(io(&spec_path))?;
    let spec = SweepSpec::from_toml(&text, &spec_path.display().to_string())?;
    if spec.fingerprint() != m0.fingerprint {
        return Err(SweepError::Corrupt {
            path: spec_path,
            reason: "the sweep file does not match the fingerprint in sweep.json".into(),
        });
    }
    let results = match spec.search {
        Search::Grid => merge_grid(&spec, shards, &manifests)?,
        Search::Limits => merge_search(&spec, shards, &manifests)?,
    };
    std::fs::create_dir_all(out).map_err(io(out))?;
    std::fs::write(out.join("sweep.toml"), &text).map_err(io(out))?;
    report::write(out, &spec, &results, m0.in_service_hs_m)?;
    Ok(SweepOutcome {
        cases: results.len(),
        ran: 0,
        report: true,
        rejudged: 0,
    })
}

/// A grid's cases from its shards: each case from the one shard that holds
/// it, none missing.
pub(super) fn merge_grid(
    spec: &SweepSpec,
    shards: &[PathBuf],
    manifests: &[Manifest],
) -> Result<Vec<CaseResult>, SweepError> {
    let cases = spec.cases();
    let total = cases.len();
    let mut owner: Vec<Option<usize>> = vec![None; total];
    let mut results: Vec<Option<CaseResult>> = vec![None; total];
    for (k, d) in shards.iter().enumerate() {
        for c in cases.iter().filter(|c| manifests[k].shard.holds(c.index)) {
            let p = case_path(d, c.index);
            if !p.exists() {
                continue;
            }
            if let Some(other) = owner[c.index] {
                return Err(SweepError::Merge(format!(
                    "case {} is in both {} and {}: overlapping shards",
                    c.index,
                    shards[other].display(),
                    d.display()
                )));
            }
            owner[c.index] = Some(k);
            results[c.index] = Some(read_case(&p)?);
        }
    }
    let missing: Vec<usize> = (0..total).filter(|i| results[*i].is_none()).collect();
    if !missing.is_empty() {
        let shown: Vec<String> = missing.iter().take(8).map(|i| i.to_string()).collect();
        return Err(SweepError::Merge(format!(
            "{} of {total} cases are missing (cases {}{}): a shard is missing or unfinished",
            missing.len(),
            shown.join(", "),
            if missing.len() > 8 { ", …" } else { "" }
        )));
    }
    Ok(results.into_iter().flatten().collect())
}

/// A search's cases from its shards: each group searched again over the one
/// shard that holds it, reading the cases that shard ran (none is run here).
pub(super) fn merge_search(
    spec: &SweepSpec,
    shards: &[PathBuf],
    manifests: &[Manifest],
) -> Result<Vec<CaseResult>, SweepError> {
    let mut results = Vec::new();
    for g in search::groups(spec) {
        let holders: Vec<usize> = (0..shards.len())
            .filter(|k| manifests[*k].shard.holds(g.index))
            .collect();
        let k = match holders[..] {
            [k] => k,
            [] => {
                return Err(SweepError::Merge(format!(
                    "no shard holds heading {}°, Tp {} s: a shard is missing",
                    g.heading_deg, g.tp_s
                )))
            }
            [a, b, ..] => {
                return Err(SweepError::Merge(format!(
                    "heading {}°, Tp {} s is in both {} and {}: overlapping shards",
                    g.heading_deg,
                    g.tp_s,
                    shards[a].display(),
                    shards[b].display()
                )))
            }
        };
        let mut missing = None;
        let found = search::search_group(&g, &mut |c: &Case| {
            let p = case_path(&shards[k], c.index);
            if !p.exists() {
                missing = Some(c.index);
                return Ok(None);
            }
            read_case(&p).map(Some)
        })?;
        match found {
            Some(v) => results.extend(v),
            None => {
                return Err(SweepError::Merge(format!(
                    "{}: case {} of the search is missing: the shard is unfinished",
                    shards[k].display(),
                    missing.unwrap_or_default()
                )))
            }
        }
    }
    results.sort_by_key(|r| r.case.index);
    Ok(results)
}
