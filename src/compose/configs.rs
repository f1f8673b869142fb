//! Which configurations `validate --all-configurations` checks: every combination of the
//! options' values where there are few, else a covering set in which every pair of values
//! of two options appears together at least once (most mistakes need one or two options to
//! show).

use super::options::{OptionState, Settings, Value};

/// Up to this many combinations, every one is checked.
pub const EVERY_COMBINATION_UP_TO: usize = 256;

/// How the checked configurations cover the options.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coverage {
    /// Every combination of every option's values.
    Every,
    /// Every pair of values of any two options, in fewer configurations.
    Pairs,
}

/// The configurations to check, and how they cover the options' values. Each option takes
/// the values of [`super::Kind::domain`].
pub fn configurations(options: &[OptionState]) -> (Vec<Vec<Value>>, Coverage) {
    let domains: Vec<Vec<Value>> = options.iter().map(|o| o.decl.kind.domain(&o.decl.default)).collect();
    let total = domains.iter().try_fold(1usize, |n, d| n.checked_mul(d.len().max(1)));
    match total {
        Some(n) if n <= EVERY_COMBINATION_UP_TO => (every(&domains), Coverage::Every),
        _ => (pairs(&domains), Coverage::Pairs),
    }
}

/// Settings that give each option the value of a configuration.
pub fn settings(options: &[OptionState], values: &[Value]) -> Settings {
    options.iter().zip(values).fold(Settings::none(), |s, (o, v)| s.set(&o.decl.name, v))
}

fn every(domains: &[Vec<Value>]) -> Vec<Vec<Value>> {
    let mut out = vec![Vec::new()];
    for d in domains {
        out = out
            .into_iter()
            .flat_map(|row: Vec<Value>| d.iter().map(move |v| [row.clone(), vec![v.clone()]].concat()))
            .collect();
    }
    out
}

/// A greedy pairwise cover: each new row starts from a pair not yet covered and picks, for
/// every other option, the value that covers the most new pairs.
fn pairs(domains: &[Vec<Value>]) -> Vec<Vec<Value>> {
    let n = domains.len();
    // uncovered[(a, b)][(i, j)]: value i of option a with value j of option b, a < b.
    let mut uncovered = std::collections::BTreeSet::new();
    for a in 0..n {
        for b in a + 1..n {
            for i in 0..domains[a].len() {
                for j in 0..domains[b].len() {
                    uncovered.insert((a, i, b, j));
                }
            }
        }
    }
    let mut rows: Vec<Vec<usize>> = Vec::new();
    while let Some(&(a, i, b, j)) = uncovered.iter().next() {
        let mut row: Vec<Option<usize>> = vec![None; n];
        row[a] = Some(i);
        row[b] = Some(j);
        for f in 0..n {
            if row[f].is_some() {
                continue;
            }
            let gain = |v: usize| {
                (0..n)
                    .filter_map(|g| row[g].map(|w| (g, w)))
                    .filter(|&(g, w)| {
                        let key = if g < f { (g, w, f, v) } else { (f, v, g, w) };
                        uncovered.contains(&key)
                    })
                    .count()
            };
            row[f] = (0..domains[f].len()).max_by_key(|&v| (gain(v), std::cmp::Reverse(v)));
        }
        let row: Vec<usize> = row.into_iter().map(|v| v.unwrap_or(0)).collect();
        for a in 0..n {
            for b in a + 1..n {
                uncovered.remove(&(a, row[a], b, row[b]));
            }
        }
        rows.push(row);
    }
    if rows.is_empty() {
        rows.push(vec![0; n]);
    }
    rows.into_iter().map(|r| r.iter().enumerate().map(|(f, &v)| domains[f][v].clone()).collect()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_cover_every_pair_in_fewer_rows() {
        let domains: Vec<Vec<Value>> = (0..10).map(|_| vec![Value::Bool(false), Value::Bool(true)]).collect();
        let rows = pairs(&domains);
        assert!(rows.len() < 20, "{} rows", rows.len());
        for a in 0..10 {
            for b in a + 1..10 {
                for (x, y) in [(false, false), (false, true), (true, false), (true, true)] {
                    assert!(
                        rows.iter().any(|r| r[a] == Value::Bool(x) && r[b] == Value::Bool(y)),
                        "options {a}, {b}: {x}, {y} never together"
                    );
                }
            }
        }
        assert_eq!(every(&domains[..3]).len(), 8);
    }
}
