//! The cycle's loop over its samples ([`evaluate_samples`]): per ω its unit path and the
//! state its samples share (the fan's clear prefix, the moving obstacles' broad phases, the
//! heading frame), per sample its evaluation ([`super::evaluate`]) and its record. A child of
//! [`super`] for its scratch and per-cycle constants.

use super::contact::{fan_clear_prefix, held_clear_prefix};
use super::heading::HeadingFrame;
use super::{EvalConfig, Scratch, evaluate, pose_point, unit_paths};
use crate::local::dwa::fmax;
use crate::local::dwa::index::StaticQuery;
use crate::local::dwa::params::Admissibility;
use crate::local::dwa::score::{self, Preference, SampleEvaluation, SampleScores, ScoreTerms};
use crate::local::{LocalError, LocalRequest};

/// Evaluates every sample `v × ω` of the cycle into `records` (ω-major, each axis ascending):
/// admissibility, first contact and the raw terms of eqs 14-16 and 21 (the heading's, eq 13, is
/// left to [`super::HeadingFrames`]), and each record's class byte ([`score::class_byte`] under
/// `pref`) into `classes`. Fails when the global cost returns NaN, an infinity or a negative
/// number.
pub(in crate::local::dwa) fn evaluate_samples(
    query: &StaticQuery<'_>,
    request: &LocalRequest<'_>,
    cfg: &EvalConfig,
    v_samples: &[f64],
    w_samples: &[f64],
    scratch: &mut Scratch,
    out: (Preference, &mut Vec<SampleEvaluation>, &mut Vec<u8>),
) -> Result<(), LocalError> {
    // A build of the sample's evaluation without the margin passes for cycles that keep none
    // (their branches and the registers their values held cost 1-3% of every such cycle), and
    // one per admissibility reading (the literal reading's branches cost the paper profile's
    // cycles 2-6%); chosen once a cycle, so that the samples' loop has no dispatch either.
    // (Margins are kept with the braking arc only, [`EvalConfig::set_margin`].)
    let braking = cfg.admissibility == Admissibility::BrakingArc;
    let margins = braking && (cfg.margin_static > 0.0 || cfg.margin_dynamic > 0.0);
    let args = (query, request, cfg, v_samples, w_samples);
    match (margins, braking) {
        (true, _) => evaluate_samples_as::<true, true>(args, scratch, out),
        (false, true) => evaluate_samples_as::<false, true>(args, scratch, out),
        (false, false) => evaluate_samples_as::<false, false>(args, scratch, out),
    }
}

/// [`evaluate_samples`] for a cycle that keeps a margin (`MARGIN`) and reads eq 11 as the
/// braking arc (`BRAKING`); see [`evaluate`].
fn evaluate_samples_as<const MARGIN: bool, const BRAKING: bool>(
    (query, request, cfg, v_samples, w_samples): (
        &StaticQuery<'_>,
        &LocalRequest<'_>,
        &EvalConfig,
        &[f64],
        &[f64],
    ),
    scratch: &mut Scratch,
    (pref, records, classes): (Preference, &mut Vec<SampleEvaluation>, &mut Vec<u8>),
) -> Result<(), LocalError> {
    let yaw = request.state.pose.yaw;
    let dynamic = request.view.dynamic();
    for (k, t) in scratch.times.iter_mut().enumerate() {
        *t = if cfg.predict_dynamic {
            k as f64 * cfg.dt
        } else {
            0.0
        };
    }
    records.clear();
    // One class byte per record, written in place (a push per record cost the paper profile's
    // cycle 1%: its classes are trivial).
    classes.clear();
    classes.resize(v_samples.len() * w_samples.len(), 0);
    let mut class_rows = classes.chunks_exact_mut(v_samples.len().max(1));
    scratch.headings.clear(v_samples.len(), cfg.start, cfg.dt);
    scratch.known.new_cycle(cfg, v_samples, w_samples);
    unit_paths(yaw, w_samples, cfg.dt, cfg.steps, &mut scratch.unit_paths);
    let n1 = cfg.steps + 1;
    for (i, (&w, class_row)) in w_samples.iter().zip(&mut class_rows).enumerate() {
        let path = scratch
            .unit_paths
            .get(i * n1..(i + 1) * n1)
            .unwrap_or_default();
        for (u, &p) in scratch.unit.iter_mut().zip(path) {
            *u = p;
        }
        scratch.known.next_omega();
        scratch.chords.next_omega(cfg.steps);
        if let (Some(&v_lo), Some(&v_hi)) = (v_samples.first(), v_samples.last()) {
            // Passive safety traces each sample with its contact threshold, the largest at an
            // end of the ascending v axis.
            let thr_max = fmax(cfg.threshold(v_lo, w), cfg.threshold(v_hi, w));
            scratch.passive_fan.reset(v_lo, v_hi, thr_max);
            scratch.static_from = fan_clear_prefix(
                query,
                scratch,
                cfg,
                v_lo * cfg.dt,
                v_hi * cfg.dt,
                thr_max + cfg.margin_static,
            );
            // The dynamic traces also run with the margin added (the margin pass).
            let thr_dynamic = thr_max + fmax(cfg.margin_dynamic, 0.0);
            if !dynamic.is_empty() {
                if cfg.predict_dynamic {
                    scratch.sweep.reset(dynamic, cfg, (v_lo, v_hi), thr_dynamic);
                } else {
                    let s = (v_lo * cfg.dt, v_hi * cfg.dt);
                    scratch.held_clear_to =
                        held_clear_prefix(dynamic, scratch, cfg, s, thr_dynamic);
                }
            }
        }
        // The heading term is computed later, for the samples of the class that is scored
        // ([`HeadingFrames::heading`]): its `atan2` was a tenth of the cycle, mostly spent on
        // samples no choice reads.
        scratch.headings.push(HeadingFrame {
            yaw_rad: yaw + w * cfg.dt * cfg.heading_step as f64,
            unit: scratch.unit[cfg.heading_step],
        });
        for ((j, &v), class) in v_samples.iter().enumerate().zip(class_row) {
            scratch.known.next_sample(j);
            let e = evaluate::<MARGIN, BRAKING>(query, dynamic, scratch, cfg, v, w);
            let end = pose_point(cfg.start, v * cfg.dt, scratch.unit[cfg.steps]);
            let mut raw = ScoreTerms {
                heading: 0.0, // for the scored class only: `HeadingFrames`
                velocity: v.abs(),
                obstacle: e.obstacle_m,
                global: 0.0,
            };
            if e.admissible
                && let Some(f) = request.global_cost
            {
                let g = f(end);
                if !(g.is_finite() && g >= 0.0) {
                    return Err(LocalError::InvalidGlobalCost { at: end, value: g });
                }
                raw.global = g;
            }
            let record = SampleEvaluation {
                v_m_s: v,
                omega_rad_s: w,
                admissible: e.admissible,
                keeps_margin: e.keeps_margin,
                margin_free_arc_m: e.margin_free_arc_m,
                passive_safe: e.passive_safe,
                passive_contact_s: e.passive_contact_s,
                meets_turn_back: e.meets_turn_back,
                blind_bet: false,
                first_contact_step: e.first_contact_step,
                contact_search_cut: e.contact_search_cut,
                dynamic_contact: e.dynamic_contact,
                static_admissible: e.static_admissible,
                scores: SampleScores {
                    raw,
                    ..SampleScores::default()
                },
            };
            *class = score::class_byte(&record, pref);
            records.push(record);
        }
    }
    Ok(())
}
