//! The limits found by search instead of the whole grid: per heading and peak
//! period, each seed's first failing Hs by bisection along the sweep's Hs
//! axis, for each of the two questions (a seed after the first tries just
//! below and at the limit the seeds before it found, then bisects what is
//! left); then every seed's case at the first Hs any seed fails (the report
//! shows them side by side).
//!
//! It rests on one assumption: a case that passes at some Hs passes at every
//! lower Hs of the same seed, peak period and heading. `--grid` runs every
//! case, and its report marks each line where the full grid breaks the
//! assumption (`monotone: false`).
//!
//! A group (one heading and one peak period, every seed) is searched on one
//! thread, its cases one after another; groups run side by side, and a shard
//! holds whole groups.

use super::case::{CaseResult, Question};
use super::spec::{Case, SweepSpec};
use std::collections::BTreeMap;

/// One heading and peak period: every seed's cases, by Hs (ascending).
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    /// The group's place in the sweep (heading, then peak period, in the
    /// file's order): what a shard holds.
    pub index: usize,
    pub heading_deg: f64,
    pub tp_s: f64,
    /// Per seed (in the file's order), its cases by ascending Hs.
    pub lines: Vec<Vec<Case>>,
}

/// The sweep's groups.
pub fn groups(spec: &SweepSpec) -> Vec<Group> {
    let cases = spec.cases();
    let mut hs = spec.hs_m.clone();
    hs.sort_by(f64::total_cmp);
    let mut out = Vec::new();
    for &heading_deg in &spec.heading_deg {
        for &tp_s in &spec.tp_s {
            let lines = spec
                .seeds
                .iter()
                .map(|&seed| {
                    hs.iter()
                        .filter_map(|&h| {
                            cases
                                .iter()
                                .find(|c| {
                                    c.hs_m == h && c.tp_s == tp_s && c.heading_deg == heading_deg && c.seed == seed
                                })
                                .copied()
                        })
                        .collect()
                })
                .collect();
            out.push(Group {
                index: out.len(),
                heading_deg,
                tp_s,
                lines,
            });
        }
    }
    out
}

