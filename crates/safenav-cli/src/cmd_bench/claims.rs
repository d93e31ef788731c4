//! The paper's claims for each experiment, checked against our numbers. A claim is data (which
//! metric, which algorithms, which direction); its verdict is computed from the table rows, per
//! scenario and profile, never written by hand.

use std::fmt::Write as _;

use safenav::Profile;

use super::algorithms::Algorithm;
use super::report::{Metric, Row};

/// Which way a comparison must go.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Relation {
    Lower,
    Higher,
}

/// What must hold for a claim to be reproduced.
#[derive(Debug, Clone, PartialEq)]
pub enum Check {
    /// The mean `metric` of `a` is strictly lower / higher than that of `b`.
    Compare {
        metric: Metric,
        a: Algorithm,
        relation: Relation,
        b: Algorithm,
    },
    /// Every listed algorithm succeeds in every run.
    AllSucceed(Vec<Algorithm>),
}

/// One claim of the paper: what it says (with its own numbers) and how to check it.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    pub text: String,
    pub check: Check,
}

impl Claim {
    pub fn compare(
        text: impl Into<String>,
        metric: Metric,
        a: Algorithm,
        relation: Relation,
        b: Algorithm,
    ) -> Self {
        Self {
            text: text.into(),
            check: Check::Compare {
                metric,
                a,
                relation,
                b,
            },
        }
    }

    pub fn all_succeed(text: impl Into<String>, algorithms: &[Algorithm]) -> Self {
        Self {
            text: text.into(),
            check: Check::AllSucceed(algorithms.to_vec()),
        }
    }

    fn algorithms(&self) -> Vec<Algorithm> {
        match &self.check {
            Check::Compare { a, b, .. } => vec![*a, *b],
            Check::AllSucceed(list) => list.clone(),
        }
    }
}

/// The outcome of a claim on one scenario in one profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    Reproduced,
    NotReproduced,
    /// A needed value is missing (e.g. no successful run to measure a path on).
    NotMeasurable,
}

impl Verdict {
    pub fn text(self) -> &'static str {
        match self {
            Verdict::Reproduced => "**reproduced**",
            Verdict::NotReproduced => "**not reproduced**",
            Verdict::NotMeasurable => "not measurable",
        }
    }
}

/// A claim's verdict on one (scenario, profile), with the numbers it came from.
#[derive(Debug, Clone)]
pub struct Finding {
    pub scenario: String,
    pub profile: Profile,
    pub verdict: Verdict,
    pub detail: String,
}

fn value(v: f64, metric: Metric) -> String {
    format!("{v:.digits$}{}", metric.unit(), digits = metric.digits())
}

/// Evaluates `claim` on every (scenario, profile) that has rows for all its algorithms.
pub fn evaluate(claim: &Claim, rows: &[Row]) -> Vec<Finding> {
    let mut groups: Vec<(usize, String, Profile)> = rows
        .iter()
        .map(|r| (r.scenario_index, r.scenario.clone(), r.profile))
        .collect();
    groups.dedup();
    let mut out = Vec::new();
    for (index, scenario, profile) in groups {
        let find = |a: Algorithm| {
            rows.iter()
                .find(|r| r.scenario_index == index && r.profile == profile && r.algorithm == a)
        };
        let (verdict, detail) = match &claim.check {
            Check::Compare {
                metric,
                a,
                relation,
                b,
            } => {
                let (Some(ra), Some(rb)) = (find(*a), find(*b)) else {
                    continue;
                };
                match (ra.mean(*metric), rb.mean(*metric)) {
                    (Some(va), Some(vb)) => {
                        let tol = metric.tolerance();
                        let holds = match relation {
                            Relation::Lower => va < vb - tol,
                            Relation::Higher => va > vb + tol,
                        };
                        let equal = if (va - vb).abs() <= tol && tol > 0.0 {
                            format!(", equal within {tol}{}", metric.unit())
                        } else {
                            String::new()
                        };
                        let change = if vb.abs() > 1e-12 {
                            format!(" ({:+.1}%)", 100.0 * (va - vb) / vb)
                        } else {
                            String::new()
                        };
                        let clock = if metric.is_wall_clock() {
                            ", wall clock"
                        } else {
                            ""
                        };
                        (
                            if holds {
                                Verdict::Reproduced
                            } else {
                                Verdict::NotReproduced
                            },
                            format!(
                                "{} {} vs {} {}{change}{equal}{clock}",
                                a.label(),
                                value(va, *metric),
                                b.label(),
                                value(vb, *metric)
                            ),
                        )
                    }
                    (va, _) => {
                        let missing = if va.is_none() { a } else { b };
                        (
                            Verdict::NotMeasurable,
                            format!("no successful run of {}", missing.label()),
                        )
                    }
                }
            }
            Check::AllSucceed(list) => {
                let found: Vec<&Row> = list.iter().filter_map(|&a| find(a)).collect();
                if found.len() != list.len() {
                    continue;
                }
                let all = found.iter().all(|r| r.successes == r.runs);
                let detail = found
                    .iter()
                    .map(|r| format!("{} {}/{}", r.algorithm.label(), r.successes, r.runs))
                    .collect::<Vec<_>>()
                    .join(", ");
                (
                    if all {
                        Verdict::Reproduced
                    } else {
                        Verdict::NotReproduced
                    },
                    detail,
                )
            }
        };
        out.push(Finding {
            scenario,
            profile,
            verdict,
            detail,
        });
    }
    out
}

/// The claims section under a table: each claim, then its verdict per scenario and profile.
/// Claims about an algorithm that the table does not have are left out.
pub fn markdown(claims: &[Claim], rows: &[Row]) -> String {
    let mut out = String::from("Claims of the paper, checked against the table above:\n\n");
    let mut n = 0;
    for claim in claims {
        if !claim
            .algorithms()
            .iter()
            .all(|a| rows.iter().any(|r| r.algorithm == *a))
        {
            continue;
        }
        n += 1;
        let _ = writeln!(out, "{n}. {}", claim.text);
        for f in evaluate(claim, rows) {
            let _ = writeln!(
                out,
                "   - {}, {} profile: {} — {}",
                f.scenario,
                f.profile,
                f.verdict.text(),
                f.detail
            );
        }
    }
    out
}
