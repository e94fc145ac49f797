//! What the sharded studies (`compare`, `monte-carlo` with `--shard I/N`) have in common: a
//! share prints its JSON on stdout, and `merge` takes every share of one count exactly once.

use crate::{Failure, Out};

/// `--shard` with `--out` is refused: a share prints its JSON; the merged run writes files.
pub(crate) fn refuse_out_for_share(sharded: bool, out: Out) -> Result<(), Failure> {
    if sharded && out.dir.is_some() {
        return Err(Failure::Usage(
            "--shard prints its share's JSON on stdout; --out is for the whole study (seat-testbed merge --out DIR)".into(),
        ));
    }
    Ok(())
}

/// The shares' `(index, count)` headers (None: not a share), each labelled for the errors
/// (its file), checked as one set: every index below the one count, each exactly once. Returns
/// the positions of `headers` in index order. `study` names the subcommand in the hint.
pub(crate) fn share_order(study: &str, headers: &[(&str, Option<(usize, usize)>)]) -> Result<Vec<usize>, Failure> {
    let mut seen: Vec<(usize, usize)> = Vec::new(); // (index, position)
    let mut count = None;
    for (pos, (label, header)) in headers.iter().enumerate() {
        let bad = |why: String| Failure::Usage(format!("merge {label}: {why}"));
        let Some((i, n)) = *header else { return Err(bad(format!("has no `shard` (run {study} with --shard I/N)"))) };
        if i >= n {
            return Err(bad(format!("share {i} of {n}: the index must be below the count")));
        }
        if *count.get_or_insert(n) != n {
            return Err(bad(format!("is share {i} of {n}, the others of {}", count.unwrap_or(n))));
        }
        if seen.iter().any(|&(j, _)| j == i) {
            return Err(bad(format!("share {i} of {n} given twice")));
        }
        seen.push((i, pos));
    }
    let n = count.unwrap_or(0);
    if seen.len() != n || n == 0 {
        let mut have: Vec<usize> = seen.iter().map(|s| s.0).collect();
        have.sort_unstable();
        return Err(Failure::Usage(format!("merge: {} of {n} shares given (have {have:?}): every share is needed once", seen.len())));
    }
    seen.sort_unstable();
    Ok(seen.into_iter().map(|(_, pos)| pos).collect())
}