/// Searches one group. `eval` gives a case's result, running it if need
/// be; `Ok(None)` stops the search (an interruption, or a case a merge
/// lacks). Returns the results the search read, by case index, or `None`
/// when it stopped.
pub fn search_group<E>(
    group: &Group,
    eval: &mut dyn FnMut(&Case) -> Result<Option<CaseResult>, E>,
) -> Result<Option<Vec<CaseResult>>, E> {
    let mut seen: BTreeMap<usize, CaseResult> = BTreeMap::new();
    let mut get = |c: &Case, seen: &mut BTreeMap<usize, CaseResult>| -> Result<Option<CaseResult>, E> {
        if let Some(r) = seen.get(&c.index) {
            return Ok(Some(r.clone()));
        }
        let r = eval(c)?;
        if let Some(r) = &r {
            seen.insert(c.index, r.clone());
        }
        Ok(r)
    };
    // per question, the first failing index of each seed's line
    let mut first: BTreeMap<(u8, usize), usize> = BTreeMap::new();
    for (k, line) in group.lines.iter().enumerate() {
        // the compensation's question first: its failure is the machine's too
        let mut upper = line.len();
        for (qi, q) in [(0u8, Question::Compensation), (1u8, Question::Machine)] {
            let (mut lo, mut hi) = (-1isize, upper as isize);
            // what is known already narrows the bracket
            for (i, c) in line.iter().enumerate() {
                if let Some(r) = seen.get(&c.index) {
                    let i = i as isize;
                    if r.verdict(q).0 {
                        if i < hi {
                            lo = lo.max(i);
                        }
                    } else {
                        hi = hi.min(i);
                    }
                }
            }
            // the seeds before this one put the group's limit somewhere: try
            // just below and at it first, which a seed like them settles in two
            let hint = (0..k).filter_map(|j| first.get(&(qi, j)).copied()).min();
            let mut tries: Vec<isize> = hint.map_or(Vec::new(), |h| vec![h as isize - 1, h as isize]);
            while hi - lo > 1 {
                tries.retain(|t| lo < *t && *t < hi);
                let mid = if tries.is_empty() {
                    (lo + hi) / 2
                } else {
                    tries.remove(0)
                };
                let Some(r) = get(&line[mid as usize], &mut seen)? else {
                    return Ok(None);
                };
                if r.verdict(q).0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            first.insert((qi, k), hi as usize);
            upper = hi as usize;
        }
    }
    // every seed's case at the group's first failing Hs, for each question
    for qi in [0u8, 1] {
        let f = (0..group.lines.len())
            .filter_map(|k| first.get(&(qi, k)).copied())
            .min();
        if let Some(f) = f {
            for line in &group.lines {
                if let Some(c) = line.get(f) {
                    if get(c, &mut seen)?.is_none() {
                        return Ok(None);
                    }
                }
            }
        }
    }
    Ok(Some(seen.into_values().collect()))
}

/// Whether each seed's line of a full grid is monotone for a question: no
/// case passes at an Hs above one that failed. `None` where the grid is not
/// whole for this heading and period.
pub fn monotone(group: &Group, results: &BTreeMap<usize, &CaseResult>, q: Question) -> Option<bool> {
    let mut all = true;
    for line in &group.lines {
        let mut failed = false;
        for c in line {
            let r = results.get(&c.index)?;
            let pass = r.verdict(q).0;
            if pass && failed {
                all = false;
            }
            failed |= !pass;
        }
    }
    Some(all)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::drive::sweep::case::judged;

    /// A sweep of seven Hs, one period and heading, two seeds.
    fn spec() -> SweepSpec {
        SweepSpec::from_toml(
            "name = \"t\"\nmode = \"bumper\"\nduration_s = 60.0\nhs_m = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5]\n\
             tp_s = [8.0]\nheading_deg = [180.0]\nseeds = [1, 2]\n[criteria]\nmax_tip_excursion_m = 0.1\n",
            "t.toml",
        )
        .unwrap()
    }

    /// A result that fails the compensation's question above `comp` m and
    /// the machine's above `machine` m (by the sea limit's alarm).
    fn result(spec: &SweepSpec, c: &Case, comp: f64, machine: f64) -> CaseResult {
        let mut r = CaseResult::before_run(*c);
        if c.hs_m > comp {
            r.tip_excursion_m = 1.0;
        }
        if c.hs_m > machine {
            r.alarms.push("sea_state".into());
        }
        judged(r, spec)
    }

    #[test]
    fn the_search_finds_each_questions_limit_and_the_seeds_at_it_with_fewer_runs() {
        let s = spec();
        let g = &groups(&s)[0];
        // seed 1: compensation to 2.5 m, machine to 1.5 m; seed 2: 2.0 m and 1.5 m
        let limits = |c: &Case| if c.seed == 1 { (2.5, 1.5) } else { (2.0, 1.5) };
        let mut runs = Vec::new();
        let found = search_group::<()>(g, &mut |c| {
            runs.push(c.index);
            let (a, b) = limits(c);
            Ok(Some(result(&s, c, a, b)))
        })
        .unwrap()
        .unwrap();
        assert!(runs.len() < 14, "{} of 14 cases run", runs.len());
        let uniq: std::collections::BTreeSet<_> = runs.iter().collect();
        assert_eq!(uniq.len(), runs.len(), "no case is run twice");
        // the report's limits from the cases read equal the full grid's
        let all: Vec<CaseResult> = s
            .cases()
            .iter()
            .map(|c| {
                let (a, b) = limits(c);
                result(&s, c, a, b)
            })
            .collect();
        let searched = SweepSpec {
            search: super::super::Search::Limits,
            ..s.clone()
        };
        for q in [Question::Machine, Question::Compensation] {
            let from_search = super::super::report::limits(&searched, &found, q);
            let mut from_grid = super::super::report::limits(&s, &all, q);
            // the grid knows its lines are monotone; a search does not say
            for l in &mut from_grid {
                assert_eq!(l.monotone.take(), Some(true));
            }
            assert_eq!(from_search, from_grid, "{q:?}");
        }
    }

    #[test]
    fn a_stopped_search_says_so_and_a_grid_line_that_turns_back_is_not_monotone() {
        let s = spec();
        let g = &groups(&s)[0];
        let mut n = 0;
        let stopped = search_group::<()>(g, &mut |c| {
            n += 1;
            Ok((n < 2).then(|| result(&s, c, 2.0, 2.0)))
        })
        .unwrap();
        assert!(stopped.is_none());
        // seed 1 fails at 1.5 m but passes at 2.0 m
        let all: Vec<CaseResult> = s
            .cases()
            .iter()
            .map(|c| {
                let mut r = result(&s, c, 3.0, 3.0);
                if c.seed == 1 && c.hs_m == 1.5 {
                    r = result(&s, c, 1.0, 1.0);
                }
                r
            })
            .collect();
        let by: BTreeMap<usize, &CaseResult> = all.iter().map(|r| (r.case.index, r)).collect();
        assert_eq!(monotone(g, &by, Question::Compensation), Some(false));
        let fine: Vec<CaseResult> = s.cases().iter().map(|c| result(&s, c, 2.0, 1.0)).collect();
        let by: BTreeMap<usize, &CaseResult> = fine.iter().map(|r| (r.case.index, r)).collect();
        assert_eq!(monotone(g, &by, Question::Machine), Some(true));
        let some: BTreeMap<usize, &CaseResult> = fine.iter().take(3).map(|r| (r.case.index, r)).collect();
        assert_eq!(monotone(g, &some, Question::Machine), None);
    }
}
